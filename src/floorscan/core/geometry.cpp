#include "floorscan/core/geometry.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace floorscan::geometry {

double polygon_area(const std::vector<Vec2>& polygon) {
    double twice = 0;
    for (std::size_t i = 0, n = polygon.size(); i < n; ++i) {
        const Vec2& a = polygon[i];
        const Vec2& b = polygon[(i + 1) % n];
        twice += a.x() * b.y() - b.x() * a.y();
    }
    return 0.5 * twice;
}

double polygon_perimeter(const std::vector<Vec2>& polygon) {
    double sum = 0;
    for (std::size_t i = 0, n = polygon.size(); i < n; ++i)
        sum += (polygon[(i + 1) % n] - polygon[i]).norm();
    return sum;
}

namespace {
// Twice the signed area of the triangle o, a, b: > 0 when it turns counter-clockwise.
double turn(const Vec2& o, const Vec2& a, const Vec2& b) {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}
}  // namespace

std::vector<Vec2> convex_hull(std::vector<Vec2> pts) {
    std::sort(pts.begin(), pts.end(), [](const Vec2& a, const Vec2& b) {
        return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
    });
    if (pts.size() < 3) return pts;
    std::vector<Vec2> hull(2 * pts.size());
    std::size_t k = 0;
    for (const auto& p : pts) {
        while (k >= 2 && turn(hull[k - 2], hull[k - 1], p) <= 0) --k;
        hull[k++] = p;
    }
    for (std::size_t i = pts.size() - 1, t = k + 1; i-- > 0;) {
        while (k >= t && turn(hull[k - 2], hull[k - 1], pts[i]) <= 0) --k;
        hull[k++] = pts[i];
    }
    hull.resize(k - 1);
    return hull;
}

std::pair<double, double> min_area_rect_size(const std::vector<Vec2>& polygon) {
    auto hull = convex_hull(polygon);
    if (hull.size() < 3) return {0.0, 0.0};
    const std::size_t n = hull.size();
    double best_area = std::numeric_limits<double>::infinity();
    std::pair<double, double> best{0.0, 0.0};
    // The minimum-area rectangle has one side collinear with a hull edge (Freeman & Shapira 1975).
    // Rotating calipers: as the edge turns, the points farthest along it, farthest from it and
    // farthest against it only move forward round the hull, so all edges cost O(n), not O(n^2)
    // (a room polygon of 200 000 vertices). The hull is counter-clockwise: every point lies on
    // the left of each edge, whose own points are the nearest.
    std::size_t right = 0, top = 0, left = 0;
    bool first = true;
    for (std::size_t i = 0; i < n; ++i) {
        Vec2 u = hull[(i + 1) % n] - hull[i];
        const double len = u.norm();
        if (len <= 0) continue;
        u /= len;
        const Vec2 v(-u.y(), u.x());
        auto along = [&](std::size_t k) { return hull[k % n].dot(u); };
        auto across = [&](std::size_t k) { return hull[k % n].dot(v); };
        if (first) {
            right = top = left = i;
            first = false;
        }
        right = std::max(right, i);
        while (along(right + 1) > along(right)) ++right;
        top = std::max(top, right);
        while (across(top + 1) > across(top)) ++top;
        left = std::max(left, top);
        while (along(left + 1) < along(left)) ++left;
        const double umax = along(right), umin = std::min(along(left), hull[i].dot(u));
        const double vmin = across(i), vmax = across(top);
        const double a = (umax - umin) * (vmax - vmin);
        if (a < best_area) {
            best_area = a;
            best = {std::min(umax - umin, vmax - vmin), std::max(umax - umin, vmax - vmin)};
        }
    }
    return best;
}

bool point_in_polygon(const Vec2& p, const std::vector<Vec2>& polygon) {
    bool inside = false;
    for (std::size_t i = 0, n = polygon.size(), j = n - 1; i < n; j = i++) {
        const Vec2& a = polygon[i];
        const Vec2& b = polygon[j];
        if ((a.y() > p.y()) != (b.y() > p.y()) &&
            p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x()) {
            inside = !inside;
        }
    }
    return inside;
}

double distance_to_segment(const Vec2& p, const Vec2& a, const Vec2& b) {
    Vec2 d = b - a;
    double len2 = d.squaredNorm();
    double t = len2 > 0 ? std::clamp((p - a).dot(d) / len2, 0.0, 1.0) : 0.0;
    return (a + t * d - p).norm();
}

double distance_to_boundary(const Vec2& p, const std::vector<Vec2>& polygon) {
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0, n = polygon.size(); i < n; ++i) {
        best = std::min(best, distance_to_segment(p, polygon[i], polygon[(i + 1) % n]));
    }
    return best;
}

bool point_on_segment(const Vec2& p, const Vec2& a, const Vec2& b, double tolerance_m) {
    Vec2 ab = b - a;
    double len2 = ab.squaredNorm();
    double t = std::clamp((p - a).dot(ab) / len2, 0.0, 1.0);
    return (a + t * ab - p).norm() <= tolerance_m;
}

bool segments_cross(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d,
                    double tolerance_m2) {
    const double t = tolerance_m2;
    const double d1 = cross(b - a, c - a), d2 = cross(b - a, d - a);
    const double d3 = cross(d - c, a - c), d4 = cross(d - c, b - c);
    return ((d1 > t && d2 < -t) || (d1 < -t && d2 > t)) &&
           ((d3 > t && d4 < -t) || (d3 < -t && d4 > t));
}

std::vector<std::array<std::size_t, 3>> triangulate_polygon(const std::vector<Vec2>& polygon) {
    std::vector<std::array<std::size_t, 3>> out;
    std::vector<std::size_t> idx(polygon.size());
    for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = i;
    if (polygon_area(polygon) < 0) std::reverse(idx.begin(), idx.end());
    std::size_t guard = 0;
    while (idx.size() > 3 && guard++ < 10 * polygon.size() * polygon.size()) {
        bool clipped = false;
        for (std::size_t k = 0, n = idx.size(); k < n; ++k) {
            std::size_t ia = idx[(k + n - 1) % n], ib = idx[k], ic = idx[(k + 1) % n];
            const Vec2 &a = polygon[ia], &b = polygon[ib], &c = polygon[ic];
            double turn = cross(b - a, c - b);
            if (turn <= 1e-14) {
                if (std::abs(turn) <= 1e-14 && (c - a).norm() > 0) {
                    idx.erase(idx.begin() + k);  // collinear corner: drop it
                    clipped = true;
                    break;
                }
                continue;
            }
            bool ear = true;
            for (std::size_t m : idx) {
                if (m == ia || m == ib || m == ic) continue;
                const Vec2& p = polygon[m];
                if (cross(b - a, p - a) >= -1e-14 && cross(c - b, p - b) >= -1e-14 &&
                    cross(a - c, p - c) >= -1e-14) {
                    ear = false;
                    break;
                }
            }
            if (!ear) continue;
            out.push_back({ia, ib, ic});
            idx.erase(idx.begin() + k);
            clipped = true;
            break;
        }
        if (!clipped) break;
    }
    if (idx.size() == 3) out.push_back({idx[0], idx[1], idx[2]});
    return out;
}

std::vector<Vec2> clip_half_plane(const std::vector<Vec2>& convex, const Vec2& normal,
                                  double offset) {
    std::vector<Vec2> out;
    for (std::size_t i = 0, n = convex.size(); i < n; ++i) {
        const Vec2& a = convex[i];
        const Vec2& b = convex[(i + 1) % n];
        double da = normal.dot(a) - offset, db = normal.dot(b) - offset;
        if (da <= 0) out.push_back(a);
        if ((da < 0 && db > 0) || (da > 0 && db < 0)) out.push_back(a + da / (da - db) * (b - a));
    }
    return out;
}

}  // namespace floorscan::geometry
