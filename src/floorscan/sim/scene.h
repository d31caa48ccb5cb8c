#pragma once

#include <string>
#include <vector>

#include "floorscan/model/floor_plan.h"
#include "floorscan/sim/layout.h"
#include "floorscan/sim/raycast.h"

namespace floorscan::sim {

// A room as built: its interior polygon (counter-clockwise, on the wall inner faces) and ceiling.
struct SceneRoom {
    std::string id;
    std::string name;
    std::size_t level = 0;
    std::vector<Vec2> polygon;
    LayoutCeiling ceiling;            // heights above the level floor
    Vec2 rise_origin = Vec2::Zero();  // sloped ceilings: where the height is `low`
    double rise_span = 1;             // distance along the rise direction from low to high
    bool scanned = true;              // false: never entered by the walk, not in gt.json
    double ceiling_height_at(const Vec2& p) const;  // above the level floor
    // Where the ceiling bends (gable ridge, cap edges), as offsets along the rise direction.
    std::vector<double> ceiling_kinks() const;
};

// A doorway the capture walks through.
struct SceneDoor {
    std::size_t level = 0;
    Vec2 center = Vec2::Zero();  // on the wall centre line
    Vec2 normal = Vec2::Zero();  // across the wall (the wall's left side)
    double width = 0;
    double thickness = 0;
    int room_left = -1;  // index into Scene::rooms on the normal's side, -1 outside
    int room_right = -1;
};

// The triangulated building: every surface the sensor can see, with its acceleration structure.
struct Scene {
    std::vector<Triangle> triangles;
    std::vector<SceneRoom> rooms;
    std::vector<SceneDoor> doors;
    // Furniture footprints per level (world xy), which sensor positions keep away from.
    std::vector<std::vector<std::vector<Vec2>>> obstacles;
    std::vector<double> level_floor_z;
    Eigen::AlignedBox3d bounds;
    Bvh bvh;
};

Scene build_scene(const Layout& layout);

// A wall's height above its level's floor: its own, else the level's highest ceiling.
double wall_height(const LayoutLevel& level, const LayoutWall& wall);

// The exact plan of the layout in the model of floor_plan.h (schema "floorscan.gt/1"), in the
// layout's world frame; the caller fills `frame` and `input`.
model::FloorPlan ground_truth(const Layout& layout, const Scene& scene);

// Interior polygon of a room outline: each edge moved inward by half the thickness of the wall it
// lies on. Throws FormatError naming `source` when an edge lies on no wall.
std::vector<Vec2> interior_polygon(const LayoutLevel& level, const std::vector<Vec2>& outline,
                                   const std::string& source, const std::string& where);

}  // namespace floorscan::sim
