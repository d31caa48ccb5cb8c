#include "floorscan/render/underlay.h"

#include <algorithm>
#include <cmath>

namespace floorscan::render {

namespace {

// The slice of a storey: its wall band above most furniture, or its middle third when the
// storey is too low for that.
std::pair<float, float> slice_of(const StoreyHeights& s, const UnderlayOptions& o) {
    double lo = s.floor_z + o.slice_low_m, hi = s.ceiling_z - o.slice_high_m;
    if (!(hi - lo > 0.2)) {
        double h = s.ceiling_z - s.floor_z;
        lo = s.floor_z + h / 3;
        hi = s.floor_z + 2 * h / 3;
    }
    return {static_cast<float>(lo), static_cast<float>(hi)};
}

}  // namespace

std::vector<StoreyHeights> storey_heights(const model::FloorPlan& plan) {
    std::vector<StoreyHeights> out;
    for (const auto& level : plan.levels) out.push_back({level.floor_z, level.ceiling_z});
    return out;
}

ScanUnderlay scan_underlay(const PointCloud& cloud, const std::vector<StoreyHeights>& storeys,
                           const UnderlayOptions& options) {
    ScanUnderlay out;
    out.levels.resize(storeys.size());
    for (std::size_t k = 0; k < storeys.size(); ++k) {
        auto [z0, z1] = slice_of(storeys[k], options);
        if (!(z1 > z0)) continue;
        Eigen::Vector2f lo(1e30f, 1e30f), hi(-1e30f, -1e30f);
        for (const auto& p : cloud.positions) {
            if (p.z() < z0 || p.z() > z1 || !p.allFinite()) continue;
            lo = lo.cwiseMin(p.head<2>());
            hi = hi.cwiseMax(p.head<2>());
        }
        if (!(lo.x() <= hi.x())) continue;
        DensityRaster& r = out.levels[k];
        r.cell_m = options.cell_m;
        Eigen::Vector2d size = (hi - lo).cast<double>();
        while ((size.x() / r.cell_m + 1) * (size.y() / r.cell_m + 1) >
               static_cast<double>(options.max_cells)) {
            r.cell_m *= 2;
        }
        r.origin = lo.cast<double>();
        r.width = static_cast<int>(size.x() / r.cell_m) + 1;
        r.height = static_cast<int>(size.y() / r.cell_m) + 1;
        r.count.assign(static_cast<std::size_t>(r.width) * r.height, 0.0f);
        const float inv = static_cast<float>(1 / r.cell_m);
        for (const auto& p : cloud.positions) {
            if (p.z() < z0 || p.z() > z1 || !p.allFinite()) continue;
            int c = std::min(r.width - 1, static_cast<int>((p.x() - lo.x()) * inv));
            int row = std::min(r.height - 1, static_cast<int>((p.y() - lo.y()) * inv));
            float& cell = r.count[static_cast<std::size_t>(row) * r.width + c];
            cell += 1;
            r.max_count = std::max(r.max_count, cell);
        }
    }
    // The 3D view looks down into the rooms: ceiling points (within 0.15 m of a storey's
    // ceiling) would hide them.
    auto under_a_ceiling = [&](const Vec3f& p) {
        for (const auto& s : storeys) {
            if (p.z() > s.ceiling_z - 0.15 && p.z() < s.ceiling_z + 0.3) return true;
        }
        return false;
    };
    const std::size_t n = cloud.size();
    const std::size_t stride =
        options.max_points == 0
            ? n + 1
            : std::max<std::size_t>(1, (n + options.max_points - 1) / options.max_points);
    out.points.reserve(n / stride + 1);
    for (std::size_t i = 0; i < n; i += stride) {
        const Vec3f& p = cloud.positions[i];
        if (p.allFinite() && !under_a_ceiling(p)) out.points.push_back(p);
    }
    return out;
}

}  // namespace floorscan::render
