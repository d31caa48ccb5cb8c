#pragma once

#include "floorscan/core/point_cloud.h"

namespace floorscan::cloud {

struct NormalOptions {
    double radius = 0.06;      // m, neighbourhood for the PCA plane fit
    int min_neighbors = 5;     // fewer within radius: the sparse_k nearest are used instead
    int sparse_k = 12;
    double sparse_radius = 0.3;  // m, farther neighbours are not used; none: a zero normal
    void validate() const;
};

// Sets cloud.normals by principal component analysis of each point's neighbourhood (the
// eigenvector of the smallest covariance eigenvalue, Hoppe et al. 1992). The sign is unknown
// (not oriented); points with too few neighbours get a zero normal. Parallel (OpenMP).
// The radius search runs on a hash grid; only points of sparse regions use a KD-tree.
void estimate_normals(PointCloud& cloud, const NormalOptions& options = {});

}  // namespace floorscan::cloud
