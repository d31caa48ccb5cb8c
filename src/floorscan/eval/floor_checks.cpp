#include "floorscan/eval/floor_checks.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>

#include "floorscan/eval/floor_cover.h"
#include "floorscan/eval/polygon_overlap.h"

namespace floorscan::eval {

using model::Vec2;
using nlohmann::json;

namespace {

constexpr double kPi = 3.14159265358979323846;

}  // namespace

json floor_json(const FloorScore& f) {
    return {{"gt_floor_m2", f.gt_floor_m2},       {"covered_m2", f.covered_m2},
            {"coverage", f.coverage()},           {"overlap_m2", f.overlap_m2},
            {"overlap_share", f.overlap_share()}, {"plan_area_m2", f.plan_area_m2},
            {"stair_rooms", f.stair_rooms},       {"merging_rooms", f.merging_rooms},
            {"split_rooms", f.split_rooms}};
}

// Floor coverage, overlap and rooms on stairs of one level pair.
FloorScore score_floor(const model::Level& plan, const model::Level& gt, const LevelHoles& holes) {
    std::vector<Polygon> gt_rooms, plan_rooms, cut = holes.stairs;
    cut.insert(cut.end(), holes.voids.begin(), holes.voids.end());
    for (const auto& r : gt.rooms) gt_rooms.push_back(r.polygon);
    for (const auto& r : plan.rooms) plan_rooms.push_back(r.polygon);
    const FloorAreas areas = floor_areas(gt_rooms, cut, plan_rooms);
    FloorScore f;
    f.gt_floor_m2 = areas.floor_m2;
    f.covered_m2 = areas.covered_m2;
    f.overlap_m2 = areas.overlap_m2;
    f.plan_area_m2 = areas.plan_m2;
    for (const auto& room : plan_rooms) {
        double on_stairs = 0;
        for (const auto& stair : holes.stairs) on_stairs += polygon_intersection_area(room, stair);
        if (on_stairs > 0.5 * polygon_region_area(room)) ++f.stair_rooms;
    }
    return f;
}

// A plan room merges GT rooms when it holds a large part of two or more of them; a GT room is
// split when large parts of it lie in two or more plan rooms. "Large": at least kLargePart of the
// GT room's area and at least kLargeArea.
constexpr double kLargePart = 0.3;
constexpr double kLargeArea = 1.0;  // m^2

void count_merges_and_splits(const std::vector<PolygonOverlap>& overlaps, std::size_t plan_rooms,
                             const std::vector<double>& gt_area, FloorScore* f) {
    // Large parts per plan room and per GT room; pairs that do not overlap have none.
    std::vector<int> parts_of_plan(plan_rooms, 0), parts_of_gt(gt_area.size(), 0);
    for (const auto& o : overlaps) {
        const auto i = static_cast<std::size_t>(o.a), j = static_cast<std::size_t>(o.b);
        if (o.area >= kLargeArea && o.area >= kLargePart * gt_area[j]) {
            ++parts_of_plan[i];
            ++parts_of_gt[j];
        }
    }
    for (int parts : parts_of_plan) f->merging_rooms += parts >= 2;
    for (int parts : parts_of_gt) f->split_rooms += parts >= 2;
}

std::vector<Polygon> extra_polygons(const json& list, std::size_t level) {
    std::vector<Polygon> out;
    if (!list.is_array()) return out;
    for (const auto& item : list) {
        if (!item.is_object() || !item.contains("polygon") || !item.contains("level")) continue;
        const json& l = item.at("level");
        if (!l.is_number_integer() || l.get<long long>() != static_cast<long long>(level)) continue;
        Polygon poly;
        for (const auto& p : item.at("polygon")) {
            if (p.is_array() && p.size() == 2 && p[0].is_number() && p[1].is_number())
                poly.emplace_back(p[0].get<double>(), p[1].get<double>());
        }
        if (poly.size() >= 3) out.push_back(std::move(poly));
    }
    return out;
}

void FloorScore::add(const FloorScore& other) {
    gt_floor_m2 += other.gt_floor_m2;
    covered_m2 += other.covered_m2;
    overlap_m2 += other.overlap_m2;
    plan_area_m2 += other.plan_area_m2;
    stair_rooms += other.stair_rooms;
    merging_rooms += other.merging_rooms;
    split_rooms += other.split_rooms;
}

std::vector<LevelHoles> gt_level_holes(const model::FloorPlan& gt) {
    std::vector<LevelHoles> out(gt.levels.size());
    const json none = json::array();
    const json& stairs = gt.extra.contains("stairs") ? gt.extra.at("stairs") : none;
    const json& voids = gt.extra.contains("floor_voids") ? gt.extra.at("floor_voids") : none;
    for (std::size_t i = 0; i < out.size(); ++i) {
        out[i].stairs = extra_polygons(stairs, i);
        out[i].voids = extra_polygons(voids, i);
    }
    return out;
}

UpCheck check_up(const model::FloorPlan& plan, const model::FloorPlan& gt) {
    UpCheck up;
    if (!frames_refer_to_same_input(plan, gt)) return up;
    up.known = true;
    const Eigen::Matrix3d m = gt.frame.rotation * plan.frame.rotation.transpose();
    up.plan_up_in_gt = m.col(2).normalized();
    up.angle_deg = std::acos(std::clamp(up.plan_up_in_gt.z(), -1.0, 1.0)) * 180.0 / kPi;
    up.determinant = m.determinant();
    up.scale_ratio = gt.frame.scale_to_m > 0 ? plan.frame.scale_to_m / gt.frame.scale_to_m : 0.0;
    // Levelling errs by well under a degree; beyond this the plan stands on another axis.
    constexpr double kUpTolerance = 5.0;  // degrees
    if (up.angle_deg <= kUpTolerance) {
        up.verdict = up.determinant > 0 ? "right" : "mirrored";
    } else if (up.angle_deg >= 180.0 - kUpTolerance) {
        up.verdict = "upside down";
    } else {
        up.verdict = "axis wrong";
    }
    return up;
}

json up_json(const UpCheck& up) {
    if (!up.known) return {{"verdict", up.verdict}};
    const auto& v = up.plan_up_in_gt;
    return {{"verdict", up.verdict},
            {"plan_up_in_gt", {v.x(), v.y(), v.z()}},
            {"angle_deg", up.angle_deg},
            {"determinant", up.determinant},
            {"scale_ratio", up.scale_ratio}};
}

json placement_json(const PlacementCheck& c) {
    if (!c.known) return nullptr;
    return {{"fit_gain", c.fit_gain},
            {"offset_m", c.offset_m},
            {"rotation_deg", c.rotation_deg},
            {"misplaced", c.misplaced}};
}

}  // namespace floorscan::eval
