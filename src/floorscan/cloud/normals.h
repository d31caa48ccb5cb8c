#pragma once

#include "floorscan/core/point_cloud.h"

namespace floorscan::cloud {

struct NormalOptions {
    double radius = 0.06;   // m, neighbourhood for the PCA plane fit
    int min_neighbors = 5;  // fewer within radius: the sparse_k nearest are used instead
    int sparse_k = 12;
    // The k of sparse points on a lattice (voxel-map centres: most nearest-neighbour distances
    // equal): a wall at an angle to the grid is a staircase of centres, whose fits over 12 (a
    // step or two) lean 10-15 degrees towards the grid's axes and read as extra wall directions
    // (bench/accuracy, hard-voxel-map); 30 span a few pitches. Irregular sparse samples (the far
    // walls of a single-position scan, in scan lines) keep sparse_k. 0: sparse_k always.
    int lattice_k = 30;
    double sparse_radius = 0.3;  // m, farther neighbours are not used; none: a zero normal
    // m, points within one cube of this size share one fit, centred on their mean (0: one fit
    // per point). It moves a neighbourhood's centre by at most the cube's diagonal (4.3 cm at
    // 0.025, mostly far less); on the 10 M-point demo the step fell from 4.1 to 2.4 s CPU. 0.03
    // saved more but cost accuracy on doubled (drifted) walls: bench/accuracy,
    // apartment-4-kv1-drift.
    double share_cube = 0.025;
    void validate() const;
};

// Sets cloud.normals by principal component analysis of each point's neighbourhood (the
// eigenvector of the smallest covariance eigenvalue, Hoppe et al. 1992). The sign is unknown
// (not oriented); points with too few neighbours get a zero normal. Parallel (OpenMP).
// The radius search runs on a hash grid; only points of sparse regions use a KD-tree. Points of
// one `share_cube` get the same normal.
void estimate_normals(PointCloud& cloud, const NormalOptions& options = {});

}  // namespace floorscan::cloud
