#pragma once

#include <cstddef>

#include "floorscan/core/point_cloud.h"

namespace floorscan::cloud {

// Which part of a scan the plan's images cover. Stray returns far outside (through a window, a
// reflection, a few clusters a kilometre away) must not size the images: memory would grow with
// the square of their distance.
struct ExtentOptions {
    double cell_m = 0.5;              // m, coarse occupancy cell
    std::size_t min_cell_points = 1;  // a cell with fewer points is noise
    int bridge_cells = 2;             // occupied cells this close (in cells) belong together
    double min_cluster_share = 0.01;  // smaller clusters are left out, unless near the core
    double near_m = 30;               // m, small clusters this close to the core stay in
    double margin_m = 0;              // m, added on every side (images add their own)
    double max_raster_cells = 200e6;  // cells of the finest plan image; beyond it: an error
    void validate() const;
};

// Horizontal bounds, in the cloud's own coordinates (positions, not origin + position).
struct Extent2 {
    Vec2d min = Vec2d::Zero();
    Vec2d max = Vec2d::Zero();
    std::size_t points_inside = 0;
    std::size_t points_outside = 0;  // left out of the images
};

// The dense core of the scan in x, y: points are counted per coarse cell; cells holding at least
// min_cell_points are joined into clusters (cells within bridge_cells of each other); clusters
// holding at least min_cluster_share of the points in such cells form the core (the largest
// always), smaller clusters within near_m of the core's box stay with it (the sparse far returns
// of a single-position scan, which its rays use), and the extent is the bounds of their points
// grown by margin_m: without stray parts, exactly the bounding box. Runs in O(points).
Extent2 dense_extent(const PointCloud& cloud, const ExtentOptions& options = {});

// dense_extent(), logged, and checked against the cap: throws ProcessingError (stage "walls")
// when an image of `finest_cell_m` cells over it would exceed options.max_raster_cells.
Extent2 raster_extent(const PointCloud& cloud, const ExtentOptions& options, double finest_cell_m);

}  // namespace floorscan::cloud
