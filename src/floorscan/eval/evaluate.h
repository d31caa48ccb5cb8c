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

// The floor of the ground truth (its rooms less stairs and floor holes) against the plan's rooms.
struct FloorScore {
    double gt_floor_m2 = 0;
    double covered_m2 = 0;    // GT floor inside some plan room
    double overlap_m2 = 0;    // inside two or more plan rooms
    double plan_area_m2 = 0;  // inside some plan room
    int stair_rooms = 0;      // plan rooms lying mostly (> 50 %) on a GT stair
    int merging_rooms = 0;    // plan rooms holding large parts of two or more GT rooms
    int split_rooms = 0;      // GT rooms with large parts in two or more plan rooms
    double coverage() const { return gt_floor_m2 > 0 ? covered_m2 / gt_floor_m2 : 1.0; }
    double overlap_share() const { return gt_floor_m2 > 0 ? overlap_m2 / gt_floor_m2 : 0.0; }
    void add(const FloorScore& other);
};

// Where the GT keeps what is no room: stairs and holes in a level's floor (gt.json's "stairs" and
// "floor_voids", by level index).
struct LevelHoles {
    std::vector<std::vector<model::Vec2>> stairs;
    std::vector<std::vector<model::Vec2>> voids;
};

// Whether the plan's up is the GT's up, from the two frames: M = R_gt R_plan^T maps plan
// directions into the GT frame; the plan's up must land on the GT's up and M must not mirror.
struct UpCheck {
    bool known = false;  // both files carry frames of the same input
    Eigen::Vector3d plan_up_in_gt = Eigen::Vector3d::UnitZ();
    double angle_deg = 0;  // between the plan's up and the GT's
    double determinant = 1;
    std::string verdict = "unknown";  // right, mirrored, upside down, axis wrong, unknown
    double scale_ratio = 1;           // plan scale_to_m / GT scale_to_m: 1 when the units are right
};

// Whether the plan sits where its own frame says: with frames alignment, the rigid fit of its
// rooms (AlignMode::kFit) is computed too; a plan whose fit matches at least half a room's IoU
// more, moved by more than 0.25 m or 3 degrees, is misplaced in its frame.
struct PlacementCheck {
    bool known = false;   // frames were used and the fit ran
    double fit_gain = 0;  // summed room IoU of the fit less that of the frames
    double offset_m = 0;  // how far the fit moves the plan's centre from where frames put it
    double rotation_deg = 0;
    bool misplaced = false;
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
    FloorScore floor;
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
    UpCheck up;
    PlacementCheck placement;
};

// Scores `plan` against `gt` after moving the plan into the GT frame (see AlignMode).
EvalResult evaluate(const model::FloorPlan& plan, const model::FloorPlan& gt,
                    const EvalOptions& options);

// Scores two levels already in the same frame; `holes` are the GT level's stairs and voids.
Scores score_level(const model::Level& plan, const model::Level& gt, const EvalOptions& options,
                   const LevelHoles& holes = {});

// The stairs and floor holes of every GT level, from gt.json's extra fields.
std::vector<LevelHoles> gt_level_holes(const model::FloorPlan& gt);

// The up check of two plans' frames (known only when both name the same input).
UpCheck check_up(const model::FloorPlan& plan, const model::FloorPlan& gt);

// Room vertices that are corners: duplicates and nearly collinear vertices removed.
std::vector<model::Vec2> room_corners(const std::vector<model::Vec2>& polygon,
                                      double collinear_tolerance_m);

nlohmann::json to_json(const EvalResult& result);

}  // namespace floorscan::eval
