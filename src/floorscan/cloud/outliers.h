#pragma once

#include <cstddef>
#include <vector>

#include "floorscan/core/point_cloud.h"

namespace floorscan::cloud {

struct OutlierOptions {
    double cell = 0.1;  // m, counting cell
    int min_neighbors =
        3;  // points with fewer others in the 3x3x3 cells around theirs are outliers
    void validate() const;
};

// Isolated-point removal: the indices of the points whose 3x3x3 block of counting cells holds at
// least min_neighbors other points. A block count rather than a fixed small radius keeps the
// sparse far walls of single-position scans while dropping stray returns; it costs O(1) per point.
std::vector<std::size_t> inlier_indices(const PointCloud& cloud,
                                        const OutlierOptions& options = {});

}  // namespace floorscan::cloud
