#pragma once

#include <string>
#include <vector>

#include "floorscan/model/floor_plan.h"

namespace floorscan::eval {

// A rigid motion of the plane (rotation about z, then translation) and a vertical offset:
// point_in_gt = R(angle) * point_in_plan + translation, z_in_gt = z_in_plan + z_offset.
struct Rigid2 {
    double angle_rad = 0;
    model::Vec2 translation = model::Vec2::Zero();
    double z_offset = 0;
    model::Vec2 apply(const model::Vec2& point) const;
};

enum class AlignMode { kAuto, kFrames, kFit, kNone };
const char* align_mode_name(AlignMode mode);
// Throws UsageError for anything but auto, frames, fit, none.
AlignMode align_mode_from_name(const std::string& name);

// Whether both plans record their input and name the same file ("path" or "file", compared by file
// name; else equal "points" counts), so that their frames can be composed exactly.
bool frames_refer_to_same_input(const model::FloorPlan& plan, const model::FloorPlan& gt);

// gt_from_plan = gt.frame o plan.frame^-1, restricted to a rotation about z plus a translation.
// Appends a warning when the two frames disagree about up or about the scale.
Rigid2 gt_from_plan_by_frames(const model::FloorPlan& plan, const model::FloorPlan& gt,
                              std::vector<std::string>* warnings);

// The dominant wall direction modulo 90 degrees, in [0, pi/2): the mode of the length-weighted
// histogram of room-edge and wall directions, refined by the weighted mean around it.
double dominant_direction(const model::Level& level);

// Rooms of one level pair used by the fit; the i-th plan level is fitted to the i-th GT level.
struct LevelPair {
    const model::Level* plan;
    const model::Level* gt;
};

// Rigid 2D fit of matched rooms: for each of the four 90-degree turns of the dominant-direction
// alignment, alternate room matching (by centroid) and a weighted Kabsch/Umeyama fit of the matched
// centroids, then keep the turn with the largest summed IoU of the rooms matched at IoU >= 0.5
// (plus a small bonus per door or window matched, which breaks the symmetry of rectangles), and
// refine its translation by the median offset of nearby corners and wall ends. `*score` receives
// the summed IoU. z_offset aligns the lowest floors.
Rigid2 fit_gt_from_plan(const std::vector<LevelPair>& levels, double* score);

// The plan moved into the GT frame: polygons (re-finished), walls, openings, floor and ceiling z.
model::FloorPlan transformed(const model::FloorPlan& plan, const Rigid2& gt_from_plan);

}  // namespace floorscan::eval
