#pragma once

#include <string>
#include <vector>

#include "floorscan/render/layout.h"

namespace floorscan::render {

// The check of a laid-out drawing (not of its pixels): the boxes of all texts (room labels and
// dimension values), the dimension and extension lines and the door swings, tested pairwise and
// against the walls, with the exact convex shapes (separating axes; overlaps shallower than
// `kCheckTolerancePt` are touching). Also counted: a room label outside its room, a dimension
// line through a room (an outside dimension entering a room, or a room's dimension leaving it).
// Allowed: an extension line crossing another dimension's lines (chains meet that way) and the
// lines of one chain meeting at its ticks.
constexpr double kCheckTolerancePt = 0.25;

struct DrawingCheck {
    std::size_t texts = 0;  // what was checked
    std::size_t dimensions = 0;
    std::size_t swings = 0;
    std::size_t walls = 0;
    std::vector<std::string> collisions;  // one line each: what meets what
    std::size_t count() const { return collisions.size(); }
};

DrawingCheck check_drawing(const LevelLayout& layout);

}  // namespace floorscan::render
