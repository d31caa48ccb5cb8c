#include "floorscan/sim/scene_mesh.h"

#include <algorithm>
#include <cmath>

#include "floorscan/core/geometry.h"
#include "floorscan/sim/scene.h"

namespace floorscan::sim {

namespace {

constexpr double kTinyArea = 1e-10;  // m^2: pieces smaller than this are dropped

// Convex piece minus a convex hole (counter-clockwise): the parts outside each hole edge in turn.
std::vector<std::vector<Vec2>> subtract_convex(const std::vector<Vec2>& piece,
                                               const std::vector<Vec2>& hole) {
    std::vector<std::vector<Vec2>> out;
    std::vector<Vec2> rest = piece;
    for (std::size_t i = 0, n = hole.size(); i < n && rest.size() >= 3; ++i) {
        Vec2 e = hole[(i + 1) % n] - hole[i];
        Vec2 normal(-e.y(), e.x());  // points into the hole
        double offset = normal.dot(hole[i]);
        std::vector<Vec2> outside = geometry::clip_half_plane(rest, normal, offset);
        if (outside.size() >= 3 && std::abs(geometry::polygon_area(outside)) > kTinyArea)
            out.push_back(outside);
        rest = geometry::clip_half_plane(rest, -normal, -offset);
    }
    return out;  // what is left of `rest` lies inside the hole
}

}  // namespace

std::vector<Tri2> region_triangles(const std::vector<Vec2>& polygon,
                                   const std::vector<std::vector<Vec2>>& holes,
                                   const Vec2& direction, const std::vector<double>& cuts) {
    std::vector<std::vector<Vec2>> pieces;
    for (const auto& t : geometry::triangulate_polygon(polygon))
        pieces.push_back({polygon[t[0]], polygon[t[1]], polygon[t[2]]});
    for (double c : cuts) {
        std::vector<std::vector<Vec2>> next;
        for (const auto& p : pieces) {
            for (double side : {1.0, -1.0}) {
                auto half = geometry::clip_half_plane(p, side * direction, side * c);
                if (half.size() >= 3 && std::abs(geometry::polygon_area(half)) > kTinyArea)
                    next.push_back(half);
            }
        }
        pieces.swap(next);
    }
    for (auto hole : holes) {
        if (geometry::polygon_area(hole) < 0) std::reverse(hole.begin(), hole.end());
        std::vector<std::vector<Vec2>> next;
        for (const auto& p : pieces) {
            for (auto& q : subtract_convex(p, hole)) next.push_back(std::move(q));
        }
        pieces.swap(next);
    }
    std::vector<Tri2> out;
    for (auto& p : pieces) {
        if (geometry::polygon_area(p) < 0) std::reverse(p.begin(), p.end());
        for (std::size_t k = 1; k + 1 < p.size(); ++k) {
            Tri2 t{p[0], p[k], p[k + 1]};
            if (std::abs(geometry::cross(t[1] - t[0], t[2] - t[0])) > 2 * kTinyArea)
                out.push_back(t);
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
