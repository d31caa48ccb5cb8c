#include "floorscan/sim/raycast.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace floorscan::sim {

double intersect_triangle(const Triangle& tri, const Vec3& origin, const Vec3& direction,
                          double t_min, double t_max) {
    Vec3 e1 = tri.b - tri.a;
    Vec3 e2 = tri.c - tri.a;
    Vec3 p = direction.cross(e2);
    double det = e1.dot(p);
    if (std::abs(det) < 1e-14) return -1;
    double inv = 1.0 / det;
    Vec3 s = origin - tri.a;
    double u = s.dot(p) * inv;
    if (u < 0 || u > 1) return -1;
    Vec3 q = s.cross(e1);
    double v = direction.dot(q) * inv;
    if (v < 0 || u + v > 1) return -1;
    double t = e2.dot(q) * inv;
    return (t > t_min && t < t_max) ? t : -1;
}

namespace {
constexpr int kBins = 12;
constexpr std::uint32_t kLeafSize = 4;

double half_area(const Eigen::AlignedBox3d& b) {
    if (b.isEmpty()) return 0;
    Vec3 d = b.sizes();
    return d.x() * d.y() + d.y() * d.z() + d.z() * d.x();
}
}  // namespace

Bvh::Bvh(const std::vector<Triangle>& triangles) {
    std::size_t n = triangles.size();
    std::vector<std::uint32_t> order(n);
    std::vector<Vec3> centroids(n);
    std::vector<Eigen::AlignedBox3d> boxes(n);
    for (std::size_t i = 0; i < n; ++i) {
        order[i] = static_cast<std::uint32_t>(i);
        const Triangle& t = triangles[i];
        centroids[i] = (t.a + t.b + t.c) / 3.0;
        boxes[i] = Eigen::AlignedBox3d(t.a);
        boxes[i].extend(t.b);
        boxes[i].extend(t.c);
    }
    nodes_.reserve(2 * n / kLeafSize + 2);
    if (n > 0) build(0, static_cast<std::uint32_t>(n), order, centroids, boxes);
    triangles_.reserve(n);
    for (auto i : order) triangles_.push_back(triangles[i]);
    original_index_ = std::move(order);
}

std::uint32_t Bvh::build(std::uint32_t begin, std::uint32_t end, std::vector<std::uint32_t>& order,
                         const std::vector<Vec3>& centroids,
                         const std::vector<Eigen::AlignedBox3d>& boxes) {
    Eigen::AlignedBox3d box, cbox;
    for (std::uint32_t i = begin; i < end; ++i) {
        box.extend(boxes[order[i]]);
        cbox.extend(centroids[order[i]]);
    }
    std::uint32_t index = static_cast<std::uint32_t>(nodes_.size());
    nodes_.push_back(Node{box.min().cast<float>(), box.max().cast<float>(), begin, end - begin});
    // Pad the float box outward so rounding never culls a hit on its face.
    nodes_[index].lo.array() -= 1e-4f;
    nodes_[index].hi.array() += 1e-4f;
    std::uint32_t count = end - begin;
    if (count <= kLeafSize) return index;

    int axis;
    cbox.sizes().maxCoeff(&axis);
    double lo = cbox.min()[axis], extent = cbox.sizes()[axis];
    std::uint32_t mid = begin + count / 2;
    if (extent > 1e-12) {
        std::array<Eigen::AlignedBox3d, kBins> bin_box;
        std::array<std::uint32_t, kBins> bin_count{};
        auto bin_of = [&](std::uint32_t t) {
            int b = static_cast<int>(kBins * (centroids[t][axis] - lo) / extent);
            return std::clamp(b, 0, kBins - 1);
        };
        for (std::uint32_t i = begin; i < end; ++i) {
            int b = bin_of(order[i]);
            bin_box[b].extend(boxes[order[i]]);
            ++bin_count[b];
        }
        double best = std::numeric_limits<double>::infinity();
        int best_split = -1;
        for (int s = 1; s < kBins; ++s) {
            Eigen::AlignedBox3d left, right;
            std::uint32_t nl = 0, nr = 0;
            for (int b = 0; b < s; ++b) {
                left.extend(bin_box[b]);
                nl += bin_count[b];
            }
            for (int b = s; b < kBins; ++b) {
                right.extend(bin_box[b]);
                nr += bin_count[b];
            }
            if (nl == 0 || nr == 0) continue;
            double cost = nl * half_area(left) + nr * half_area(right);
            if (cost < best) {
                best = cost;
                best_split = s;
            }
        }
        if (best_split > 0) {
            auto it = std::partition(order.begin() + begin, order.begin() + end,
                                     [&](std::uint32_t t) { return bin_of(t) < best_split; });
            mid = static_cast<std::uint32_t>(it - order.begin());
        }
    }
    if (mid == begin || mid == end) {
        mid = begin + count / 2;
        std::nth_element(order.begin() + begin, order.begin() + mid, order.begin() + end,
                         [&](std::uint32_t a, std::uint32_t b) {
                             return centroids[a][axis] < centroids[b][axis];
                         });
    }
    build(begin, mid, order, centroids, boxes);
    std::uint32_t right = build(mid, end, order, centroids, boxes);
    nodes_[index].first = right;
    nodes_[index].count = 0;
    return index;
}

bool Bvh::intersect(const Vec3& origin, const Vec3& direction, double t_min, double t_max,
                    RayHit& hit) const {
    if (nodes_.empty()) return false;
    Eigen::Array3d inv;
    for (int k = 0; k < 3; ++k) {
        inv[k] = direction[k] != 0 ? 1.0 / direction[k] : std::copysign(1e300, direction[k]);
    }
    auto slab = [&](const Node& node, double limit) {
        Eigen::Array3d t0 = (node.lo.cast<double>().array() - origin.array()) * inv;
        Eigen::Array3d t1 = (node.hi.cast<double>().array() - origin.array()) * inv;
        double enter = std::max(t_min, t0.min(t1).maxCoeff());
        double leave = std::min(limit, t0.max(t1).minCoeff());
        return enter <= leave ? enter : std::numeric_limits<double>::infinity();
    };
    double best = t_max;
    std::uint32_t best_tri = 0;
    bool found = false;
    std::uint32_t stack[128];
    int top = 0;
    if (slab(nodes_[0], best) == std::numeric_limits<double>::infinity()) return false;
    stack[top++] = 0;
    while (top > 0) {
        const Node& node = nodes_[stack[--top]];
        if (node.count > 0) {
            for (std::uint32_t i = node.first; i < node.first + node.count; ++i) {
                double t = intersect_triangle(triangles_[i], origin, direction, t_min, best);
                if (t > 0) {
                    best = t;
                    best_tri = i;
                    found = true;
                }
            }
            continue;
        }
        std::uint32_t left = static_cast<std::uint32_t>(&node - nodes_.data()) + 1;
        std::uint32_t right = node.first;
        double tl = slab(nodes_[left], best);
        double tr = slab(nodes_[right], best);
        constexpr double kMiss = std::numeric_limits<double>::infinity();
        // Visit the nearer child first so that `best` shrinks early.
        if (tl > tr) {
            std::swap(tl, tr);
            std::swap(left, right);
        }
        if (tr != kMiss && top < 128) stack[top++] = right;
        if (tl != kMiss && top < 128) stack[top++] = left;
    }
    if (!found) return false;
    hit.t = best;
    hit.triangle = original_index_[best_tri];
    return true;
}

}  // namespace floorscan::sim
