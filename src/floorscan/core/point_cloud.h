#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <limits>
#include <vector>

namespace floorscan {

using Vec3f = Eigen::Vector3f;
using Vec3d = Eigen::Vector3d;
using Vec2d = Eigen::Vector2d;
using Rgb8 = std::array<std::uint8_t, 3>;

// A point cloud as structure of arrays. Optional attributes are either empty or exactly as long
// as `positions`. Positions are float; `origin` (double) is added back to recover coordinates far
// from zero (LAS, georeferenced PLY) without losing precision: point_in_file = origin + position.
struct PointCloud {
    std::vector<Vec3f> positions;
    std::vector<Vec3f> normals;
    std::vector<Rgb8> colors;
    std::vector<float> intensities;
    Vec3d origin = Vec3d::Zero();

    std::size_t size() const { return positions.size(); }
    bool empty() const { return positions.empty(); }
    bool has_normals() const { return !normals.empty(); }
    bool has_colors() const { return !colors.empty(); }
    bool has_intensities() const { return !intensities.empty(); }

    void clear();
    // Appends point i of `other` (same attribute layout expected).
    void push_back_from(const PointCloud& other, std::size_t i);
    // Keeps the points whose index is listed, in that order.
    PointCloud select(const std::vector<std::size_t>& indices) const;
    // Checks the attribute arrays are empty or as long as positions.
    bool consistent() const;
};

// An indexed triangle mesh (faces with more corners are triangulated by the readers).
struct TriangleMesh {
    std::vector<Vec3f> vertices;
    std::vector<std::array<std::uint32_t, 3>> triangles;
    std::vector<Rgb8> vertex_colors;
};

// Axis-aligned bounds.
struct Bounds3 {
    Vec3d min = Vec3d::Constant(std::numeric_limits<double>::infinity());
    Vec3d max = Vec3d::Constant(-std::numeric_limits<double>::infinity());
    void extend(const Vec3d& p) {
        min = min.cwiseMin(p);
        max = max.cwiseMax(p);
    }
    bool valid() const { return (min.array() <= max.array()).all(); }
    Vec3d extent() const { return valid() ? Vec3d(max - min) : Vec3d::Zero(); }
};

Bounds3 bounds_of(const PointCloud& cloud);

}  // namespace floorscan
