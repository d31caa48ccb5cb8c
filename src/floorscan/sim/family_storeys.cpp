#include <algorithm>
#include <cmath>
#include <utility>

#include "floorscan/sim/families.h"

namespace floorscan::sim {

namespace {

double thickness(Dice& d, double lo, double hi) {
    return std::round(d.uniform(lo, hi) * 100) / 100;
}

void set_height(LayoutLevel& level, const std::string& id, double height) {
    for (auto& w : level.walls) {
        if (w.id == id) w.height = height;
    }
}

// One storey of two rooms split at x = split: outer walls, the dividing wall with an open door,
// windows; returns the ids (bottom, right, top, left, middle).
std::vector<std::string> two_rooms(LevelBuilder& b, Dice& d, double w, double dd, double split,
                                   double t, const std::string& name_a, const std::string& name_b) {
    double h = t / 2;
    Vec2 c0(-h, -h), c1(w + h, -h), c2(w + h, dd + h), c3(-h, dd + h);
    std::vector<std::string> ids{b.wall(c0, c1, t), b.wall(c1, c2, t), b.wall(c2, c3, t),
                                 b.wall(c3, c0, t)};
    ids.push_back(b.wall({split, -h}, {split, dd + h}, 0.12));
    b.room(name_a, {c0, {split, -h}, {split, dd + h}, c3});
    b.room(name_b, {{split, -h}, c1, c2, {split, dd + h}});
    b.door(ids[4], {split, d.uniform(0.55, 0.8) * dd}, 0.85, true, {split + 1, dd / 2});
    b.window(ids[2], {0.5 * split, dd + h}, std::min(1.4, split - 1.5));
    b.window(ids[1], {w + h, dd / 2}, std::min(1.2, dd - 1.5));
    return ids;
}

}  // namespace

// Two storeys of two rooms; a straight stair along the ground floor's bottom wall rises to the
// upper floor, which has a hole over it and a railing beside the hole.
Layout stairs_family(Dice& d) {
    double t = thickness(d, 0.2, 0.3), h = d.uniform(2.5, 2.8), slab = d.uniform(0.2, 0.35);
    double rise = h + slab;
    int steps = static_cast<int>(std::ceil(rise / 0.19));
    double tread = d.uniform(0.25, 0.29), run = steps * tread, width = d.uniform(0.9, 1.1);
    double x0 = t / 2 + d.uniform(0.8, 1.2);
    double split = std::max(d.uniform(4, 6), x0 + run + 1.0);  // a landing at the top
    double w = split + d.uniform(3, 4.5), dd = d.uniform(5, 7.5);
    Layout layout;
    for (int k = 0; k < 2; ++k) {
        double floor_z = k == 0 ? 0 : rise;
        LayoutLevel level =
            make_level(k == 0 ? "Ground floor" : "First floor", floor_z, floor_z + h);
        level.slab_thickness = slab;
        LevelBuilder b(level);
        auto ids = two_rooms(b, d, w, dd, split, t, k == 0 ? "Hall" : "Landing",
                             k == 0 ? "Living room" : "Bedroom");
        Vec2 inside(0.5 * split, dd / 2);
        LayoutStair stair;
        stair.id = "stair";
        stair.start = {x0, t / 2 + width / 2};
        stair.length = run;
        stair.width = width;
        stair.steps = steps;
        b.reserve(
            rect({x0 + run / 2, t / 2 + width / 2}, Vec2(1, 0), run / 2 + 0.3, width / 2 + 0.4));
        if (k == 0) {
            level.stairs.push_back(stair);
            b.door(ids[3], {-t / 2, 0.65 * dd}, 0.9, false, inside);
        } else {
            // The railing along the hole's open side.
            double y = t / 2 + width + 0.03;
            std::string rail = b.wall({x0, y}, {x0 + run, y}, 0.05);
            set_height(level, rail, 1.0);
        }
        b.against(FurnitureKind::kSofa, {1.8, 0.9, 0.85}, ids[2], {split + 1.5, dd + t / 2},
                  {split + 1, dd / 2});
        layout.levels.push_back(level);
    }
    return turned_and_moved(std::move(layout), d);
}

// A living room two storeys high beside two storeys of one room each; the upper room is a gallery
// open to the tall room over a railing, or closed by a wall with an inner window.
Layout double_height_family(Dice& d) {
    double t = thickness(d, 0.2, 0.3), h = d.uniform(2.5, 2.8), slab = 0.3;
    double w = d.uniform(8, 11), dd = d.uniform(5.5, 8), xa = d.uniform(0.45, 0.6) * w;
    double tall = 2 * h + slab, half = t / 2;
    Layout layout;
    LayoutLevel ground = make_level("Ground floor", 0, h);
    {
        LevelBuilder b(ground);
        Vec2 c0(-half, -half), c1(w + half, -half), c2(w + half, dd + half), c3(-half, dd + half);
        Vec2 m0(xa, -half), m1(xa, dd + half);
        std::string ba = b.wall(c0, m0, t), bb = b.wall(m0, c1, t), right = b.wall(c1, c2, t);
        std::string tb = b.wall(c2, m1, t), ta = b.wall(m1, c3, t), left = b.wall(c3, c0, t);
        std::string mid = b.wall(m0, m1, 0.12);
        for (const auto& id : {ba, ta, left}) set_height(ground, id, tall);
        for (const auto& id : {bb, right, tb, mid}) set_height(ground, id, h);
        b.room("Living room", {c0, m0, m1, c3});
        ground.rooms.back().ceiling = LayoutCeiling::flat(tall);
        b.room("Kitchen", {m0, c1, c2, m1});
        b.door(mid, {xa, 0.6 * dd}, 0.85, true, {xa + 1, dd / 2});
        b.door(left, {-half, 0.4 * dd}, 0.9, false, {1, dd / 2});
        b.window(ba, {0.5 * xa, -half}, std::min(1.6, xa - 1.5), 0.6, 2.4);
        b.window(ta, {0.5 * xa, dd + half}, std::min(1.4, xa - 1.5), h + slab + 0.9,
                 h + slab + 2.1);
        b.window(right, {w + half, dd / 2}, 1.0);
        // A downstand beam at the gallery edge, where the tall ceiling meets the upper room's.
        b.free_standing(FurnitureKind::kBox, {dd, 0.16, 0.3}, {xa, dd / 2}, 90, tall - 0.3);
        b.against(FurnitureKind::kSofa, {2.0, 0.9, 0.85}, ta, {0.5 * xa, dd + half}, {1, dd / 2});
    }
    layout.levels.push_back(ground);
    LayoutLevel upper = make_level("First floor", h + slab, tall);
    upper.slab_thickness = slab;
    {
        LevelBuilder b(upper);
        Vec2 m0(xa, -half), c1(w + half, -half), c2(w + half, dd + half), m1(xa, dd + half);
        b.wall(m0, c1, t);
        std::string right = b.wall(c1, c2, t);
        b.wall(c2, m1, t);
        bool gallery = d.chance(0.6);
        std::string edge = b.wall(m1, m0, 0.12);
        if (gallery) {
            set_height(upper, edge, 1.0);
        } else {
            b.window(edge, {xa, dd / 2}, std::min(2.0, dd - 2.0), 0.9, 2.1);
        }
        b.room(gallery ? "Gallery" : "Bedroom", {m0, c1, c2, m1});
        b.window(right, {w + half, dd / 2}, 1.0);
    }
    layout.levels.push_back(upper);
    return turned_and_moved(std::move(layout), d);
}

}  // namespace floorscan::sim
