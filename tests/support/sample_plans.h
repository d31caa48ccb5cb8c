#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "floorscan/model/floor_plan.h"

// Hand-made plans with known geometry, shared by the render and export tests.
namespace floorscan::test_plans {

using model::Vec2;

inline model::Wall wall(const std::string& id, Vec2 a, Vec2 b, std::optional<double> t = 0.2) {
    model::Wall w;
    w.id = id;
    w.start = a;
    w.end = b;
    w.thickness_m = t;
    w.height_m = 2.6;
    return w;
}

inline model::Room room(const std::string& id, const std::string& name, std::vector<Vec2> poly) {
    model::Room r;
    r.id = id;
    r.name = name;
    r.polygon = std::move(poly);
    r.ceiling_height_m = 2.6;
    r.ceiling_min_m = 2.6;
    r.ceiling_max_m = 2.6;
    model::finish_room_geometry(r);
    return r;
}

inline model::Opening opening(const std::string& id, model::OpeningType type,
                              const std::string& wall, Vec2 center, double width) {
    model::Opening o;
    o.id = id;
    o.type = type;
    o.wall = wall;
    o.center = center;
    o.width_m = width;
    o.bottom_m = type == model::OpeningType::kWindow ? 0.9 : 0;
    o.top_m = 2.1;
    return o;
}

// Closed chain of walls along a centre-line polygon (counter-clockwise), ids w1, w2, ...
inline void walls_around(model::Level& level, const std::vector<Vec2>& centre, double t,
                         const std::string& prefix = "w") {
    for (std::size_t i = 0; i < centre.size(); ++i) {
        level.walls.push_back(wall(prefix + std::to_string(level.walls.size() + 1), centre[i],
                                   centre[(i + 1) % centre.size()], t));
    }
}

// Interior of a rectangle of centre lines, inset by half the wall thickness.
inline std::vector<Vec2> inset_rect(Vec2 lo, Vec2 hi, double half) {
    return {{lo.x() + half, lo.y() + half},
            {hi.x() - half, lo.y() + half},
            {hi.x() - half, hi.y() - half},
            {lo.x() + half, hi.y() - half}};
}

// 4.2 × 3.4 m room (centre lines), 20 cm walls, a door in the south wall, a window in the north.
inline model::FloorPlan rectangular_room() {
    model::FloorPlan plan;
    model::Level level;
    level.name = "Ground floor";
    level.floor_z = 0;
    level.ceiling_z = 2.6;
    walls_around(level, {{0, 0}, {4.2, 0}, {4.2, 3.4}, {0, 3.4}}, 0.2);
    level.rooms.push_back(room("r1", "Living room", inset_rect({0, 0}, {4.2, 3.4}, 0.1)));
    level.openings.push_back(opening("d1", model::OpeningType::kDoor, "w1", {1.0, 0}, 0.9));
    level.openings.push_back(opening("o2", model::OpeningType::kWindow, "w3", {2.5, 3.4}, 1.4));
    plan.levels.push_back(level);
    return plan;
}

// L-shaped room: 6 × 5 m with a 3 × 2.5 m notch out of the north-east corner.
inline model::FloorPlan l_shaped_room() {
    model::FloorPlan plan;
    model::Level level;
    level.name = "L";
    level.ceiling_z = 2.5;
    std::vector<Vec2> centre{{0, 0}, {6, 0}, {6, 2.5}, {3, 2.5}, {3, 5}, {0, 5}};
    walls_around(level, centre, 0.15);
    double h = 0.075;
    level.rooms.push_back(
        room("r1", "Studio",
             {{h, h}, {6 - h, h}, {6 - h, 2.5 - h}, {3 - h, 2.5 - h}, {3 - h, 5 - h}, {h, 5 - h}}));
    level.openings.push_back(opening("d1", model::OpeningType::kDoor, "w6", {0, 4}, 0.8));
    level.openings.push_back(opening("o1", model::OpeningType::kWindow, "w1", {4.5, 0}, 1.2));
    plan.levels.push_back(level);
    return plan;
}

inline Vec2 rotate(const Vec2& p, double degrees) {
    double a = degrees * 3.14159265358979323846 / 180;
    return {std::cos(a) * p.x() - std::sin(a) * p.y(), std::sin(a) * p.x() + std::cos(a) * p.y()};
}

// Three rooms (living 5 × 4, bedroom 3 × 3, bath 2 × 3 under it... side by side), doors between
// them, a window, optional unknown thickness on the interior walls, all turned by `degrees`.
inline model::FloorPlan apartment(double degrees, bool interior_thickness_known = true) {
    model::FloorPlan plan;
    model::Level level;
    level.name = "Apartment";
    level.ceiling_z = 2.5;
    double t = 0.2, h = t / 2;
    std::optional<double> ti = interior_thickness_known ? std::optional<double>(0.1) : std::nullopt;
    auto r = [&](Vec2 p) { return rotate(p, degrees); };
    // Exterior 8 × 4 m; an interior wall at x = 5 splits living | (bedroom over bath), and the
    // right part is split at y = 2.
    std::vector<Vec2> outer{{0, 0}, {5, 0}, {8, 0}, {8, 2}, {8, 4}, {5, 4}, {0, 4}};
    for (std::size_t i = 0; i < outer.size(); ++i) {
        level.walls.push_back(
            wall("e" + std::to_string(i + 1), r(outer[i]), r(outer[(i + 1) % outer.size()]), t));
    }
    level.walls.push_back(wall("i1", r({5, 0}), r({5, 4}), ti));
    level.walls.push_back(wall("i2", r({5, 2}), r({8, 2}), ti));
    double hi = 0.05;
    auto poly = [&](std::vector<Vec2> pts) {
        for (auto& p : pts) p = r(p);
        return pts;
    };
    level.rooms.push_back(
        room("r1", "Living", poly({{h, h}, {5 - hi, h}, {5 - hi, 4 - h}, {h, 4 - h}})));
    level.rooms.push_back(
        room("r2", "Bath", poly({{5 + hi, h}, {8 - h, h}, {8 - h, 2 - hi}, {5 + hi, 2 - hi}})));
    level.rooms.push_back(
        room("r3", "Bedroom",
             poly({{5 + hi, 2 + hi}, {8 - h, 2 + hi}, {8 - h, 4 - h}, {5 + hi, 4 - h}})));
    level.openings.push_back(opening("d1", model::OpeningType::kDoor, "i1", r({5, 1.0}), 0.8));
    level.openings.push_back(opening("d2", model::OpeningType::kDoor, "i1", r({5, 3.0}), 0.8));
    level.openings.push_back(opening("d3", model::OpeningType::kDoor, "e1", r({1.2, 0}), 0.9));
    level.openings.push_back(opening("o1", model::OpeningType::kWindow, "e6", r({2.5, 4}), 1.6));
    level.openings.push_back(opening("o2", model::OpeningType::kWindow, "e4", r({8, 3}), 1.0));
    plan.levels.push_back(level);
    return plan;
}

inline model::FloorPlan two_levels() {
    model::FloorPlan plan = rectangular_room();
    model::FloorPlan upper = l_shaped_room();
    upper.levels[0].name = "First floor";
    upper.levels[0].floor_z = 2.8;
    upper.levels[0].ceiling_z = 5.3;
    plan.levels.push_back(upper.levels[0]);
    return plan;
}

}  // namespace floorscan::test_plans
