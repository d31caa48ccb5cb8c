#include "floorscan/eval/evaluate.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "floorscan/core/error.h"
#include "floorscan/core/log.h"
#include "floorscan/eval/floor_checks.h"
#include "floorscan/eval/hungarian.h"
#include "floorscan/eval/polygon_overlap.h"

namespace floorscan::eval {

using model::Vec2;
using nlohmann::json;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kLevelTolerance = 1.0;  // m between matched floor heights
// Each point is matched among its nearest this many within the tolerance: all of them in any
// plan (corners are centimetres apart at most where walls meet), a bound on the pairs where a
// polygon of many thousand vertices packs hundreds within 20 cm.
constexpr std::size_t kMaxCandidates = 16;
// A short plan wall is genuine when a GT wall has both end points this close.
constexpr double kShortWallMatch = 0.1;

double relative_error(double value, double truth) {
    return truth > 0 ? std::abs(value - truth) / truth : 0.0;
}

std::vector<ToleranceScore> score_points(const std::vector<Vec2>& plan, const std::vector<Vec2>& gt,
                                         const std::vector<double>& tolerances) {
    std::vector<ToleranceScore> out;
    for (double tolerance : tolerances) {
        ToleranceScore s;
        s.tolerance_m = tolerance;
        s.prf.tp = static_cast<int>(
            match_points_within(plan, gt, tolerance, nullptr, nullptr, kMaxCandidates).size());
        s.prf.predicted = static_cast<int>(plan.size());
        s.prf.ground_truth = static_cast<int>(gt.size());
        out.push_back(s);
    }
    return out;
}

OpeningScore score_openings(const model::Level& plan, const model::Level& gt,
                            model::OpeningType type, double tolerance) {
    std::vector<const model::Opening*> p, g;
    std::vector<Vec2> pc, gc;
    for (const auto& o : plan.openings) {
        if (o.type == type) p.push_back(&o), pc.push_back(o.center);
    }
    for (const auto& o : gt.openings) {
        if (o.type == type) g.push_back(&o), gc.push_back(o.center);
    }
    OpeningScore s;
    s.prf.predicted = static_cast<int>(p.size());
    s.prf.ground_truth = static_cast<int>(g.size());
    for (const auto& [i, j] :
         match_points_within(pc, gc, tolerance, nullptr, nullptr, kMaxCandidates)) {
        ++s.prf.tp;
        s.width_error_m.add(std::abs(p[i]->width_m - g[j]->width_m));
    }
    return s;
}

int spurious_short_walls(const model::Level& plan, const model::Level& gt, double short_wall_m) {
    int count = 0;
    for (const auto& w : plan.walls) {
        if (w.length_m() >= short_wall_m) continue;
        bool genuine = false;
        for (const auto& g : gt.walls) {
            const double same = std::max((w.start - g.start).norm(), (w.end - g.end).norm());
            const double flipped = std::max((w.start - g.end).norm(), (w.end - g.start).norm());
            if (std::min(same, flipped) <= kShortWallMatch) {
                genuine = true;
                break;
            }
        }
        if (!genuine) ++count;
    }
    return count;
}

json prf_json(const Prf& p) {
    return {{"tp", p.tp},
            {"predicted", p.predicted},
            {"ground_truth", p.ground_truth},
            {"precision", p.precision()},
            {"recall", p.recall()},
            {"f1", p.f1()}};
}

json stats_json(const ErrorStats& s) {
    return {{"count", s.count}, {"mean", s.mean()}, {"max", s.max}};
}

json tolerance_json(const std::vector<ToleranceScore>& scores) {
    json out = json::array();
    for (const auto& s : scores) {
        json j = prf_json(s.prf);
        j["tolerance_m"] = s.tolerance_m;
        out.push_back(j);
    }
    return out;
}

json opening_json(const OpeningScore& s) {
    json j = prf_json(s.prf);
    j["width_error_m"] = stats_json(s.width_error_m);
    return j;
}

json scores_json(const Scores& s) {
    json matches = json::array();
    for (const auto& m : s.room_matches) {
        matches.push_back({{"plan", m.plan_id},
                           {"gt", m.gt_id},
                           {"iou", m.iou},
                           {"width_error", m.width_error},
                           {"length_error", m.length_error},
                           {"area_error", m.area_error},
                           {"ceiling_error_m",
                            m.ceiling_error_m >= 0 ? json(m.ceiling_error_m) : json(nullptr)}});
    }
    json rooms = prf_json(s.rooms);
    rooms["mean_iou"] = s.rooms.tp ? s.iou_sum / s.rooms.tp : 0.0;
    return {{"rooms", rooms},
            {"room_matches", matches},
            {"width_error", stats_json(s.width_error)},
            {"length_error", stats_json(s.length_error)},
            {"area_error", stats_json(s.area_error)},
            {"ceiling_error_m", stats_json(s.ceiling_error_m)},
            {"corners", tolerance_json(s.corners)},
            {"wall_endpoints", tolerance_json(s.wall_endpoints)},
            {"doors", opening_json(s.doors)},
            {"windows", opening_json(s.windows)},
            {"other_openings", opening_json(s.other_openings)},
            {"walls",
             {{"predicted", s.plan_walls},
              {"ground_truth", s.gt_walls},
              {"spurious_short", s.spurious_short_walls}}},
            {"floor", floor_json(s.floor)}};
}

void add_tolerance_scores(std::vector<ToleranceScore>& into,
                          const std::vector<ToleranceScore>& other) {
    if (into.empty()) {
        into = other;
        return;
    }
    for (std::size_t i = 0; i < into.size() && i < other.size(); ++i) into[i].prf.add(other[i].prf);
}

// Pairs levels by floor height: `offset_plan` and `offset_gt` are subtracted first.
std::vector<std::pair<int, int>> match_levels(const model::FloorPlan& plan,
                                              const model::FloorPlan& gt, double offset_plan,
                                              double offset_gt) {
    Eigen::MatrixXd d(plan.levels.size(), gt.levels.size());
    for (std::size_t i = 0; i < plan.levels.size(); ++i) {
        for (std::size_t j = 0; j < gt.levels.size(); ++j) {
            d(i, j) = std::abs((plan.levels[i].floor_z - offset_plan) -
                               (gt.levels[j].floor_z - offset_gt));
        }
    }
    // A plan with one level against GT with one level pairs them whatever the heights.
    if (plan.levels.size() == 1 && gt.levels.size() == 1) return {{0, 0}};
    return match_within(d, kLevelTolerance);
}

double lowest_floor(const model::FloorPlan& plan) {
    double z = std::numeric_limits<double>::infinity();
    for (const auto& level : plan.levels) z = std::min(z, level.floor_z);
    return plan.levels.empty() ? 0.0 : z;
}

}  // namespace

void EvalOptions::validate() const {
    auto fail = [](const std::string& what) { throw UsageError("eval", "", "options", what); };
    if (!(room_iou_threshold > 0 && room_iou_threshold <= 1)) {
        fail("the room IoU threshold must be in (0, 1]");
    }
    if (corner_tolerances_m.empty() || wall_endpoint_tolerances_m.empty()) {
        fail("at least one corner and one wall end-point tolerance is needed");
    }
    for (double t : corner_tolerances_m) {
        if (!(t > 0)) fail("corner tolerances must be positive");
    }
    for (double t : wall_endpoint_tolerances_m) {
        if (!(t > 0)) fail("wall end-point tolerances must be positive");
    }
    if (!(opening_center_tolerance_m > 0)) fail("the opening centre tolerance must be positive");
    if (!(short_wall_m >= 0)) fail("the short-wall length must not be negative");
    if (!(collinear_tolerance_m >= 0)) fail("the collinear tolerance must not be negative");
    if (max_polygon_vertices < 3 || max_rooms == 0 || max_items == 0)
        fail("the size limits must be positive");
}

void check_sizes(const model::FloorPlan& plan, const std::string& source,
                 const EvalOptions& options) {
    std::size_t rooms = 0, items = 0;
    for (std::size_t l = 0; l < plan.levels.size(); ++l) {
        const auto& level = plan.levels[l];
        const std::string where = "levels[" + std::to_string(l) + "]";
        for (std::size_t r = 0; r < level.rooms.size(); ++r) {
            const std::size_t n = level.rooms[r].polygon.size();
            if (n > options.max_polygon_vertices) {
                throw InputError("eval", source, where + ".rooms[" + std::to_string(r) + "]",
                                 log::str("a room polygon of ", n, " vertices; eval scores up to ",
                                          options.max_polygon_vertices));
            }
            items += n;
        }
        rooms += level.rooms.size();
        items += level.walls.size() + level.openings.size();
    }
    if (rooms > options.max_rooms) {
        throw InputError("eval", source, "levels",
                         log::str(rooms, " rooms; eval scores up to ", options.max_rooms));
    }
    if (items > options.max_items) {
        throw InputError("eval", source, "levels",
                         log::str(items, " room vertices, walls and openings; eval scores up to ",
                                  options.max_items));
    }
}

double Prf::precision() const { return predicted ? static_cast<double>(tp) / predicted : 1.0; }

double Prf::recall() const { return ground_truth ? static_cast<double>(tp) / ground_truth : 1.0; }

double Prf::f1() const {
    const double p = precision();
    const double r = recall();
    return p + r > 0 ? 2 * p * r / (p + r) : 0.0;
}

void Prf::add(const Prf& other) {
    tp += other.tp;
    predicted += other.predicted;
    ground_truth += other.ground_truth;
}

void ErrorStats::add(double error) {
    ++count;
    sum += error;
    max = std::max(max, error);
}

void ErrorStats::add(const ErrorStats& other) {
    count += other.count;
    sum += other.sum;
    max = std::max(max, other.max);
}

void Scores::add(const Scores& other) {
    rooms.add(other.rooms);
    iou_sum += other.iou_sum;
    room_matches.insert(room_matches.end(), other.room_matches.begin(), other.room_matches.end());
    width_error.add(other.width_error);
    length_error.add(other.length_error);
    area_error.add(other.area_error);
    ceiling_error_m.add(other.ceiling_error_m);
    add_tolerance_scores(corners, other.corners);
    add_tolerance_scores(wall_endpoints, other.wall_endpoints);
    doors.prf.add(other.doors.prf);
    doors.width_error_m.add(other.doors.width_error_m);
    windows.prf.add(other.windows.prf);
    windows.width_error_m.add(other.windows.width_error_m);
    other_openings.prf.add(other.other_openings.prf);
    other_openings.width_error_m.add(other.other_openings.width_error_m);
    plan_walls += other.plan_walls;
    gt_walls += other.gt_walls;
    spurious_short_walls += other.spurious_short_walls;
    floor.add(other.floor);
}

// Removes, one at a time, the first vertex (in polygon order) that lies within the tolerance of
// its neighbours' line, until none does. Removing a vertex changes only its two neighbours, so
// only they are tested again: the candidates are kept in order in a set, which gives the result
// of rescanning from the start after every removal in O(n log n).
std::vector<Vec2> room_corners(const std::vector<Vec2>& polygon, double collinear_tolerance_m) {
    const std::size_t n = polygon.size();
    if (n <= 3) return polygon;
    std::vector<std::size_t> prev(n), next(n);
    for (std::size_t i = 0; i < n; ++i) {
        prev[i] = (i + n - 1) % n;
        next[i] = (i + 1) % n;
    }
    auto removable = [&](std::size_t i) {
        const Vec2& a = polygon[prev[i]];
        const Vec2& here = polygon[i];
        const Vec2 chord = polygon[next[i]] - a;
        const double length = chord.norm();
        const Vec2 offset = here - a;
        const double deviation =
            length > 0 ? std::abs(chord.x() * offset.y() - chord.y() * offset.x()) / length
                       : offset.norm();
        return deviation <= collinear_tolerance_m;
    };
    std::set<std::size_t> candidates;
    for (std::size_t i = 0; i < n; ++i) candidates.insert(candidates.end(), i);
    std::vector<char> gone(n, 0);
    std::size_t left = n;
    while (left > 3 && !candidates.empty()) {
        const std::size_t i = *candidates.begin();
        candidates.erase(candidates.begin());
        if (!removable(i)) continue;
        gone[i] = 1;
        --left;
        next[prev[i]] = next[i];
        prev[next[i]] = prev[i];
        candidates.insert(prev[i]);
        candidates.insert(next[i]);
    }
    std::vector<Vec2> corners;
    corners.reserve(left);
    for (std::size_t i = 0; i < n; ++i) {
        if (!gone[i]) corners.push_back(polygon[i]);
    }
    return corners;
}

Scores score_level(const model::Level& plan, const model::Level& gt, const EvalOptions& options,
                   const LevelHoles& holes) {
    Scores s;
    s.floor = score_floor(plan, gt, holes);
    const std::size_t np = plan.rooms.size();
    const std::size_t ng = gt.rooms.size();
    s.rooms.predicted = static_cast<int>(np);
    s.rooms.ground_truth = static_cast<int>(ng);
    std::vector<const std::vector<Vec2>*> plan_polygons, gt_polygons;
    for (const auto& r : plan.rooms) plan_polygons.push_back(&r.polygon);
    for (const auto& r : gt.rooms) gt_polygons.push_back(&r.polygon);
    std::vector<double> gt_area(ng);
    for (std::size_t j = 0; j < ng; ++j) gt_area[j] = polygon_region_area(gt.rooms[j].polygon);
    std::vector<PolygonOverlap> overlaps;
    const auto matches = match_polygons(plan_polygons, gt_polygons, nullptr, nullptr, &overlaps);
    count_merges_and_splits(overlaps, np, gt_area, &s.floor);
    for (const auto& match : matches) {
        if (match.iou < options.room_iou_threshold) continue;
        const auto& p = plan.rooms[static_cast<std::size_t>(match.a)];
        const auto& g = gt.rooms[static_cast<std::size_t>(match.b)];
        RoomMatch m;
        m.plan_id = p.id;
        m.gt_id = g.id;
        m.iou = match.iou;
        m.width_error = relative_error(p.width_m, g.width_m);
        m.length_error = relative_error(p.length_m, g.length_m);
        m.area_error = relative_error(std::abs(p.area_m2), std::abs(g.area_m2));
        if (p.ceiling_height_m > 0 && g.ceiling_height_m > 0) {
            m.ceiling_error_m = std::abs(p.ceiling_height_m - g.ceiling_height_m);
            s.ceiling_error_m.add(m.ceiling_error_m);
        }
        ++s.rooms.tp;
        s.iou_sum += m.iou;
        s.width_error.add(m.width_error);
        s.length_error.add(m.length_error);
        s.area_error.add(m.area_error);
        s.room_matches.push_back(m);
    }

    std::vector<Vec2> plan_corners, gt_corners;
    for (const auto& r : plan.rooms) {
        for (const auto& c : room_corners(r.polygon, options.collinear_tolerance_m)) {
            plan_corners.push_back(c);
        }
    }
    for (const auto& r : gt.rooms) {
        for (const auto& c : room_corners(r.polygon, options.collinear_tolerance_m)) {
            gt_corners.push_back(c);
        }
    }
    s.corners = score_points(plan_corners, gt_corners, options.corner_tolerances_m);

    std::vector<Vec2> plan_ends, gt_ends;
    for (const auto& w : plan.walls) {
        plan_ends.push_back(w.start);
        plan_ends.push_back(w.end);
    }
    for (const auto& w : gt.walls) {
        gt_ends.push_back(w.start);
        gt_ends.push_back(w.end);
    }
    s.wall_endpoints = score_points(plan_ends, gt_ends, options.wall_endpoint_tolerances_m);
    s.plan_walls = static_cast<int>(plan.walls.size());
    s.gt_walls = static_cast<int>(gt.walls.size());
    s.spurious_short_walls = spurious_short_walls(plan, gt, options.short_wall_m);

    const double tol = options.opening_center_tolerance_m;
    s.doors = score_openings(plan, gt, model::OpeningType::kDoor, tol);
    s.windows = score_openings(plan, gt, model::OpeningType::kWindow, tol);
    s.other_openings = score_openings(plan, gt, model::OpeningType::kOpening, tol);
    return s;
}

namespace {

Rigid2 fitted(const model::FloorPlan& plan, const model::FloorPlan& gt, double* score) {
    // Before the fit only relative floor heights are comparable.
    const auto pairs = match_levels(plan, gt, lowest_floor(plan), lowest_floor(gt));
    std::vector<LevelPair> level_pairs;
    level_pairs.reserve(pairs.size());
    for (const auto& [i, j] : pairs) level_pairs.push_back({&plan.levels[i], &gt.levels[j]});
    return fit_gt_from_plan(level_pairs, score);
}

PlacementCheck check_placement(const model::FloorPlan& plan, const model::FloorPlan& gt,
                               const EvalResult& by_frames) {
    constexpr double kGain = 0.5;      // summed IoU: half a room
    constexpr double kOffset = 0.25;   // m
    constexpr double kRotation = 3.0;  // degrees
    PlacementCheck c;
    Vec2 centre = Vec2::Zero();
    int n = 0;
    for (const auto& level : plan.levels) {
        for (const auto& room : level.rooms) {
            for (const auto& p : room.polygon) centre += p, ++n;
        }
    }
    if (n == 0) return c;
    centre /= n;
    double score = 0;
    const Rigid2 fit = fitted(plan, gt, &score);
    c.known = true;
    c.fit_gain = score - by_frames.overall.iou_sum;
    c.offset_m = (fit.apply(centre) - by_frames.gt_from_plan.apply(centre)).norm();
    c.rotation_deg =
        std::abs(std::remainder(fit.angle_rad - by_frames.gt_from_plan.angle_rad, 2 * kPi)) *
        180.0 / kPi;
    c.misplaced = c.fit_gain >= kGain && (c.offset_m > kOffset || c.rotation_deg > kRotation);
    return c;
}

}  // namespace

EvalResult evaluate(const model::FloorPlan& plan, const model::FloorPlan& gt,
                    const EvalOptions& options) {
    options.validate();
    check_sizes(plan, "plan", options);
    check_sizes(gt, "ground truth", options);
    EvalResult result;
    result.plan_levels = static_cast<int>(plan.levels.size());
    result.gt_levels = static_cast<int>(gt.levels.size());

    AlignMode mode = options.align;
    const bool same_input = frames_refer_to_same_input(plan, gt);
    if (mode == AlignMode::kAuto) mode = same_input ? AlignMode::kFrames : AlignMode::kFit;
    if (options.align == AlignMode::kFrames && !same_input) {
        result.warnings.push_back(
            "--align frames: the two files do not name the same input; composing their frames "
            "anyway");
    }
    result.alignment = mode;
    if (mode == AlignMode::kFrames) {
        result.gt_from_plan = gt_from_plan_by_frames(plan, gt, &result.warnings);
    } else if (mode == AlignMode::kFit) {
        result.gt_from_plan = fitted(plan, gt, &result.fit_score);
    }
    for (const auto& w : result.warnings) log::warn("eval: " + w);
    log::verbose(log::str("eval: alignment ", align_mode_name(mode), ", rotation ",
                          result.gt_from_plan.angle_rad * 180.0 / kPi, " degrees, translation (",
                          result.gt_from_plan.translation.x(), ", ",
                          result.gt_from_plan.translation.y(), ")"));

    result.up = check_up(plan, gt);
    const auto holes = gt_level_holes(gt);
    const model::FloorPlan plan_in_gt = transformed(plan, result.gt_from_plan);
    const auto pairs = match_levels(plan_in_gt, gt, 0.0, 0.0);
    result.matched_levels = static_cast<int>(pairs.size());
    std::vector<char> plan_used(plan.levels.size(), 0), gt_used(gt.levels.size(), 0);
    const model::Level empty;
    for (const auto& [i, j] : pairs) {
        plan_used[i] = gt_used[j] = 1;
        LevelResult level;
        level.plan_level = plan_in_gt.levels[i].name;
        level.gt_level = gt.levels[j].name;
        level.scores = score_level(plan_in_gt.levels[i], gt.levels[j], options, holes[j]);
        result.levels.push_back(std::move(level));
    }
    for (std::size_t i = 0; i < plan.levels.size(); ++i) {
        if (plan_used[i]) continue;
        LevelResult level;
        level.plan_level = plan_in_gt.levels[i].name;
        level.scores = score_level(plan_in_gt.levels[i], empty, options);
        result.levels.push_back(std::move(level));
    }
    for (std::size_t j = 0; j < gt.levels.size(); ++j) {
        if (gt_used[j]) continue;
        LevelResult level;
        level.gt_level = gt.levels[j].name;
        level.scores = score_level(empty, gt.levels[j], options, holes[j]);
        result.levels.push_back(std::move(level));
    }
    if (result.levels.empty()) result.overall = score_level(empty, empty, options);
    for (const auto& level : result.levels) result.overall.add(level.scores);
    if (mode == AlignMode::kFrames) result.placement = check_placement(plan, gt, result);
    return result;
}

json to_json(const EvalResult& r) {
    json warnings = json::array();
    for (const auto& w : r.warnings) warnings.push_back(w);
    json alignment = {
        {"method", align_mode_name(r.alignment)},
        {"rotation_deg", r.gt_from_plan.angle_rad * 180.0 / kPi},
        {"translation_m", {r.gt_from_plan.translation.x(), r.gt_from_plan.translation.y()}},
        {"z_offset_m", r.gt_from_plan.z_offset},
        {"warnings", warnings}};
    if (r.alignment == AlignMode::kFit) alignment["fit_summed_iou"] = r.fit_score;
    json levels = json::array();
    for (const auto& level : r.levels) {
        json j = scores_json(level.scores);
        j["plan_level"] = level.plan_level.empty() ? json(nullptr) : json(level.plan_level);
        j["gt_level"] = level.gt_level.empty() ? json(nullptr) : json(level.gt_level);
        levels.push_back(j);
    }
    return {{"schema", "floorscan.eval/1"},
            {"alignment", alignment},
            {"level_count",
             {{"plan", r.plan_levels},
              {"ground_truth", r.gt_levels},
              {"matched", r.matched_levels},
              {"missed", r.gt_levels - r.matched_levels},
              {"extra", r.plan_levels - r.matched_levels}}},
            {"up_direction", up_json(r.up)},
            {"placement", placement_json(r.placement)},
            {"overall", scores_json(r.overall)},
            {"levels", levels}};
}

}  // namespace floorscan::eval
