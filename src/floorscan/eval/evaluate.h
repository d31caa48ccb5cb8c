#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "floorscan/eval/alignment.h"
#include "floorscan/model/floor_plan.h"

namespace floorscan::eval {

struct EvalOptions {
    double room_iou_threshold = 0.5;  // a room pair counts from this IoU
    std::vector<double> corner_tolerances_m = {0.05, 0.10, 0.20};
    std::vector<double> wall_endpoint_tolerances_m = {0.05, 0.10, 0.20};
    double opening_center_tolerance_m = 0.3;  // door/window centre distance
    double short_wall_m = 0.3;                // plan walls shorter are checked
    double collinear_tolerance_m = 0.005;     // room vertices this close to their neighbours' line
                                              // are not corners
    AlignMode align = AlignMode::kAuto;
    // Input limits: beyond them a file is refused (check_sizes), not scored for minutes.
    std::size_t max_polygon_vertices = 1'000'000;  // per room
    std::size_t max_rooms = 20'000;                // per plan
    std::size_t max_items = 2'000'000;             // walls, openings and room vertices per plan
    void validate() const;                         // throws UsageError
};

// Throws InputError (stage "eval", naming `source` and the JSON path) when `plan` exceeds the
// limits of `options`. evaluate() checks both plans; callers that know the file names check
// first, so that the message names the file.
void check_sizes(const model::FloorPlan& plan, const std::string& source,
                 const EvalOptions& options);

// Counts and their precision = tp / predicted, recall = tp / ground_truth, F1 = their harmonic
// mean. An empty side is vacuously perfect: precision is 1 with no predictions and recall is 1 with
// no ground truth, so F1 is 1 only when both are empty and 0 when just one is.
struct Prf {
    int tp = 0;
    int predicted = 0;
    int ground_truth = 0;
    double precision() const;
    double recall() const;
    double f1() const;
    void add(const Prf& other);
};

// Mean and maximum of a set of non-negative errors.
struct ErrorStats {
    int count = 0;
    double sum = 0;
    double max = 0;
    void add(double error);
    void add(const ErrorStats& other);
    double mean() const { return count ? sum / count : 0.0; }
};

struct ToleranceScore {
    double tolerance_m = 0;
    Prf prf;
};

struct RoomMatch {
    std::string plan_id;
    std::string gt_id;
    double iou = 0;
    double width_error = 0;  // |plan - gt| / gt
    double length_error = 0;
    double area_error = 0;
    double ceiling_error_m = -1;  // |plan - gt|, -1 when either height is unknown
};

struct OpeningScore {
    Prf prf;
    ErrorStats width_error_m;  // |plan - gt| of matched openings
};

struct Scores {
    Prf rooms;
    double iou_sum = 0;  // of the counted room matches
    std::vector<RoomMatch> room_matches;
    ErrorStats width_error, length_error, area_error;  // relative, over counted room matches
    ErrorStats ceiling_error_m;
    std::vector<ToleranceScore> corners;
    std::vector<ToleranceScore> wall_endpoints;
    OpeningScore doors, windows, other_openings;
    int plan_walls = 0;
    int gt_walls = 0;
    int spurious_short_walls = 0;  // plan walls shorter than short_wall_m matching no GT wall
    void add(const Scores& other);
};

struct LevelResult {
    std::string plan_level;  // empty when the GT level has no counterpart
    std::string gt_level;    // empty when the plan level has no counterpart
    Scores scores;
};

struct EvalResult {
    AlignMode alignment = AlignMode::kNone;  // what was used: frames, fit or none
    Rigid2 gt_from_plan;
    double fit_score = 0;  // summed IoU of the fit, when fitted
    std::vector<std::string> warnings;
    int plan_levels = 0;
    int gt_levels = 0;
    int matched_levels = 0;
    std::vector<LevelResult> levels;
    Scores overall;
};

// Scores `plan` against `gt` after moving the plan into the GT frame (see AlignMode).
EvalResult evaluate(const model::FloorPlan& plan, const model::FloorPlan& gt,
                    const EvalOptions& options);

// Scores two levels already in the same frame.
Scores score_level(const model::Level& plan, const model::Level& gt, const EvalOptions& options);

// Room vertices that are corners: duplicates and nearly collinear vertices removed.
std::vector<model::Vec2> room_corners(const std::vector<model::Vec2>& polygon,
                                      double collinear_tolerance_m);

nlohmann::json to_json(const EvalResult& result);

}  // namespace floorscan::eval
