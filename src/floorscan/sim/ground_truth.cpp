#include <algorithm>
#include <cmath>

#include "floorscan/core/geometry.h"
#include "floorscan/sim/scene.h"
#include "floorscan/sim/scene_mesh.h"

namespace floorscan::sim {

namespace {

using nlohmann::json;

model::Room gt_room(const SceneRoom& room) {
    model::Room r;
    r.id = room.id;
    r.name = room.name;
    r.polygon = room.polygon;
    model::finish_room_geometry(r);
    r.ceiling_min_m = room.ceiling.low;
    r.ceiling_max_m = room.ceiling.top();
    r.ceiling_height_m = room.ceiling.low;
    if (!room.ceiling.sloped()) return r;
    // Median over the floor area, from a 2 cm grid.
    Eigen::AlignedBox2d box;
    for (const auto& p : room.polygon) box.extend(p);
    std::vector<double> heights;
    for (double x = box.min().x() + 0.01; x < box.max().x(); x += 0.02) {
        for (double y = box.min().y() + 0.01; y < box.max().y(); y += 0.02) {
            if (geometry::point_in_polygon({x, y}, room.polygon))
                heights.push_back(room.ceiling_height_at({x, y}));
        }
    }
    if (!heights.empty()) {
        std::nth_element(heights.begin(), heights.begin() + heights.size() / 2, heights.end());
        r.ceiling_height_m = heights[heights.size() / 2];
    }
    return r;
}

json points_json(const std::vector<Vec2>& polygon) {
    json out = json::array();
    for (const auto& p : polygon) out.push_back({p.x(), p.y()});
    return out;
}

// Stairs, floor holes and rooms left out of the walk, which the scorer reads from gt.json's
// top level: stairs are no rooms, and floor over a hole is no floor.
void add_extras(const Layout& layout, const Scene& scene, model::FloorPlan& plan) {
    json stairs = json::array(), voids = json::array(), unscanned = json::array();
    for (std::size_t li = 0; li < layout.levels.size(); ++li) {
        const LayoutLevel& level = layout.levels[li];
        for (const auto& st : level.stairs) {
            double rise = st.rise ? *st.rise : layout.levels[li + 1].floor_z - level.floor_z;
            json j = {
                {"id", st.id},       {"level", li},    {"polygon", points_json(st.footprint())},
                {"steps", st.steps}, {"rise_m", rise}, {"width_m", st.width}};
            if (!st.rise) j["to_level"] = li + 1;
            stairs.push_back(j);
        }
        for (const auto& hole : floor_holes(layout, li))
            voids.push_back({{"level", li}, {"polygon", points_json(hole)}});
    }
    for (const auto& room : scene.rooms) {
        if (!room.scanned)
            unscanned.push_back(
                {{"level", room.level}, {"id", room.id}, {"polygon", points_json(room.polygon)}});
    }
    if (!stairs.empty()) plan.extra["stairs"] = stairs;
    if (!voids.empty()) plan.extra["floor_voids"] = voids;
    if (!unscanned.empty()) plan.extra["unscanned_rooms"] = unscanned;
}

model::Opening gt_opening(const LayoutLevel& level, const LayoutOpening& o) {
    const LayoutWall* w = nullptr;
    for (const auto& c : level.walls) {
        if (c.id == o.wall) w = &c;
    }
    model::Opening op;
    op.id = o.id;
    op.type = o.kind == OpeningKind::kDoor     ? model::OpeningType::kDoor
              : o.kind == OpeningKind::kWindow ? model::OpeningType::kWindow
                                               : model::OpeningType::kOpening;
    op.wall = o.wall;
    op.center = w->start + o.at * (w->end - w->start).normalized();
    op.width_m = o.width;
    op.bottom_m = o.bottom;
    op.top_m = o.top;
    return op;
}

}  // namespace

model::FloorPlan ground_truth(const Layout& layout, const Scene& scene) {
    model::FloorPlan plan;
    plan.schema = "floorscan.gt/1";
    for (std::size_t li = 0; li < layout.levels.size(); ++li) {
        const LayoutLevel& level = layout.levels[li];
        model::Level out;
        out.name = level.name;
        out.floor_z = level.floor_z;
        out.ceiling_z = level.ceiling_z;
        for (const auto& room : scene.rooms) {
            if (room.level == li && room.scanned) out.rooms.push_back(gt_room(room));
        }
        for (const auto& w : level.walls) {
            model::Wall wall;
            wall.id = w.id;
            wall.start = w.start;
            wall.end = w.end;
            wall.thickness_m = w.thickness;
            wall.height_m = wall_height(level, w);
            wall.observed_fraction = 1.0;
            out.walls.push_back(wall);
        }
        for (const auto& o : level.openings) out.openings.push_back(gt_opening(level, o));
        plan.levels.push_back(std::move(out));
    }
    add_extras(layout, scene, plan);
    return plan;
}

}  // namespace floorscan::sim
