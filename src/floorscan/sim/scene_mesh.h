#pragma once

#include <array>
#include <vector>

#include "floorscan/sim/layout.h"

namespace floorscan::sim {

// Planar pieces of the scene that are more than one polygon: ceilings that bend (gables, capped
// slopes) and floors with holes (stairwells, double-height voids).

using Tri2 = std::array<Vec2, 3>;

// Triangles covering `polygon` (simple, either orientation) minus the convex `holes`, split along
// the lines {p : p . direction = c} for every c of `cuts`, so that a height that is linear between
// cuts is exact on every triangle. Counter-clockwise.
std::vector<Tri2> region_triangles(const std::vector<Vec2>& polygon,
                                   const std::vector<std::vector<Vec2>>& holes,
                                   const Vec2& direction, const std::vector<double>& cuts);

// The holes of level `li`'s floor: its voids and the footprints of the stairs coming up from the
// level below.
std::vector<std::vector<Vec2>> floor_holes(const Layout& layout, std::size_t li);

}  // namespace floorscan::sim
