#pragma once

#include <cstddef>
#include <vector>

#include "floorscan/core/point_cloud.h"

namespace floorscan::cloud {

struct OutlierOptions {
    double radius = 0.08;   // m
    int min_neighbors = 4;  // points with fewer neighbours within radius are outliers
    void validate() const;
};

// Radius outlier removal: the indices of the points that have at least min_neighbors others
// within radius. Meant for a voxel-downsampled cloud, where neighbour counts are density-neutral.
std::vector<std::size_t> inlier_indices(const PointCloud& cloud, const OutlierOptions& options = {});

}  // namespace floorscan::cloud
