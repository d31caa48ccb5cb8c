#pragma once

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <utility>
#include <vector>

// Plane geometry in metres: the one place for the polygon and segment helpers that the scan
// tools, the plan model, the simulator, the scorer and the drawings share. A polygon is a vector
// of corners, not closed (last != first): the last corner joins the first.

namespace floorscan::geometry {

using Vec2 = Eigen::Vector2d;

// z of the 3D cross product of (a, 0) and (b, 0): > 0 when b turns left of a.
inline double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

double polygon_area(const std::vector<Vec2>& polygon);  // signed, > 0 when counter-clockwise
double polygon_perimeter(const std::vector<Vec2>& polygon);
// Counter-clockwise convex hull without collinear corners (Andrew's monotone chain).
std::vector<Vec2> convex_hull(std::vector<Vec2> points);
// Width (shorter) and length (longer) of the minimum-area enclosing rectangle (rotating calipers).
std::pair<double, double> min_area_rect_size(const std::vector<Vec2>& polygon);

// Even-odd rule; points on an edge may fall either way.
bool point_in_polygon(const Vec2& p, const std::vector<Vec2>& polygon);
double distance_to_segment(const Vec2& p, const Vec2& a, const Vec2& b);
// Distance from `p` to the nearest edge of `polygon` (infinity for an empty polygon).
double distance_to_boundary(const Vec2& p, const std::vector<Vec2>& polygon);
// True when `p` lies within `tolerance_m` of the segment a-b (a != b).
bool point_on_segment(const Vec2& p, const Vec2& a, const Vec2& b, double tolerance_m);

// True when the segments a-b and c-d cross at one point inside both: each one's ends lie on
// opposite sides of the other's line, farther than `tolerance_m2` (a cross product, m^2) from it.
// Touching, collinear and end-to-end pairs do not cross.
bool segments_cross(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d,
                    double tolerance_m2 = 0);

// A convex polygon clipped to the half-plane {p : normal . p <= offset} (Sutherland-Hodgman).
std::vector<Vec2> clip_half_plane(const std::vector<Vec2>& convex, const Vec2& normal,
                                  double offset);
// Triangles of a simple polygon (either orientation) by ear clipping, as indices into `polygon`,
// counter-clockwise; collinear corners are dropped.
std::vector<std::array<std::size_t, 3>> triangulate_polygon(const std::vector<Vec2>& polygon);

}  // namespace floorscan::geometry
