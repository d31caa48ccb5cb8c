#pragma once

#include <Eigen/Core>
#include <map>
#include <memory>
#include <utility>
#include <vector>

namespace floorscan::eval {

// Points of the plane in KD-trees (one per group: levels, opening types), for the
// near-neighbour queries of the scoring: a plan of thousands of rooms, or a room of 200 000
// vertices, must not cost a distance matrix of every pair. Non-finite points are left out.
class PointIndex {
public:
    explicit PointIndex(const std::vector<Eigen::Vector2d>& points,
                        const std::vector<int>* groups = nullptr);
    ~PointIndex();
    PointIndex(const PointIndex&) = delete;
    PointIndex& operator=(const PointIndex&) = delete;

    // Indices of the points of `group` within `radius` of `q` with their distances, nearest
    // first (ties by index); only the nearest `max_count` when it is > 0.
    std::vector<std::pair<int, double>> within(const Eigen::Vector2d& q, double radius,
                                               std::size_t max_count = 0, int group = 0) const;

private:
    struct Tree;
    const std::vector<Eigen::Vector2d>& points_;
    std::map<int, std::unique_ptr<Tree>> trees_;
};

}  // namespace floorscan::eval
