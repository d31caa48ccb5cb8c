#include "floorscan/render/underlay.h"

#include <algorithm>
#include <cmath>

#include "floorscan/model/wall_outline.h"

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

std::vector<StoreyHeights> storey_heights(const model::FloorPlan& plan, double margin_m) {
    std::vector<StoreyHeights> out;
    for (const auto& level : plan.levels) {
        StoreyHeights s;
        s.floor_z = level.floor_z;
        s.ceiling_z = level.ceiling_z;
        auto add = [&](const model::Vec2& p) {
            if (!model::drawable(p)) return;
            s.min = s.min.cwiseMin(p - model::Vec2::Constant(margin_m));
            s.max = s.max.cwiseMax(p + model::Vec2::Constant(margin_m));
        };
        for (const auto& w : level.walls) add(w.start), add(w.end);
        for (const auto& r : level.rooms) {
            for (const auto& p : r.polygon) add(p);
        }
        out.push_back(s);
    }
    return out;
}

namespace {

// The raster's extent: the storey's box, or the slice's points when it has none.
bool raster_box(const PointCloud& cloud, const StoreyHeights& s, float z0, float z1,
                Eigen::Vector2d& lo, Eigen::Vector2d& hi) {
    if (s.min.x() <= s.max.x()) {
        lo = s.min;
        hi = s.max;
        return true;
    }
    Eigen::Vector2f flo(1e30f, 1e30f), fhi(-1e30f, -1e30f);
    for (const auto& p : cloud.positions) {
        if (p.z() < z0 || p.z() > z1 || !p.allFinite()) continue;
        flo = flo.cwiseMin(p.head<2>());
        fhi = fhi.cwiseMax(p.head<2>());
    }
    lo = flo.cast<double>();
    hi = fhi.cast<double>();
    return flo.x() <= fhi.x();
}

DensityRaster density_of(const PointCloud& cloud, const StoreyHeights& s,
                         const UnderlayOptions& options) {
    DensityRaster r;
    auto [z0, z1] = slice_of(s, options);
    Eigen::Vector2d lo, hi;
    if (!(z1 > z0) || !raster_box(cloud, s, z0, z1, lo, hi)) return r;
    r.cell_m = options.cell_m;
    Eigen::Vector2d size = hi - lo;
    while ((size.x() / r.cell_m + 1) * (size.y() / r.cell_m + 1) >
           static_cast<double>(options.max_cells)) {
        r.cell_m *= 2;
    }
    r.origin = lo;
    r.width = static_cast<int>(size.x() / r.cell_m) + 1;
    r.height = static_cast<int>(size.y() / r.cell_m) + 1;
    r.count.assign(static_cast<std::size_t>(r.width) * r.height, 0.0f);
    const float inv = static_cast<float>(1 / r.cell_m);
    const Eigen::Vector2f origin = lo.cast<float>();
    for (const auto& p : cloud.positions) {
        if (!(p.z() >= z0 && p.z() <= z1)) continue;
        float fx = (p.x() - origin.x()) * inv, fy = (p.y() - origin.y()) * inv;
        if (!(fx >= 0 && fy >= 0 && fx < r.width && fy < r.height)) continue;
        float& cell =
            r.count[static_cast<std::size_t>(fy) * r.width + static_cast<std::size_t>(fx)];
        cell += 1;
        r.max_count = std::max(r.max_count, cell);
    }
    return r;
}

}  // namespace

ScanUnderlay scan_underlay(const PointCloud& cloud, const std::vector<StoreyHeights>& storeys,
                           const UnderlayOptions& options) {
    ScanUnderlay out;
    for (const auto& s : storeys) out.levels.push_back(density_of(cloud, s, options));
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
