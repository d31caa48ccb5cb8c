#pragma once

#include <cstdint>
#include <vector>

#include "floorscan/core/point_cloud.h"

namespace floorscan::cloud {

// Median distance from a point to its nearest other point (in the points' units), measured at
// up to `queries` random points. For clouds above `max_tree_points` the tree holds every point
// of randomly chosen cells of a coarse 32^3 grid over the cloud, up to that many points: random
// thinning would change the spacing being measured, whole cells keep it (only queries near a
// cell border can miss a neighbour, which barely moves the median). Duplicate points
// (distance 0) are skipped. 0 when fewer than two distinct points.
double median_spacing(const std::vector<Vec3f>& points, std::size_t queries = 20000,
                      std::size_t max_tree_points = 2000000, std::uint64_t seed = 1);

// The side of the square of surface that each sample covers, for points sampling surfaces:
// sqrt(pi / k) times the median distance to the k-th nearest other point (k samples in a disc of
// that radius). Unlike the nearest-neighbour distance it holds for irregular sampling: random
// samples of density rho per m^2 lie a median 0.47 / sqrt(rho) from their nearest neighbour, but
// each covers 1 / sqrt(rho); on a square grid of spacing h it gives 0.89 h. Sampled as
// median_spacing; 0 when fewer than k + 1 points.
double surface_spacing(const std::vector<Vec3f>& points, int k = 8, std::size_t queries = 20000,
                       std::size_t max_tree_points = 2000000, std::uint64_t seed = 1);

}  // namespace floorscan::cloud
