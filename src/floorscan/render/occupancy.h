#pragma once

#include <vector>

#include "floorscan/render/geometry.h"

namespace floorscan::render {

// What the label placement has put down so far: convex polygons, tested exactly (separating
// axes) after a bounding-box test.
class Occupancy {
public:
    void add(Polygon polygon);
    bool hits(const Polygon& polygon) const;
    bool hits_one(std::size_t i, const Polygon& polygon) const;
    // Whether the segment enters one of the polygons (geometry.h: segment_enters).
    bool entered_by(const Vec2& a, const Vec2& b) const;
    std::size_t size() const { return polygons_.size(); }

private:
    std::vector<Polygon> polygons_;
    std::vector<Box> boxes_;
};

// Dimension lines: a new one may cross another at an angle (an extension line crosses the chain
// beside it at its ends) but must not run along one, where the two would read as one.
class LineOccupancy {
public:
    void add(const Vec2& a, const Vec2& b);
    bool runs_along(const Vec2& a, const Vec2& b) const;
    // For texts and swings, which must keep off every line.
    bool hits(const Polygon& polygon) const { return lines_.hits(polygon); }

private:
    std::vector<Vec2> directions_;
    Occupancy lines_;
};

// A thin rectangle around a drawn line, for the occupancies and the drawing check.
Polygon line_rect(const Vec2& a, const Vec2& b, double half_width_pt = 0.5);

}  // namespace floorscan::render
