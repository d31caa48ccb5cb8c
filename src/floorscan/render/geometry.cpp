#include "floorscan/render/geometry.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace floorscan::render {

namespace {

double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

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

bool separated_by_edges_of(const Polygon& a, const Polygon& b) {
    constexpr double kTouch = 1e-9;
    for (std::size_t i = 0, n = a.size(); i < n; ++i) {
        Vec2 edge = a[(i + 1) % n] - a[i];
        Vec2 axis(-edge.y(), edge.x());
        double len = axis.norm();
        if (len == 0) continue;
        axis /= len;
        double a_lo, a_hi, b_lo, b_hi;
        project(a, axis, a_lo, a_hi);
        project(b, axis, b_lo, b_hi);
        if (a_hi <= b_lo + kTouch || b_hi <= a_lo + kTouch) return true;
    }
    return false;
}

// The smallest overlap of the projections of a and b on the edge normals of `edges`.
double min_overlap_on_edges_of(const Polygon& edges, const Polygon& a, const Polygon& b) {
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0, n = edges.size(); i < n; ++i) {
        Vec2 edge = edges[(i + 1) % n] - edges[i];
        Vec2 axis(-edge.y(), edge.x());
        double len = axis.norm();
        if (len == 0) continue;
        axis /= len;
        double a_lo, a_hi, b_lo, b_hi;
        project(a, axis, a_lo, a_hi);
        project(b, axis, b_lo, b_hi);
        best = std::min(best, std::min(a_hi, b_hi) - std::max(a_lo, b_lo));
    }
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

double distance_to_boundary(const Vec2& p, const Polygon& polygon) {
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0, n = polygon.size(); i < n; ++i) {
        best = std::min(best, distance_to_segment(p, polygon[i], polygon[(i + 1) % n]));
    }
    return best;
}

bool segments_cross(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
    double d1 = cross(b - a, c - a);
    double d2 = cross(b - a, d - a);
    double d3 = cross(d - c, a - c);
    double d4 = cross(d - c, b - c);
    return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0)) && d1 != 0 && d2 != 0 && d3 != 0 &&
           d4 != 0;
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
