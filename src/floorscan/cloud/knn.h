#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "floorscan/core/point_cloud.h"

namespace floorscan::cloud {

struct Neighbor {
    std::uint32_t index;
    float distance_sq;
};

// A KD-tree (nanoflann) over a vector of points, which must outlive the tree and stay unchanged.
// Queries are const and may run from several threads at once.
class KdTree {
public:
    explicit KdTree(const std::vector<Vec3f>& points, int leaf_size = 16);
    ~KdTree();
    KdTree(KdTree&&) noexcept;
    KdTree& operator=(KdTree&&) noexcept;
    KdTree(const KdTree&) = delete;
    KdTree& operator=(const KdTree&) = delete;

    std::size_t size() const;
    const std::vector<Vec3f>& points() const;

    // The k nearest points (fewer when the tree holds fewer), nearest first. The query point
    // itself is included when it belongs to the tree.
    void knn(const Vec3f& query, std::size_t k, std::vector<Neighbor>& out) const;
    std::vector<Neighbor> knn(const Vec3f& query, std::size_t k) const;
    // All points strictly closer than `radius`, nearest first when `sorted`.
    void radius(const Vec3f& query, float radius, std::vector<Neighbor>& out,
                bool sorted = true) const;
    std::vector<Neighbor> radius(const Vec3f& query, float radius) const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace floorscan::cloud
