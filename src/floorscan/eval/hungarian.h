#pragma once

#include <Eigen/Core>
#include <utility>
#include <vector>

namespace floorscan::eval {

// Minimum-cost one-to-one assignment of the rows of `cost` to its columns (Kuhn-Munkres with
// potentials, O(n^2 m) for n <= m). Rectangular matrices are fine: every row of the smaller side
// is assigned. Returns, for each row, its column or -1. Costs must be finite.
std::vector<int> assign_min_cost(const Eigen::MatrixXd& cost);

// One-to-one matching of pairs whose distance is at most `tolerance`: the largest number of such
// pairs, and among those the smallest total distance. Returns (row, column) pairs.
std::vector<std::pair<int, int>> match_within(const Eigen::MatrixXd& distance, double tolerance);

}  // namespace floorscan::eval
