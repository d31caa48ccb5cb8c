#pragma once

#include <vector>

#include "floorscan/model/floor_plan.h"

namespace floorscan::eval {

// Exact area of the intersection of two polygons (any orientation, convex or not; the interior
// follows the even-odd rule, which is the usual interior for simple polygons).
double polygon_intersection_area(const std::vector<model::Vec2>& a,
                                 const std::vector<model::Vec2>& b);

// Area enclosed by one polygon under the same even-odd rule (|shoelace| for simple polygons).
double polygon_region_area(const std::vector<model::Vec2>& polygon);

// Intersection over union of the two regions; 0 when both are empty.
double polygon_iou(const std::vector<model::Vec2>& a, const std::vector<model::Vec2>& b);

}  // namespace floorscan::eval
