#include "floorscan/core/point_cloud.h"

namespace floorscan {

void PointCloud::clear() {
    positions.clear();
    normals.clear();
    colors.clear();
    intensities.clear();
}

void PointCloud::push_back_from(const PointCloud& other, std::size_t i) {
    positions.push_back(other.positions[i]);
    if (other.has_normals()) normals.push_back(other.normals[i]);
    if (other.has_colors()) colors.push_back(other.colors[i]);
    if (other.has_intensities()) intensities.push_back(other.intensities[i]);
}

PointCloud PointCloud::select(const std::vector<std::size_t>& indices) const {
    PointCloud out;
    out.origin = origin;
    out.positions.reserve(indices.size());
    if (has_normals()) out.normals.reserve(indices.size());
    if (has_colors()) out.colors.reserve(indices.size());
    if (has_intensities()) out.intensities.reserve(indices.size());
    for (std::size_t i : indices) out.push_back_from(*this, i);
    return out;
}

bool PointCloud::consistent() const {
    auto ok = [&](std::size_t n) { return n == 0 || n == positions.size(); };
    return ok(normals.size()) && ok(colors.size()) && ok(intensities.size());
}

Bounds3 bounds_of(const PointCloud& cloud) {
    Bounds3 b;
    for (const auto& p : cloud.positions) b.extend(p.cast<double>());
    if (b.valid()) {
        b.min += cloud.origin;
        b.max += cloud.origin;
    }
    return b;
}

}  // namespace floorscan
