#include "floorscan/render/geometry.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace floorscan::render {

namespace {

// Projects onto `axis` and reports the interval.
void project(const Polygon& polygon, const Vec2& axis, double& lo, double& hi) {
    lo = std::numeric_limits<double>::infinity();
    hi = -lo;
    for (const auto& p : polygon) {
        double d = p.dot(axis);
        lo = std::min(lo, d);
        hi = std::max(hi, d);
    }
}

// Calls f(lo_a, hi_a, lo_b, hi_b), the intervals of a and b projected on each unit edge normal
// of `edges` in turn (zero-length edges skipped), until f returns false.
template <class F>
void for_each_edge_normal(const Polygon& edges, const Polygon& a, const Polygon& b, F&& f) {
    for (std::size_t i = 0, n = edges.size(); i < n; ++i) {
        Vec2 edge = edges[(i + 1) % n] - edges[i];
        Vec2 axis(-edge.y(), edge.x());
        double len = axis.norm();
        if (len == 0) continue;
        axis /= len;
        double a_lo, a_hi, b_lo, b_hi;
        project(a, axis, a_lo, a_hi);
        project(b, axis, b_lo, b_hi);
        if (!f(a_lo, a_hi, b_lo, b_hi)) return;
    }
}

bool separated_by_edges_of(const Polygon& a, const Polygon& b) {
    constexpr double kTouch = 1e-9;
    bool separated = false;
    for_each_edge_normal(a, a, b, [&](double a_lo, double a_hi, double b_lo, double b_hi) {
        separated = a_hi <= b_lo + kTouch || b_hi <= a_lo + kTouch;
        return !separated;
    });
    return separated;
}

// The smallest overlap of the projections of a and b on the edge normals of `edges`.
double min_overlap_on_edges_of(const Polygon& edges, const Polygon& a, const Polygon& b) {
    double best = std::numeric_limits<double>::infinity();
    for_each_edge_normal(edges, a, b, [&](double a_lo, double a_hi, double b_lo, double b_hi) {
        best = std::min(best, std::min(a_hi, b_hi) - std::max(a_lo, b_lo));
        return true;
    });
    return best;
}

}  // namespace

Box bounds(const Polygon& polygon) {
    Box box;
    box.add(polygon);
    return box;
}

Polygon oriented_rect(const Vec2& center, const Vec2& along, double width, double height) {
    Vec2 u = along * (0.5 * width);
    Vec2 v = Vec2(-along.y(), along.x()) * (0.5 * height);
    return {center - u - v, center + u - v, center + u + v, center - u + v};
}

Polygon segment_rect(const Vec2& a, const Vec2& b, double half_width) {
    Vec2 d = b - a;
    double len = d.norm();
    Vec2 u = len > 0 ? Vec2(d / len) : Vec2(1, 0);
    return oriented_rect(0.5 * (a + b), u, len, 2 * half_width);
}

bool convex_overlap(const Polygon& a, const Polygon& b) {
    if (a.size() < 2 || b.size() < 2) return false;
    if (!bounds(a).overlaps(bounds(b))) return false;
    return !separated_by_edges_of(a, b) && !separated_by_edges_of(b, a);
}

double convex_overlap_depth(const Polygon& a, const Polygon& b) {
    if (a.size() < 2 || b.size() < 2) return 0;
    if (!bounds(a).overlaps(bounds(b))) return 0;
    return std::min(min_overlap_on_edges_of(a, a, b), min_overlap_on_edges_of(b, a, b));
}

bool segment_enters(const Vec2& a, const Vec2& b, const Polygon& polygon, double margin) {
    for (std::size_t i = 0, n = polygon.size(); i < n; ++i) {
        if (segments_cross(a, b, polygon[i], polygon[(i + 1) % n])) return true;
    }
    for (double t : {0.0, 0.25, 0.5, 0.75, 1.0}) {
        Vec2 p = a + (b - a) * t;
        if (point_in_polygon(p, polygon) && distance_to_boundary(p, polygon) > margin) return true;
    }
    return false;
}

bool convex_inside(const Polygon& convex, const Polygon& polygon) {
    for (const auto& p : convex) {
        if (!point_in_polygon(p, polygon)) return false;
    }
    // All corners inside; a concave boundary could still cut through the middle.
    for (std::size_t i = 0, n = polygon.size(); i < n; ++i) {
        const Vec2& a = polygon[i];
        const Vec2& b = polygon[(i + 1) % n];
        for (std::size_t k = 0, m = convex.size(); k < m; ++k) {
            if (segments_cross(a, b, convex[k], convex[(k + 1) % m])) return false;
        }
        if (point_in_polygon(a, convex)) return false;
    }
    return true;
}

}  // namespace floorscan::render
