#pragma once

#include <vector>

#include "floorscan/core/geometry.h"
#include "floorscan/model/floor_plan.h"

namespace floorscan::render {

using model::Vec2;
using Polygon = std::vector<Vec2>;

struct Box {
    Vec2 min = Vec2::Constant(1e300);
    Vec2 max = Vec2::Constant(-1e300);
    void add(const Vec2& p) {
        min = min.cwiseMin(p);
        max = max.cwiseMax(p);
    }
    void add(const Polygon& polygon) {
        for (const auto& p : polygon) add(p);
    }
    bool empty() const { return min.x() > max.x(); }
    bool overlaps(const Box& other) const {
        return min.x() < other.max.x() && other.min.x() < max.x() && min.y() < other.max.y() &&
               other.min.y() < max.y();
    }
};

Box bounds(const Polygon& polygon);

// Rectangle centred on `center` with its width along the unit vector `along`.
Polygon oriented_rect(const Vec2& center, const Vec2& along, double width, double height);
// Rectangle around the segment a-b, `half_width` to each side.
Polygon segment_rect(const Vec2& a, const Vec2& b, double half_width);

// Separating-axis test of two convex polygons; touching edges do not count as overlap.
bool convex_overlap(const Polygon& a, const Polygon& b);
// How deep two convex polygons overlap: the smallest overlap of their projections over the
// edge normals of both (<= 0 when they are apart or only touch).
double convex_overlap_depth(const Polygon& a, const Polygon& b);
using geometry::distance_to_boundary;
using geometry::distance_to_segment;
using geometry::point_in_polygon;
using geometry::segments_cross;
// True when the segment a-b enters the polygon: crosses an edge, or runs inside it farther than
// `margin` from its boundary. A segment along an edge (an extension line continuing a wall's
// face) does not.
bool segment_enters(const Vec2& a, const Vec2& b, const Polygon& polygon, double margin);
// True when the convex polygon lies inside `polygon` (which may be concave).
bool convex_inside(const Polygon& convex, const Polygon& polygon);

}  // namespace floorscan::render
