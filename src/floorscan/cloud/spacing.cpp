#include "floorscan/cloud/spacing.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "floorscan/cloud/knn.h"

namespace floorscan::cloud {

namespace {

constexpr int kCells = 32;

// Every point of randomly ordered cells of a kCells^3 grid over the bounds, up to `budget`.
std::vector<Vec3f> crop_cells(const std::vector<Vec3f>& points, std::size_t budget,
                              std::mt19937_64& rng) {
    Vec3f lo = Vec3f::Constant(std::numeric_limits<float>::infinity());
    Vec3f hi = -lo;
    for (const auto& p : points) {
        if (!p.allFinite()) continue;
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
    }
    Vec3f size = ((hi - lo) / kCells).cwiseMax(Vec3f::Constant(1e-20f));
    auto cell_of = [&](const Vec3f& p) {
        Eigen::Vector3i c = ((p - lo).cwiseQuotient(size)).cast<int>();
        c = c.cwiseMax(0).cwiseMin(kCells - 1);
        return (c.x() * kCells + c.y()) * kCells + c.z();
    };
    std::vector<std::size_t> count(std::size_t{kCells} * kCells * kCells, 0);
    for (const auto& p : points) {
        if (p.allFinite()) ++count[static_cast<std::size_t>(cell_of(p))];
    }
    std::vector<int> order;
    for (int c = 0; c < static_cast<int>(count.size()); ++c) {
        if (count[static_cast<std::size_t>(c)] > 0) order.push_back(c);
    }
    std::shuffle(order.begin(), order.end(), rng);
    std::vector<char> keep(count.size(), 0);
    std::size_t total = 0;
    for (int c : order) {
        std::size_t n = count[static_cast<std::size_t>(c)];
        if (total > 0 && total + n > budget) continue;
        keep[static_cast<std::size_t>(c)] = 1;
        total += n;
        if (total >= budget) break;
    }
    std::vector<Vec3f> out;
    out.reserve(total);
    for (const auto& p : points) {
        if (p.allFinite() && keep[static_cast<std::size_t>(cell_of(p))]) out.push_back(p);
    }
    return out;
}

// The median over up to `queries` random points of `measure(tree, point)` (values <= 0 skipped),
// on the tree of median_spacing's cells.
template <typename Measure>
double median_of(const std::vector<Vec3f>& points, std::size_t queries, std::size_t max_tree_points,
                 std::uint64_t seed, Measure measure) {
    if (points.size() < 2) return 0.0;
    std::mt19937_64 rng(seed);
    const std::vector<Vec3f>* tree_points = &points;
    std::vector<Vec3f> crop;
    if (max_tree_points >= 2 && points.size() > max_tree_points) {
        crop = crop_cells(points, max_tree_points, rng);
        tree_points = &crop;
    }
    const auto& pts = *tree_points;
    if (pts.size() < 2) return 0.0;
    KdTree tree(pts);
    std::uniform_int_distribution<std::size_t> pick(0, pts.size() - 1);
    std::size_t n = std::min(queries, pts.size());
    std::vector<float> dists;
    dists.reserve(n);
    std::vector<Neighbor> nn;
    for (std::size_t q = 0; q < n; ++q) {
        std::size_t i = n == pts.size() ? q : pick(rng);
        if (!pts[i].allFinite()) continue;
        const float d = measure(tree, pts[i], nn);
        if (d > 0) dists.push_back(d);
    }
    if (dists.empty()) return 0.0;
    auto mid = dists.begin() + static_cast<std::ptrdiff_t>(dists.size() / 2);
    std::nth_element(dists.begin(), mid, dists.end());
    return static_cast<double>(*mid);
}

}  // namespace

double median_spacing(const std::vector<Vec3f>& points, std::size_t queries,
                      std::size_t max_tree_points, std::uint64_t seed) {
    return median_of(points, queries, max_tree_points, seed,
                     [](const KdTree& tree, const Vec3f& p, std::vector<Neighbor>& nn) {
                         // A few neighbours so that exact duplicates of the query do not hide
                         // the nearest distinct one.
                         tree.knn(p, 8, nn);
                         for (const auto& h : nn) {
                             if (h.distance_sq > 0) return std::sqrt(h.distance_sq);
                         }
                         return 0.0f;
                     });
}

double surface_spacing(const std::vector<Vec3f>& points, int k, std::size_t queries,
                       std::size_t max_tree_points, std::uint64_t seed) {
    if (k < 1) return 0.0;
    const float scale = std::sqrt(static_cast<float>(M_PI) / static_cast<float>(k));
    return median_of(points, queries, max_tree_points, seed,
                     [&](const KdTree& tree, const Vec3f& p, std::vector<Neighbor>& nn) {
                         // The query itself comes first: its k-th other point is the last.
                         tree.knn(p, static_cast<std::size_t>(k) + 1, nn);
                         if (nn.size() < static_cast<std::size_t>(k) + 1) return 0.0f;
                         return scale * std::sqrt(nn.back().distance_sq);
                     });
}

}  // namespace floorscan::cloud
