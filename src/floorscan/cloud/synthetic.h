#pragma once

#include <cstdint>
#include <vector>

#include "floorscan/core/point_cloud.h"

namespace floorscan::cloud {

// Simple synthetic scans with exactly known geometry, for unit tests and benchmarks of the plan
// stages (the full capture simulator with occlusion and sensor models is `floorscan simulate`).
// Surfaces are sampled uniformly: each room's wall faces (its interior boundary), floor and
// ceiling; doors and windows are holes in the faces; boxes are furniture that hides the walls
// and floor behind them.
struct SyntheticOpening {
    Vec2d center = Vec2d::Zero();  // on a room boundary, in the scene frame
    double width = 0.9;
    double bottom = 0;  // above the floor (0 for doors)
    double top = 2.05;
    double depth = 0.2;  // wall thickness, to sample the floor of a doorway between two rooms
};

struct SyntheticBox {
    Vec2d min = Vec2d::Zero();
    Vec2d max = Vec2d::Zero();
    double height = 0.8;
};

struct SyntheticScene {
    std::vector<std::vector<Vec2d>> rooms;  // interior polygons (any orientation)
    std::vector<SyntheticOpening> openings;
    std::vector<SyntheticBox> boxes;
    double floor_z = 0;
    double ceiling_z = 2.6;
    double spacing = 0.02;    // m, mean distance between samples
    double noise = 0.003;     // m, Gaussian sigma of every coordinate
    double drift = 0;         // m, half the points shifted by this (doubled faces)
    double rotation_deg = 0;  // about z, applied last (with `offset`)
    double tilt_deg = 0;      // about x, applied last
    Vec3d offset = Vec3d::Zero();
    std::uint32_t seed = 1;
};

// The scene sampled, then rotated and offset: point = R_z(rotation) R_x(tilt) p + offset.
PointCloud make_synthetic_scan(const SyntheticScene& scene);

// The interior polygon of an axis-aligned rectangle, counter-clockwise.
std::vector<Vec2d> rectangle(double x0, double y0, double x1, double y1);

}  // namespace floorscan::cloud
