#pragma once

#include "floorscan/core/point_cloud.h"

namespace floorscan::cloud {

struct NormalOptions {
    double radius = 0.06;      // m, neighbourhood for the PCA plane fit
    int min_neighbors = 5;     // fewer neighbours give a zero normal (unknown)
    void validate() const;
};

// Sets cloud.normals by principal component analysis of each point's neighbourhood (the
// eigenvector of the smallest covariance eigenvalue, Hoppe et al. 1992). The sign is unknown
// (not oriented); points with too few neighbours get a zero normal. Parallel (OpenMP).
void estimate_normals(PointCloud& cloud, const NormalOptions& options = {});

}  // namespace floorscan::cloud
