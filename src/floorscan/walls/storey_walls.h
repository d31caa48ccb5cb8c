#pragma once

#include <vector>

#include "floorscan/cloud/level.h"
#include "floorscan/core/point_cloud.h"
#include "floorscan/walls/faces.h"
#include "floorscan/walls/raster.h"
#include "floorscan/walls/walls.h"

namespace floorscan::walls {

// The part of the plan (x, y in the levelled frame, metres) that the storey's rasters cover.
struct PlanExtent {
    Vec2d min = Vec2d::Zero(), max = Vec2d::Zero();
};

// What the walls step finds on one storey.
struct StoreyWalls {
    std::vector<Direction> directions;  // refined by the faces' least squares
    std::vector<Face> faces;
    std::vector<WallFaces> walls;
    RayFreeSpace rays;     // free space swept by a single-position scan's rays, when it is one
    Raster side_free;      // the free-space image the faces' sides were probed in
    double spacing_m = 0;  // sampling spacing the scales followed; 0: not measured (dense scales)
};

// Median nearest-neighbour distance of the vertical points (m), 0 when fewer than two.
double vertical_spacing(const VerticalPoints& points);

// The floor, ceiling and extent of one storey as the rasters of later steps take them.
FreeSpaceInput storey_input(const PointCloud& levelled, const cloud::Storey& storey,
                            const PlanExtent& extent);

// Step "walls" of one storey: the vertical points between the floor and the highest ceiling,
// their dominant directions, the ray test from `viewpoint` (the input's origin in the levelled
// frame), the faces and the walls they pair into. The scale-dependent options follow the
// points' spacing (WallOptions::for_spacing), except in a single-position scan.
StoreyWalls detect_storey_walls(const PointCloud& levelled, const cloud::Storey& storey,
                                const PlanExtent& extent, const Vec3d& viewpoint,
                                const WallOptions& options, double ray_cell_m);

}  // namespace floorscan::walls
