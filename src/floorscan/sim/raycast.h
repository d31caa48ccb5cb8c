#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

namespace floorscan::sim {

using Vec3 = Eigen::Vector3d;

// What a surface is, for colours and for the simulator's bookkeeping.
enum class SurfaceKind : std::uint8_t {
    kWall,
    kFloor,
    kCeiling,
    kFurniture,
    kDoorLeaf,
    kSlab,
    kStair
};

struct Triangle {
    Vec3 a, b, c;
    SurfaceKind kind = SurfaceKind::kWall;
    std::uint32_t object = 0;  // index of the wall, room or furniture item it belongs to
};

struct RayHit {
    double t = 0;  // ray parameter: hit = origin + t * direction (direction need not be unit)
    std::uint32_t triangle = 0;
};

// Moeller & Trumbore (1997), two-sided. Returns t in (t_min, t_max) or a negative value.
double intersect_triangle(const Triangle& tri, const Vec3& origin, const Vec3& direction,
                          double t_min, double t_max);

// A bounding-volume hierarchy over triangles (binned surface-area heuristic), for the nearest
// hit of many rays. Immutable after construction and safe to query from several threads.
class Bvh {
public:
    Bvh() = default;
    explicit Bvh(const std::vector<Triangle>& triangles);

    // Nearest hit with t in (t_min, t_max).
    bool intersect(const Vec3& origin, const Vec3& direction, double t_min, double t_max,
                   RayHit& hit) const;
    std::size_t node_count() const { return nodes_.size(); }

private:
    struct Node {
        Eigen::Vector3f lo, hi;
        std::uint32_t first = 0;  // leaf: first index into triangles_; inner: right child
        std::uint32_t count = 0;  // leaf: triangle count; inner: 0
    };
    std::uint32_t build(std::uint32_t begin, std::uint32_t end, std::vector<std::uint32_t>& order,
                        const std::vector<Vec3>& centroids,
                        const std::vector<Eigen::AlignedBox3d>& boxes);

    // A copy in leaf order, so that the hierarchy does not point into its caller's storage.
    std::vector<Triangle> triangles_;
    std::vector<std::uint32_t> original_index_;
    std::vector<Node> nodes_;
};

}  // namespace floorscan::sim
