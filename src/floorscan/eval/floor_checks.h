#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <vector>

#include "floorscan/eval/evaluate.h"
#include "floorscan/eval/polygon_overlap.h"

namespace floorscan::eval {

// The floor and frame checks of evaluate(): floor coverage, overlap, merged and split rooms,
// rooms on stairs, the up check, and their JSON.

// Floor coverage, overlap and rooms on stairs of one level pair in the same frame.
FloorScore score_floor(const model::Level& plan, const model::Level& gt, const LevelHoles& holes);

// Merged and split rooms from the overlapping plan (a) and GT (b) rooms with their intersection
// areas (m^2), and the GT room areas.
void count_merges_and_splits(const std::vector<PolygonOverlap>& overlaps, std::size_t plan_rooms,
                             const std::vector<double>& gt_area, FloorScore* f);

nlohmann::json floor_json(const FloorScore& f);
nlohmann::json up_json(const UpCheck& up);
nlohmann::json placement_json(const PlacementCheck& c);

}  // namespace floorscan::eval
