#include "floorscan/render/occupancy.h"

#include <cmath>

namespace floorscan::render {

namespace {
constexpr double kParallelClearancePt = 3;
// Shapes that only touch (a door swing along its jamb, a room dimension at the room's corner)
// do not collide: overlaps shallower than this (pt) are rounding.
constexpr double kTouchPt = 0.05;

bool overlap(const Polygon& a, const Polygon& b) { return convex_overlap_depth(a, b) > kTouchPt; }
}  // namespace

void Occupancy::add(Polygon polygon) {
    boxes_.push_back(bounds(polygon));
    polygons_.push_back(std::move(polygon));
}

bool Occupancy::hits(const Polygon& polygon) const {
    Box box = bounds(polygon);
    for (std::size_t i = 0; i < polygons_.size(); ++i) {
        if (boxes_[i].overlaps(box) && overlap(polygons_[i], polygon)) return true;
    }
    return false;
}

bool Occupancy::hits_one(std::size_t i, const Polygon& polygon) const {
    return boxes_[i].overlaps(bounds(polygon)) && overlap(polygons_[i], polygon);
}

bool Occupancy::entered_by(const Vec2& a, const Vec2& b) const {
    Box box;
    box.add(a);
    box.add(b);
    box.min -= Vec2::Constant(kTouchPt);
    box.max += Vec2::Constant(kTouchPt);
    for (std::size_t i = 0; i < polygons_.size(); ++i) {
        if (boxes_[i].overlaps(box) && segment_enters(a, b, polygons_[i], kTouchPt)) return true;
    }
    return false;
}

void LineOccupancy::add(const Vec2& a, const Vec2& b) {
    Vec2 d = b - a;
    directions_.push_back(d.norm() > 0 ? Vec2(d.normalized()) : Vec2(1, 0));
    lines_.add(line_rect(a, b, kParallelClearancePt));
}

bool LineOccupancy::runs_along(const Vec2& a, const Vec2& b) const {
    Vec2 d = b - a;
    Vec2 u = d.norm() > 0 ? Vec2(d.normalized()) : Vec2(1, 0);
    Polygon rect = line_rect(a, b, kParallelClearancePt);
    for (std::size_t i = 0; i < directions_.size(); ++i) {
        if (std::abs(directions_[i].dot(u)) > 0.9 && lines_.hits_one(i, rect)) return true;
    }
    return false;
}

Polygon line_rect(const Vec2& a, const Vec2& b, double half_width_pt) {
    return segment_rect(a, b, half_width_pt);
}

}  // namespace floorscan::render
