#include "floorscan/sim/scene_mesh.h"

#include <algorithm>
#include <cmath>

#include "floorscan/sim/scene.h"

namespace floorscan::sim {

namespace {

constexpr double kTinyArea = 1e-10;  // m^2: pieces smaller than this are dropped

double cross2(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

double signed_area(const std::vector<Vec2>& poly) {
    double a = 0;
    for (std::size_t i = 0, n = poly.size(); i < n; ++i) a += cross2(poly[i], poly[(i + 1) % n]);
    return 0.5 * a;
}

// Convex piece minus a convex hole (counter-clockwise): the parts outside each hole edge in turn.
std::vector<std::vector<Vec2>> subtract_convex(const std::vector<Vec2>& piece,
                                               const std::vector<Vec2>& hole) {
    std::vector<std::vector<Vec2>> out;
    std::vector<Vec2> rest = piece;
    for (std::size_t i = 0, n = hole.size(); i < n && rest.size() >= 3; ++i) {
        Vec2 e = hole[(i + 1) % n] - hole[i];
        Vec2 normal(-e.y(), e.x());  // points into the hole
        double offset = normal.dot(hole[i]);
        std::vector<Vec2> outside = clip_half_plane(rest, normal, offset);
        if (outside.size() >= 3 && std::abs(signed_area(outside)) > kTinyArea)
            out.push_back(outside);
        rest = clip_half_plane(rest, -normal, -offset);
    }
    return out;  // what is left of `rest` lies inside the hole
}

}  // namespace

bool point_in_polygon(const std::vector<Vec2>& poly, const Vec2& p) {
    bool inside = false;
    for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
        const Vec2& a = poly[i];
        const Vec2& b = poly[j];
        if ((a.y() > p.y()) != (b.y() > p.y()) &&
            p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x()) {
            inside = !inside;
        }
    }
    return inside;
}

std::vector<std::array<std::size_t, 3>> triangulate_polygon(const std::vector<Vec2>& polygon) {
    std::vector<std::array<std::size_t, 3>> out;
    std::vector<std::size_t> idx(polygon.size());
    for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = i;
    if (signed_area(polygon) < 0) std::reverse(idx.begin(), idx.end());
    std::size_t guard = 0;
    while (idx.size() > 3 && guard++ < 10 * polygon.size() * polygon.size()) {
        bool clipped = false;
        for (std::size_t k = 0, n = idx.size(); k < n; ++k) {
            std::size_t ia = idx[(k + n - 1) % n], ib = idx[k], ic = idx[(k + 1) % n];
            const Vec2 &a = polygon[ia], &b = polygon[ib], &c = polygon[ic];
            double turn = cross2(b - a, c - b);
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
                if (cross2(b - a, p - a) >= -1e-14 && cross2(c - b, p - b) >= -1e-14 &&
                    cross2(a - c, p - c) >= -1e-14) {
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

std::vector<Tri2> region_triangles(const std::vector<Vec2>& polygon,
                                   const std::vector<std::vector<Vec2>>& holes,
                                   const Vec2& direction, const std::vector<double>& cuts) {
    std::vector<std::vector<Vec2>> pieces;
    for (const auto& t : triangulate_polygon(polygon))
        pieces.push_back({polygon[t[0]], polygon[t[1]], polygon[t[2]]});
    for (double c : cuts) {
        std::vector<std::vector<Vec2>> next;
        for (const auto& p : pieces) {
            for (double side : {1.0, -1.0}) {
                auto half = clip_half_plane(p, side * direction, side * c);
                if (half.size() >= 3 && std::abs(signed_area(half)) > kTinyArea)
                    next.push_back(half);
            }
        }
        pieces.swap(next);
    }
    for (auto hole : holes) {
        if (signed_area(hole) < 0) std::reverse(hole.begin(), hole.end());
        std::vector<std::vector<Vec2>> next;
        for (const auto& p : pieces) {
            for (auto& q : subtract_convex(p, hole)) next.push_back(std::move(q));
        }
        pieces.swap(next);
    }
    std::vector<Tri2> out;
    for (auto& p : pieces) {
        if (signed_area(p) < 0) std::reverse(p.begin(), p.end());
        for (std::size_t k = 1; k + 1 < p.size(); ++k) {
            Tri2 t{p[0], p[k], p[k + 1]};
            if (std::abs(cross2(t[1] - t[0], t[2] - t[0])) > 2 * kTinyArea) out.push_back(t);
        }
    }
    return out;
}

std::vector<std::vector<Vec2>> floor_holes(const Layout& layout, std::size_t li) {
    std::vector<std::vector<Vec2>> holes = layout.levels[li].voids;
    if (li > 0) {
        for (const auto& st : layout.levels[li - 1].stairs) {
            if (!st.rise) holes.push_back(st.footprint());
        }
    }
    return holes;
}

}  // namespace floorscan::sim
