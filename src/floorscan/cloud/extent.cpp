#include "floorscan/cloud/extent.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <tuple>
#include <unordered_map>
#include <vector>

#include "floorscan/core/error.h"
#include "floorscan/core/log.h"

namespace floorscan::cloud {

namespace {

// Coarse cells are keyed by two 32-bit indices; coordinates beyond their range (float positions
// reach 3e38) are clamped, which only merges cells no one plans anyway.
using Key = std::uint64_t;

std::int32_t index_of(double v, double cell) {
    const double i = std::floor(v / cell);
    return static_cast<std::int32_t>(std::clamp(i, -2.0e9, 2.0e9));
}

Key key_of(std::int32_t ix, std::int32_t iy) {
    return (static_cast<Key>(static_cast<std::uint32_t>(ix)) << 32) |
           static_cast<std::uint32_t>(iy);
}

struct Cell {
    std::int32_t ix, iy;
    std::size_t points;
};

// Union-find over the dense cells.
struct Clusters {
    std::vector<std::size_t> parent;
    explicit Clusters(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
    std::size_t find(std::size_t i) {
        while (parent[i] != i) i = parent[i] = parent[parent[i]];
        return i;
    }
    void join(std::size_t a, std::size_t b) { parent[find(a)] = find(b); }
};

std::vector<Cell> dense_cells(const PointCloud& cloud, const ExtentOptions& options,
                              std::size_t* finite) {
    std::unordered_map<Key, std::size_t> counts;
    counts.reserve(std::min<std::size_t>(cloud.size() / 64 + 16, 1u << 20));
    *finite = 0;
    for (const auto& p : cloud.positions) {
        if (!std::isfinite(p.x()) || !std::isfinite(p.y())) continue;
        ++*finite;
        ++counts[key_of(index_of(p.x(), options.cell_m), index_of(p.y(), options.cell_m))];
    }
    std::vector<Cell> cells;
    for (const auto& [key, n] : counts) {
        if (n < options.min_cell_points) continue;
        cells.push_back({static_cast<std::int32_t>(key >> 32),
                         static_cast<std::int32_t>(key & 0xffffffffu), n});
    }
    // Sorted, so that the result does not depend on the hash order.
    std::sort(cells.begin(), cells.end(), [](const Cell& a, const Cell& b) {
        return std::tie(a.ix, a.iy) < std::tie(b.ix, b.iy);
    });
    return cells;
}

// Per dense cell, the number of points of its cluster (cells within bridge_cells + 1 of
// each other join).
std::vector<std::size_t> cluster_sizes(const std::vector<Cell>& cells, int bridge_cells) {
    std::unordered_map<Key, std::size_t> index;
    index.reserve(cells.size() * 2);
    for (std::size_t i = 0; i < cells.size(); ++i) index[key_of(cells[i].ix, cells[i].iy)] = i;
    Clusters clusters(cells.size());
    const int r = bridge_cells + 1;
    for (std::size_t i = 0; i < cells.size(); ++i) {
        for (int dx = -r; dx <= r; ++dx) {
            for (int dy = -r; dy <= r; ++dy) {
                auto it = index.find(key_of(cells[i].ix + dx, cells[i].iy + dy));
                if (it != index.end() && it->second > i) clusters.join(i, it->second);
            }
        }
    }
    std::unordered_map<std::size_t, std::size_t> points;
    for (std::size_t i = 0; i < cells.size(); ++i) points[clusters.find(i)] += cells[i].points;
    std::vector<std::size_t> out(cells.size());
    for (std::size_t i = 0; i < cells.size(); ++i) out[i] = points[clusters.find(i)];
    return out;
}

// Which dense cells the images cover: those of clusters holding min_cluster_share of the points
// (the core; the largest cluster always), and those of smaller clusters within near_m of the
// core's box (a single-position scan's sparse far returns, which its rays need).
std::unordered_map<Key, bool> kept_cells(const std::vector<Cell>& cells,
                                         const ExtentOptions& options) {
    const std::vector<std::size_t> size = cluster_sizes(cells, options.bridge_cells);
    std::size_t total = 0, largest = 0;
    for (std::size_t i = 0; i < cells.size(); ++i) {
        total += cells[i].points;
        largest = std::max(largest, size[i]);
    }
    const double core_at = std::min(static_cast<double>(largest),
                                    options.min_cluster_share * static_cast<double>(total));
    Vec2d lo = Vec2d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (std::size_t i = 0; i < cells.size(); ++i) {
        if (static_cast<double>(size[i]) < core_at) continue;
        const Vec2d corner(cells[i].ix * options.cell_m, cells[i].iy * options.cell_m);
        lo = lo.cwiseMin(corner);
        hi = hi.cwiseMax(corner + Vec2d::Constant(options.cell_m));
    }
    lo -= Vec2d::Constant(options.near_m);
    hi += Vec2d::Constant(options.near_m);
    std::unordered_map<Key, bool> kept;
    kept.reserve(cells.size() * 2);
    for (std::size_t i = 0; i < cells.size(); ++i) {
        const Vec2d corner(cells[i].ix * options.cell_m, cells[i].iy * options.cell_m);
        const bool near = (corner.array() + options.cell_m >= lo.array()).all() &&
                          (corner.array() <= hi.array()).all();
        kept[key_of(cells[i].ix, cells[i].iy)] = static_cast<double>(size[i]) >= core_at || near;
    }
    return kept;
}

}  // namespace

void ExtentOptions::validate() const {
    auto bad = [](const char* what) { throw UsageError("plan", "", "extent", what); };
    if (!(cell_m > 0 && cell_m <= 100)) bad("cell_m must be in (0, 100] m");
    if (bridge_cells < 0 || bridge_cells > 10) bad("bridge_cells must be in [0, 10]");
    if (!(min_cluster_share >= 0 && min_cluster_share <= 1))
        bad("min_cluster_share must be in [0, 1]");
    if (!(margin_m >= 0 && margin_m <= 100)) bad("margin_m must be in [0, 100] m");
    if (!(near_m >= 0 && near_m <= 1000)) bad("near_m must be in [0, 1000] m");
    if (!(max_raster_cells >= 1e4 && max_raster_cells <= 2e9))
        bad("max_raster_cells must be in [1e4, 2e9]");
}

Extent2 dense_extent(const PointCloud& cloud, const ExtentOptions& options) {
    options.validate();
    Extent2 out;
    std::size_t finite = 0;
    const std::vector<Cell> cells = dense_cells(cloud, options, &finite);
    // Too sparse for any cell to count: every finite point matters.
    const std::unordered_map<Key, bool> kept =
        cells.empty() ? std::unordered_map<Key, bool>{} : kept_cells(cells, options);
    // The bounds of the points in kept cells, to the point: a scan without stray parts keeps
    // exactly the bounds it always had (its images, and so its plan, do not move by a cell).
    Vec2d lo = Vec2d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (const auto& p : cloud.positions) {
        if (!std::isfinite(p.x()) || !std::isfinite(p.y())) continue;
        if (!cells.empty()) {
            auto it =
                kept.find(key_of(index_of(p.x(), options.cell_m), index_of(p.y(), options.cell_m)));
            if (it == kept.end() || !it->second) {
                ++out.points_outside;
                continue;
            }
        }
        ++out.points_inside;
        lo = lo.cwiseMin(p.head<2>().cast<double>());
        hi = hi.cwiseMax(p.head<2>().cast<double>());
    }
    if (out.points_inside == 0) return out;
    out.min = lo - Vec2d::Constant(options.margin_m);
    out.max = hi + Vec2d::Constant(options.margin_m);
    return out;
}

Extent2 raster_extent(const PointCloud& cloud, const ExtentOptions& options, double finest_cell_m) {
    Extent2 extent = dense_extent(cloud, options);
    const Vec2d size = extent.max - extent.min;
    if (extent.points_outside > 0) {
        log::verbose(log::str(extent.points_outside,
                              " points away from the scan's dense core are left out of the plan "
                              "images, which cover ",
                              size.x(), " x ", size.y(), " m"));
    }
    const double cells = (size.x() / finest_cell_m + 9) * (size.y() / finest_cell_m + 9);
    if (!(cells <= options.max_raster_cells)) {
        throw ProcessingError(
            "walls", "", "",
            log::str("the dense part of the scan spans ", size.x(), " x ", size.y(),
                     " m: its images at ", finest_cell_m * 100, " cm would need ", cells / 1e6,
                     " M cells, more than the limit of ", options.max_raster_cells / 1e6,
                     " M (is the scan in the units given? plan a building in parts)"));
    }
    return extent;
}

}  // namespace floorscan::cloud
