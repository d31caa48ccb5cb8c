#include "floorscan/cloud/voxel.h"

#include <cmath>
#include <limits>

#include "floorscan/core/error.h"

namespace floorscan::cloud {

namespace {
constexpr std::uint32_t kEmpty = std::numeric_limits<std::uint32_t>::max();

std::size_t hash_key(std::int64_t x, std::int64_t y, std::int64_t z) {
    auto h = static_cast<std::uint64_t>(x) * 0x9E3779B97F4A7C15ull;
    h ^= static_cast<std::uint64_t>(y) * 0xC2B2AE3D27D4EB4Full + (h << 6) + (h >> 2);
    h ^= static_cast<std::uint64_t>(z) * 0x165667B19E3779F9ull + (h << 6) + (h >> 2);
    return static_cast<std::size_t>(h ^ (h >> 29));
}
}  // namespace

VoxelGrid::VoxelGrid(double voxel) : voxel_(voxel), inv_(1.0 / voxel) {
    if (!(voxel > 0) || !std::isfinite(voxel)) {
        throw UsageError("cloud", "", "", "voxel size must be positive and finite");
    }
    table_.assign(1024, kEmpty);
    mask_ = table_.size() - 1;
}

void VoxelGrid::grow() {
    std::vector<std::uint32_t> table(table_.size() * 2, kEmpty);
    std::size_t mask = table.size() - 1;
    for (std::uint32_t s = 0; s < keys_.size(); ++s) {
        const Key& k = keys_[s];
        std::size_t h = hash_key(k.x, k.y, k.z) & mask;
        while (table[h] != kEmpty) h = (h + 1) & mask;
        table[h] = s;
    }
    table_.swap(table);
    mask_ = mask;
}

std::uint32_t VoxelGrid::slot_for(const Key& key) {
    std::size_t h = hash_key(key.x, key.y, key.z) & mask_;
    while (true) {
        std::uint32_t s = table_[h];
        if (s == kEmpty) break;
        if (keys_[s] == key) return s;
        h = (h + 1) & mask_;
    }
    if (keys_.size() >= kEmpty - 1) {
        throw ProcessingError("cloud", "", "", "too many occupied voxels (2^32)");
    }
    auto s = static_cast<std::uint32_t>(keys_.size());
    table_[h] = s;
    keys_.push_back(key);
    count_.push_back(0);
    sum_.emplace_back(Vec3d::Zero());
    if (normals_) normal_sum_.emplace_back(Vec3f::Zero());
    if (colors_) color_sum_.push_back({0, 0, 0});
    if (intensities_) intensity_sum_.push_back(0.0);
    if (keys_.size() * 2 > table_.size()) grow();
    return s;
}

void VoxelGrid::add(const PointCloud& cloud) {
    if (cloud.empty()) return;
    if (!started_) {
        started_ = true;
        origin_ = cloud.origin;
        normals_ = cloud.has_normals();
        colors_ = cloud.has_colors();
        intensities_ = cloud.has_intensities();
    }
    // Chunks announced with one layout; a chunk that lacks an attribute contributes zeros.
    const Vec3d shift = cloud.origin - origin_;
    constexpr double kMaxIndex = 4e18;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        const Vec3f& p = cloud.positions[i];
        if (!p.allFinite()) continue;
        Vec3d local = p.cast<double>() + shift;
        Vec3d abs = local + origin_;
        Vec3d f = (abs * inv_).array().floor();
        if (!(f.cwiseAbs().maxCoeff() < kMaxIndex)) continue;
        Key key{static_cast<std::int64_t>(f.x()), static_cast<std::int64_t>(f.y()),
                static_cast<std::int64_t>(f.z())};
        std::uint32_t s = slot_for(key);
        ++count_[s];
        sum_[s] += local;
        if (normals_ && cloud.has_normals()) normal_sum_[s] += cloud.normals[i];
        if (colors_ && cloud.has_colors()) {
            for (int k = 0; k < 3; ++k) color_sum_[s][k] += cloud.colors[i][k];
        }
        if (intensities_ && cloud.has_intensities()) intensity_sum_[s] += cloud.intensities[i];
    }
    added_ += cloud.size();
}

PointCloud VoxelGrid::take() {
    PointCloud out;
    out.origin = origin_;
    std::size_t n = count_.size();
    out.positions.resize(n);
    if (normals_) out.normals.resize(n);
    if (colors_) out.colors.resize(n);
    if (intensities_) out.intensities.resize(n);
    for (std::size_t s = 0; s < n; ++s) {
        double c = count_[s];
        out.positions[s] = (sum_[s] / c).cast<float>();
        if (normals_) {
            float len = normal_sum_[s].norm();
            out.normals[s] = len > 1e-6f ? Vec3f(normal_sum_[s] / len) : Vec3f::Zero();
        }
        if (colors_) {
            for (int k = 0; k < 3; ++k) {
                out.colors[s][k] = static_cast<std::uint8_t>(std::lround(color_sum_[s][k] / c));
            }
        }
        if (intensities_) out.intensities[s] = static_cast<float>(intensity_sum_[s] / c);
    }
    *this = VoxelGrid(voxel_);
    return out;
}

PointCloud voxel_downsample(const PointCloud& cloud, double voxel) {
    VoxelGrid grid(voxel);
    grid.add(cloud);
    return grid.take();
}

}  // namespace floorscan::cloud
