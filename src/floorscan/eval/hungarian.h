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

// A candidate pair of a sparse assignment problem.
struct SparseEdge {
    int col;
    double cost;  // >= 0
};

// Minimum-cost assignment where row i may take one of the columns listed in rows[i] or stay
// unassigned at `unassigned_cost` (>= 0): the same optimum as assign_min_cost over a matrix with
// unassigned_cost in every unlisted cell, found by shortest augmenting paths (Dijkstra with
// potentials) over the listed pairs only, so that a thousand rooms that each overlap a few
// cost a few thousand steps, not 10^9. Returns, for each row, its column or -1.
// With `max_steps` > 0 a row whose shortest augmenting path is not found within that many
// Dijkstra steps stays unassigned (an approximation, for fits over wrong hypotheses, where the
// pairs are many and ambiguous and only their rough count matters).
std::vector<int> assign_sparse(int cols, const std::vector<std::vector<SparseEdge>>& rows,
                               double unassigned_cost, std::size_t max_steps = 0);

// match_within() for points: pairs within `tolerance` are found on a grid, then matched by
// assign_sparse. `group_a` / `group_b` (optional, else all 0) keep points of different groups
// (levels, opening types) apart. With `max_candidates` > 0 each point of `a` considers only its
// nearest that many (for wide gates over many points, where the optimum is not the point).
std::vector<std::pair<int, int>> match_points_within(
    const std::vector<Eigen::Vector2d>& a, const std::vector<Eigen::Vector2d>& b, double tolerance,
    const std::vector<int>* group_a = nullptr, const std::vector<int>* group_b = nullptr,
    std::size_t max_candidates = 0, std::size_t max_steps = 0);

}  // namespace floorscan::eval
