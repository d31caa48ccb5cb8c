#pragma once

#include <vector>

#include "floorscan/model/floor_plan.h"

namespace floorscan::eval {

using Polygon = std::vector<model::Vec2>;

// Areas of one level's floor against a plan's rooms, exact (the slab integration of
// polygon_overlap.h over every polygon at once; each polygon by the even-odd rule).
struct FloorAreas {
    double floor_m2 = 0;    // union of the GT rooms minus the union of the holes
    double covered_m2 = 0;  // of that floor, inside at least one plan room
    double overlap_m2 = 0;  // anywhere, inside two or more plan rooms
    double plan_m2 = 0;     // union of the plan rooms
};

FloorAreas floor_areas(const std::vector<Polygon>& gt_rooms, const std::vector<Polygon>& holes,
                       const std::vector<Polygon>& plan_rooms);

}  // namespace floorscan::eval
