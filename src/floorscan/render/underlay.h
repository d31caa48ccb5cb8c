#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "floorscan/core/point_cloud.h"
#include "floorscan/model/floor_plan.h"

namespace floorscan::render {

// What the scan looks like under the plan: per level the wall-height slice as a density raster
// in plan coordinates, and a thinned set of the scan's points for the viewer's 3D view.
struct DensityRaster {
    double cell_m = 0.02;
    model::Vec2 origin = model::Vec2::Zero();  // plan frame: the outer corner of cell (0, 0)
    int width = 0;                             // cells along x
    int height = 0;                            // cells along y
    std::vector<float> count;                  // points per cell, row-major, row 0 at origin.y
    float max_count = 0;
    bool empty() const { return width == 0 || height == 0; }
};

struct ScanUnderlay {
    std::vector<DensityRaster> levels;    // one per plan level, in the plan's order
    std::vector<Eigen::Vector3f> points;  // plan frame (z up), thinned
};

struct StoreyHeights {
    double floor_z = 0;    // m, plan frame
    double ceiling_z = 0;  // m
    // The part of the plane the raster covers (plan frame, m); an empty box (min > max) takes
    // the slice's points' extent.
    model::Vec2 min = model::Vec2::Constant(1e300);
    model::Vec2 max = model::Vec2::Constant(-1e300);
};

struct UnderlayOptions {
    double cell_m = 0.02;              // raster cell (m)
    double slice_low_m = 1.0;          // slice from floor + this ...
    double slice_high_m = 0.25;        // ... to ceiling - this (m): walls, above most furniture
    std::size_t max_points = 60000;    // thinned points for the 3D view
    std::size_t max_cells = 16000000;  // a raster is coarsened to stay within this
};

// The underlay of a levelled cloud whose positions are plan coordinates (the plan pipeline's
// cloud after levelling), one raster per storey.
ScanUnderlay scan_underlay(const PointCloud& cloud_in_plan,
                           const std::vector<StoreyHeights>& storeys,
                           const UnderlayOptions& options = {});

// The plan's levels' floor and ceiling heights, in order, each with the extent of its walls and
// rooms grown by `margin_m` (scattered points beyond the building are not drawn).
std::vector<StoreyHeights> storey_heights(const model::FloorPlan& plan, double margin_m = 0.5);

}  // namespace floorscan::render
