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

// A pair of matched polygons.
struct PolygonMatch {
    int a;
    int b;
    double iou;
};

// Two polygons that overlap, and the area (m^2) of their intersection.
struct PolygonOverlap {
    int a;
    int b;
    double area;
};

// The one-to-one matching of polygons `a` to polygons `b` that maximises the summed IoU (the
// optimum of assign_min_cost on 1 - IoU), computing the IoU only of pairs in the same group
// (optional, else all 0) whose bounding boxes overlap, and solving it sparsely. Returns the
// matched pairs with IoU > 0; `overlaps` (optional) receives every pair whose intersection has
// an area.
std::vector<PolygonMatch> match_polygons(const std::vector<const std::vector<model::Vec2>*>& a,
                                         const std::vector<const std::vector<model::Vec2>*>& b,
                                         const std::vector<int>* group_a = nullptr,
                                         const std::vector<int>* group_b = nullptr,
                                         std::vector<PolygonOverlap>* overlaps = nullptr);

}  // namespace floorscan::eval
