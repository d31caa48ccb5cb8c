#pragma once

#include <string>

#include "floorscan/model/floor_plan.h"

namespace floorscan::model {

// The drawing frame of a level: the plan frame turned by Level::drawing_rotation_deg about the
// origin, so that the building's walls run along the page. plan.json and the IFC model keep the
// plan frame; the drawings (PNG, SVG, PDF, DXF, the viewer) are made in the drawing frame.

// The length-weighted dominant wall direction of the level, folded into (-45°, 45°] (walls at
// right angles vote for the same direction). Without walls the room edges vote. 0 when the level
// has neither.
double dominant_wall_direction_deg(const Level& level);

// The turn that brings the level's dominant wall direction onto the page's x axis (degrees,
// within ±45°; 0 below a hundredth of a degree, where it would only blur exact coordinates).
double building_rotation_deg(const Level& level);

// "building" (the default): each level turned so its dominant wall direction is horizontal;
// "scan": every level keeps the scan's frame (rotation 0).
void set_drawing_rotations(FloorPlan& plan, const std::string& orientation);
bool valid_orientation(const std::string& orientation);

Vec2 rotate_deg(const Vec2& p, double degrees);
// A copy of the level with every coordinate in its drawing frame (rotation then 0).
Level level_in_drawing_frame(const Level& level);

}  // namespace floorscan::model
