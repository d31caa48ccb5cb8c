#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <unordered_map>
#include <utility>
#include <vector>

namespace floorscan::eval {

// Points of the plane hashed into square cells, for the near-neighbour queries of the scoring:
// a plan of thousands of rooms must not cost a distance matrix of every pair.
class PointGrid {
public:
    // `cell` > 0; non-finite points are left out.
    PointGrid(const std::vector<Eigen::Vector2d>& points, double cell);

    // Indices of the points within `radius` of `q` with their distances, nearest first; at most
    // `max_count` of them when it is > 0 (the nearest ones).
    std::vector<std::pair<int, double>> within(const Eigen::Vector2d& q, double radius,
                                               std::size_t max_count = 0) const;

private:
    std::uint64_t key(std::int64_t ix, std::int64_t iy) const;
    std::int64_t index(double v) const;

    const std::vector<Eigen::Vector2d>& points_;
    double cell_;
    std::unordered_map<std::uint64_t, std::vector<int>> cells_;
    std::int64_t lo_x_ = 0, hi_x_ = -1, lo_y_ = 0, hi_y_ = -1;  // occupied cell range
};

// A cell that keeps `points` a few per cell (their box's longer side over sqrt(n), twice), at
// least `min_cell`.
double grid_cell_for(const std::vector<Eigen::Vector2d>& points, double min_cell);

}  // namespace floorscan::eval
