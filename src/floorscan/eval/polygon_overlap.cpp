#include "floorscan/eval/polygon_overlap.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace floorscan::eval {

using model::Vec2;

namespace {

struct Edge {
    Vec2 p;
    Vec2 q;
};

std::vector<Edge> edges_of(const std::vector<Vec2>& polygon) {
    std::vector<Edge> edges;
    const std::size_t n = polygon.size();
    if (n < 3) return edges;
    edges.reserve(n);
    for (std::size_t i = 0; i < n; ++i) edges.push_back({polygon[i], polygon[(i + 1) % n]});
    return edges;
}

// The vertical line at x crosses the region in a sorted list of disjoint [y0, y1] intervals. The
// half-open test counts a vertex once; callers never pass the x of a vertex.
std::vector<std::pair<double, double>> cross_section(const std::vector<Edge>& edges, double x) {
    std::vector<double> ys;
    for (const auto& e : edges) {
        const bool crosses = (e.p.x() <= x && x < e.q.x()) || (e.q.x() <= x && x < e.p.x());
        if (!crosses) continue;
        const double t = (x - e.p.x()) / (e.q.x() - e.p.x());
        ys.push_back(e.p.y() + t * (e.q.y() - e.p.y()));
    }
    std::sort(ys.begin(), ys.end());
    std::vector<std::pair<double, double>> intervals;
    for (std::size_t i = 0; i + 1 < ys.size(); i += 2) intervals.emplace_back(ys[i], ys[i + 1]);
    return intervals;
}

double overlap_length(const std::vector<std::pair<double, double>>& a,
                      const std::vector<std::pair<double, double>>& b) {
    double sum = 0;
    std::size_t i = 0, j = 0;
    while (i < a.size() && j < b.size()) {
        const double lo = std::max(a[i].first, b[j].first);
        const double hi = std::min(a[i].second, b[j].second);
        if (hi > lo) sum += hi - lo;
        if (a[i].second < b[j].second) {
            ++i;
        } else {
            ++j;
        }
    }
    return sum;
}

// x of the proper crossing of two segments, if any (parallel and collinear pairs meet, if at all,
// at end points, which are already events).
bool crossing_x(const Edge& e, const Edge& f, double* x) {
    const Vec2 r = e.q - e.p;
    const Vec2 s = f.q - f.p;
    const double denom = r.x() * s.y() - r.y() * s.x();
    if (denom == 0) return false;
    const Vec2 d = f.p - e.p;
    const double t = (d.x() * s.y() - d.y() * s.x()) / denom;
    const double u = (d.x() * r.y() - d.y() * r.x()) / denom;
    if (t <= 0 || t >= 1 || u <= 0 || u >= 1) return false;
    *x = e.p.x() + t * r.x();
    return true;
}

bool boxes_overlap(const std::vector<Vec2>& a, const std::vector<Vec2>& b) {
    auto box = [](const std::vector<Vec2>& poly) {
        Vec2 lo = poly.front(), hi = poly.front();
        for (const auto& p : poly) {
            lo = lo.cwiseMin(p);
            hi = hi.cwiseMax(p);
        }
        return std::make_pair(lo, hi);
    };
    const auto [alo, ahi] = box(a);
    const auto [blo, bhi] = box(b);
    return alo.x() < bhi.x() && blo.x() < ahi.x() && alo.y() < bhi.y() && blo.y() < ahi.y();
}

}  // namespace

// Between two consecutive event abscissae (vertices and edge crossings) no edge starts, ends or
// crosses another, so every interval end point of both cross-sections moves linearly with x and
// the length of their overlap is linear too: the midpoint rule integrates each slab exactly.
double polygon_intersection_area(const std::vector<Vec2>& a, const std::vector<Vec2>& b) {
    if (a.size() < 3 || b.size() < 3 || !boxes_overlap(a, b)) return 0.0;
    const auto edges_a = edges_of(a);
    const auto edges_b = edges_of(b);
    std::vector<Edge> all = edges_a;
    all.insert(all.end(), edges_b.begin(), edges_b.end());
    std::vector<double> xs;
    for (const auto& p : a) xs.push_back(p.x());
    for (const auto& p : b) xs.push_back(p.x());
    // Self-crossings matter only for non-simple input, but they are cheap to include and keep the
    // slab property true for any polygon.
    for (std::size_t i = 0; i < all.size(); ++i) {
        for (std::size_t j = i + 1; j < all.size(); ++j) {
            double x;
            if (crossing_x(all[i], all[j], &x)) xs.push_back(x);
        }
    }
    std::sort(xs.begin(), xs.end());
    xs.erase(std::unique(xs.begin(), xs.end()), xs.end());
    double area = 0;
    for (std::size_t k = 0; k + 1 < xs.size(); ++k) {
        const double width = xs[k + 1] - xs[k];
        if (width <= 0) continue;
        const double mid = 0.5 * (xs[k] + xs[k + 1]);
        if (mid <= xs[k] || mid >= xs[k + 1]) continue;
        area += width * overlap_length(cross_section(edges_a, mid), cross_section(edges_b, mid));
    }
    return area;
}

double polygon_region_area(const std::vector<Vec2>& polygon) {
    return polygon_intersection_area(polygon, polygon);
}

double polygon_iou(const std::vector<Vec2>& a, const std::vector<Vec2>& b) {
    const double inter = polygon_intersection_area(a, b);
    const double uni = polygon_region_area(a) + polygon_region_area(b) - inter;
    return uni > 0 ? inter / uni : 0.0;
}

}  // namespace floorscan::eval
