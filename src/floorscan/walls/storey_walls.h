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
    RayFreeSpace rays;      // free space swept by a single-position scan's rays, when it is one
    Raster side_free;       // the free-space image the faces' sides were probed in
    SampleSpacing spacing;  // what the scales followed; zeros: not measured (dense scales)
    double band_low_z = 0, band_high_z = 0;  // the wall band the faces were found in
    bool band_moved = false;  // reaching down to where the walls were seen (seen_band_low)
};

// The sampling spacing of points on surfaces (m): the larger of cloud::surface_spacing and the
// median nearest-neighbour distance; 0 when fewer than nine points.
double sample_spacing(const std::vector<Vec3f>& points);
// The free-space image the faces' sides are probed in (free_space, or sparse_free_space over the
// band points when options.side_floor_radius_m > 0).
Raster side_image(const VerticalPoints& points, const FreeSpaceInput& input,
                  const WallOptions& options);
// The spacing of a storey's band points and of its floor and ceiling points.
SampleSpacing storey_spacing(const VerticalPoints& points, const FreeSpaceInput& input,
                             const WallOptions& options);

// The bottom of the wall band (z, m) reaching down to where the walls were seen: the storey's band
// (wall_band) when it holds at least options.band_min_seen_share of the wall points per height of
// the best-seen window of the band's height above band_min_above_floor, else the bottom of the
// highest window holding band_moved_seen_share of them. A short-range sensor carried through a
// tall hall sees the upper walls only from afar; the band then spans from there to its top under
// the ceiling (above windows seen below it). Heights are the points' band_z (set_band_heights).
double seen_band_low(const VerticalPoints& points, double floor_z, double ceiling_low_z,
                     const WallOptions& options);

// The vertical points within the wall band [z_lo, z_hi], and the floor and ceiling points that
// the free-space images count (horizontal_counts), as 3D positions.
std::vector<Vec3f> band_points(const VerticalPoints& points, double z_lo, double z_hi);
std::vector<Vec3f> horizontal_points(const FreeSpaceInput& input);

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
