#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <vector>

#include "floorscan/eval/evaluate.h"

namespace floorscan::eval {

// The floor and frame checks of evaluate(): floor coverage, overlap, merged and split rooms,
// rooms on stairs, the up check, and their JSON.

// Floor coverage, overlap and rooms on stairs of one level pair in the same frame.
FloorScore score_floor(const model::Level& plan, const model::Level& gt, const LevelHoles& holes);

// Merged and split rooms from the plan x GT room intersection areas (m^2) and the GT room areas.
void count_merges_and_splits(const Eigen::MatrixXd& inter, const std::vector<double>& gt_area,
                             FloorScore* f);

nlohmann::json floor_json(const FloorScore& f);
nlohmann::json up_json(const UpCheck& up);
nlohmann::json placement_json(const PlacementCheck& c);

}  // namespace floorscan::eval
