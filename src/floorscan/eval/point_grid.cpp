#include "floorscan/eval/point_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace floorscan::eval {

namespace {
constexpr double kMaxIndex = 1e15;  // cells beyond are clamped (only absurd coordinates)
}

PointGrid::PointGrid(const std::vector<Eigen::Vector2d>& points, double cell)
    : points_(points), cell_(cell) {
    cells_.reserve(points.size());
    for (int i = 0; i < static_cast<int>(points.size()); ++i) {
        if (!points[i].allFinite()) continue;
        const std::int64_t ix = index(points[i].x()), iy = index(points[i].y());
        cells_[key(ix, iy)].push_back(i);
        if (lo_x_ > hi_x_) {
            lo_x_ = hi_x_ = ix;
            lo_y_ = hi_y_ = iy;
        }
        lo_x_ = std::min(lo_x_, ix), hi_x_ = std::max(hi_x_, ix);
        lo_y_ = std::min(lo_y_, iy), hi_y_ = std::max(hi_y_, iy);
    }
}

std::int64_t PointGrid::index(double v) const {
    return static_cast<std::int64_t>(std::clamp(std::floor(v / cell_), -kMaxIndex, kMaxIndex));
}

std::uint64_t PointGrid::key(std::int64_t ix, std::int64_t iy) const {
    return static_cast<std::uint64_t>(ix) * 0x9E3779B97F4A7C15ull ^ static_cast<std::uint64_t>(iy);
}

std::vector<std::pair<int, double>> PointGrid::within(const Eigen::Vector2d& q, double radius,
                                                      std::size_t max_count) const {
    std::vector<std::pair<int, double>> found;
    if (!q.allFinite() || lo_x_ > hi_x_ || !(radius >= 0)) return found;
    const std::int64_t cx = index(q.x()), cy = index(q.y());
    // Rings of cells around q's cell; ring r holds no point nearer than (r - 1) cells.
    const double reach = std::min(radius / cell_ + 1.0, 2.0 * kMaxIndex);
    const std::int64_t max_ring = static_cast<std::int64_t>(std::ceil(reach));
    // No occupied cell lies beyond the ring that reaches the farthest corner of their range.
    const std::int64_t farthest = std::max(
        {std::abs(cx - lo_x_), std::abs(cx - hi_x_), std::abs(cy - lo_y_), std::abs(cy - hi_y_)});
    const std::int64_t rings = std::min(max_ring, farthest);
    auto visit = [&](std::int64_t ix, std::int64_t iy) {
        if (ix < lo_x_ || ix > hi_x_ || iy < lo_y_ || iy > hi_y_) return;
        auto it = cells_.find(key(ix, iy));
        if (it == cells_.end()) return;
        for (int i : it->second) {
            if (index(points_[i].x()) != ix || index(points_[i].y()) != iy) continue;
            const double d = (points_[i] - q).norm();
            if (d <= radius) found.emplace_back(i, d);
        }
    };
    for (std::int64_t r = 0; r <= rings; ++r) {
        if (r == 0) {
            visit(cx, cy);
        } else {
            for (std::int64_t k = -r; k <= r; ++k) {
                visit(cx + k, cy - r);
                visit(cx + k, cy + r);
                if (k != -r && k != r) {
                    visit(cx - r, cy + k);
                    visit(cx + r, cy + k);
                }
            }
        }
        // Everything in later rings is at least r cells away.
        if (max_count > 0 && found.size() >= max_count) {
            std::nth_element(
                found.begin(), found.begin() + static_cast<std::ptrdiff_t>(max_count - 1),
                found.end(), [](const auto& a, const auto& b) { return a.second < b.second; });
            if (found[max_count - 1].second <= static_cast<double>(r) * cell_) break;
        }
    }
    std::sort(found.begin(), found.end(), [](const auto& a, const auto& b) {
        return a.second < b.second || (a.second == b.second && a.first < b.first);
    });
    if (max_count > 0 && found.size() > max_count) found.resize(max_count);
    return found;
}

double grid_cell_for(const std::vector<Eigen::Vector2d>& points, double min_cell) {
    Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
    Eigen::Vector2d hi = -lo;
    std::size_t n = 0;
    for (const auto& p : points) {
        if (!p.allFinite()) continue;
        lo = lo.cwiseMin(p), hi = hi.cwiseMax(p), ++n;
    }
    if (n == 0) return min_cell;
    // The longer side shared out: a few points per cell over an area, and never cells so
    // small that points in a line are thousands of rings apart.
    const double side = (hi - lo).maxCoeff();
    return std::max(min_cell, 2.0 * side / std::sqrt(static_cast<double>(n)));
}

}  // namespace floorscan::eval
