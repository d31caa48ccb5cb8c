#include "floorscan/eval/alignment.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "floorscan/core/error.h"
#include "floorscan/core/log.h"
#include "floorscan/eval/hungarian.h"
#include "floorscan/eval/point_index.h"
#include "floorscan/eval/polygon_overlap.h"

namespace floorscan::eval {

using model::Vec2;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kQuarter = kPi / 2;
// Kabsch on a handful of room centroids is less precise than the wall directions; it overrides the
// direction estimate only when they disagree by more than this (then the directions were wrong).
constexpr double kDirectionTrust = 5.0 * kPi / 180.0;
constexpr int kFitIterations = 20;
constexpr double kMinGate = 0.75;           // m, final centroid gate of the room matching
constexpr std::size_t kFitCandidates = 32;  // GT centroids each plan centroid may match
// Dijkstra steps of one augmenting path in the fit's matching: plenty for any plan's rooms; a
// wrong turn of a large regular grid makes every pair ambiguous, and its rough count is enough.
constexpr std::size_t kFitSteps = 256;

Eigen::Matrix2d rotation(double angle) {
    Eigen::Matrix2d r;
    r << std::cos(angle), -std::sin(angle), std::sin(angle), std::cos(angle);
    return r;
}

double wrap_angle(double angle) { return std::remainder(angle, 2 * kPi); }

double wrap_quarter(double angle) {
    double a = std::fmod(angle, kQuarter);
    return a < 0 ? a + kQuarter : a;
}

std::string file_name(const std::string& path) {
    const auto slash = path.find_last_of("/\\");
    return slash == std::string::npos ? path : path.substr(slash + 1);
}

struct Segment {
    Vec2 a;
    Vec2 b;
};

void collect_segments(const model::Level& level, std::vector<Segment>* out) {
    for (const auto& room : level.rooms) {
        for (std::size_t i = 0, n = room.polygon.size(); i < n; ++i) {
            out->push_back({room.polygon[i], room.polygon[(i + 1) % n]});
        }
    }
    for (const auto& wall : level.walls) out->push_back({wall.start, wall.end});
}

double dominant_direction_of(const std::vector<Segment>& segments) {
    constexpr int kBins = 360;  // 0.25 degree over a quarter turn
    constexpr int kSmooth = 4;
    std::vector<double> histogram(kBins, 0.0);
    std::vector<std::pair<double, double>> angles;  // (angle mod 90, length)
    for (const auto& s : segments) {
        const Vec2 d = s.b - s.a;
        const double length = d.norm();
        if (length < 1e-9) continue;
        const double angle = wrap_quarter(std::atan2(d.y(), d.x()));
        angles.emplace_back(angle, length);
        histogram[std::min(kBins - 1, static_cast<int>(angle / kQuarter * kBins))] += length;
    }
    if (angles.empty()) return 0.0;
    int best = 0;
    double best_weight = -1;
    for (int i = 0; i < kBins; ++i) {
        double weight = 0;
        for (int k = -kSmooth; k <= kSmooth; ++k) {
            weight += (kSmooth + 1 - std::abs(k)) * histogram[(i + k + kBins) % kBins];
        }
        if (weight > best_weight) {
            best_weight = weight;
            best = i;
        }
    }
    const double mode = (best + 0.5) * kQuarter / kBins;
    const double window = 2.0 * kPi / 180.0;
    double sum = 0, total = 0;
    for (const auto& [angle, length] : angles) {
        const double offset = std::remainder(angle - mode, kQuarter);
        if (std::abs(offset) > window) continue;
        sum += offset * length;
        total += length;
    }
    return wrap_quarter(mode + (total > 0 ? sum / total : 0.0));
}

struct FitRoom {
    const model::Room* room;
    int level;
    Vec2 centroid;
    double area;
};

Vec2 area_centroid(const std::vector<Vec2>& polygon) {
    double twice = 0;
    Vec2 sum = Vec2::Zero();
    for (std::size_t i = 0, n = polygon.size(); i < n; ++i) {
        const Vec2& p = polygon[i];
        const Vec2& q = polygon[(i + 1) % n];
        const double c = p.x() * q.y() - q.x() * p.y();
        twice += c;
        sum += c * (p + q);
    }
    if (std::abs(twice) < 1e-12) {
        Vec2 mean = Vec2::Zero();
        for (const auto& p : polygon) mean += p;
        return polygon.empty() ? mean : Vec2(mean / static_cast<double>(polygon.size()));
    }
    return sum / (3.0 * twice);
}

std::vector<FitRoom> fit_rooms(const std::vector<LevelPair>& levels, bool gt) {
    std::vector<FitRoom> rooms;
    for (int l = 0; l < static_cast<int>(levels.size()); ++l) {
        for (const auto& room : (gt ? levels[l].gt : levels[l].plan)->rooms) {
            rooms.push_back({&room, l, area_centroid(room.polygon),
                             std::abs(model::polygon_area(room.polygon))});
        }
    }
    return rooms;
}

std::vector<Vec2> moved(const std::vector<Vec2>& polygon, const Rigid2& t) {
    std::vector<Vec2> out;
    out.reserve(polygon.size());
    for (const auto& p : polygon) out.push_back(t.apply(p));
    return out;
}

// Summed IoU of the rooms matched one-to-one at IoU >= 0.5 under transform t.
double iou_score(const std::vector<FitRoom>& plan, const std::vector<FitRoom>& gt,
                 const Rigid2& t) {
    std::vector<std::vector<Vec2>> moved_plan;
    moved_plan.reserve(plan.size());
    std::vector<const std::vector<Vec2>*> a, b;
    std::vector<int> level_a, level_b;
    for (const auto& r : plan) {
        moved_plan.push_back(moved(r.room->polygon, t));
        level_a.push_back(r.level);
    }
    for (const auto& p : moved_plan) a.push_back(&p);
    for (const auto& r : gt) {
        b.push_back(&r.room->polygon);
        level_b.push_back(r.level);
    }
    double score = 0;
    for (const auto& m : match_polygons(a, b, &level_a, &level_b)) {
        if (m.iou >= 0.5) score += m.iou;
    }
    return score;
}

// Doors and windows break the symmetry of rectangular rooms (a half turn keeps their IoU): each
// opening matched by type within this distance adds kOpeningBonus to a turn's score.
constexpr double kOpeningMatch = 0.3;
constexpr double kOpeningBonus = 0.05;

int matched_openings(const std::vector<LevelPair>& levels, const Rigid2& t) {
    int count = 0;
    for (const auto& pair : levels) {
        std::vector<Vec2> p, g;
        std::vector<int> type_p, type_g;
        for (const auto& o : pair.plan->openings) {
            p.push_back(t.apply(o.center));
            type_p.push_back(static_cast<int>(o.type));
        }
        for (const auto& o : pair.gt->openings) {
            g.push_back(o.center);
            type_g.push_back(static_cast<int>(o.type));
        }
        count +=
            static_cast<int>(match_points_within(p, g, kOpeningMatch, &type_p, &type_g).size());
    }
    return count;
}

std::vector<Vec2> feature_points(const model::Level& level) {
    std::vector<Vec2> points;
    for (const auto& room : level.rooms) {
        points.insert(points.end(), room.polygon.begin(), room.polygon.end());
    }
    for (const auto& wall : level.walls) {
        points.push_back(wall.start);
        points.push_back(wall.end);
    }
    return points;
}

double median(std::vector<double> values) {
    const auto mid = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
    std::nth_element(values.begin(), mid, values.end());
    if (values.size() % 2) return *mid;
    return 0.5 * (*mid + *std::max_element(values.begin(), mid));
}

// Room centroids move with every misplaced wall of a room. The end of the fit therefore shifts the
// plan by the median displacement from each GT corner and wall end to its nearest plan feature
// (within a gate shrinking from 0.3 to 0.1 m), so that the features that agree decide the offset;
// the shift is kept only if more GT features then have a plan feature within 5 cm.
Rigid2 refine_translation(const std::vector<LevelPair>& levels, const Rigid2& t) {
    constexpr double kGates[] = {0.3, 0.25, 0.2, 0.15, 0.1, 0.1, 0.1};
    constexpr double kClose = 0.05;
    std::vector<std::vector<Vec2>> plan_points, gt_points;
    for (const auto& pair : levels) {
        plan_points.push_back(feature_points(*pair.plan));
        gt_points.push_back(feature_points(*pair.gt));
    }
    auto nearest_offsets = [&](const Rigid2& r, double gate, std::vector<double>* dx,
                               std::vector<double>* dy) {
        int close = 0;
        for (std::size_t l = 0; l < levels.size(); ++l) {
            std::vector<Vec2> moved_plan;
            for (const auto& p : plan_points[l]) moved_plan.push_back(r.apply(p));
            const double reach = std::max(gate, kClose);
            const PointIndex index(moved_plan);
            for (const auto& g : gt_points[l]) {
                const auto nearest = index.within(g, reach, 1);
                if (nearest.empty()) continue;
                const double best = nearest.front().second;
                const Vec2 offset = g - moved_plan[static_cast<std::size_t>(nearest.front().first)];
                if (best <= kClose) ++close;
                if (dx && best <= gate) {
                    dx->push_back(offset.x());
                    dy->push_back(offset.y());
                }
            }
        }
        return close;
    };
    const int close_before = nearest_offsets(t, 0, nullptr, nullptr);
    Rigid2 refined = t;
    for (double gate : kGates) {
        std::vector<double> dx, dy;
        nearest_offsets(refined, gate, &dx, &dy);
        if (dx.empty()) break;
        refined.translation += Vec2(median(dx), median(dy));
    }
    return nearest_offsets(refined, 0, nullptr, nullptr) > close_before ? refined : t;
}

}  // namespace

Vec2 Rigid2::apply(const Vec2& point) const { return rotation(angle_rad) * point + translation; }

const char* align_mode_name(AlignMode mode) {
    switch (mode) {
        case AlignMode::kAuto:
            return "auto";
        case AlignMode::kFrames:
            return "frames";
        case AlignMode::kFit:
            return "fit";
        case AlignMode::kNone:
            return "none";
    }
    return "auto";
}

AlignMode align_mode_from_name(const std::string& name) {
    for (AlignMode mode :
         {AlignMode::kAuto, AlignMode::kFrames, AlignMode::kFit, AlignMode::kNone}) {
        if (name == align_mode_name(mode)) return mode;
    }
    throw UsageError("eval", "", "--align",
                     "unknown alignment \"" + name + "\" (expected auto, frames, fit or none)");
}

bool frames_refer_to_same_input(const model::FloorPlan& plan, const model::FloorPlan& gt) {
    const auto& a = plan.input;
    const auto& b = gt.input;
    if (!a.is_object() || !b.is_object() || a.empty() || b.empty()) return false;
    auto text = [](const nlohmann::json& j, const char* key) {
        return j.contains(key) && j.at(key).is_string() ? j.at(key).get<std::string>()
                                                        : std::string();
    };
    // plan.json records the path it read, gt.json the file name simulate wrote.
    auto name = [&](const nlohmann::json& j) {
        const std::string path = text(j, "path");
        return path.empty() ? text(j, "file") : path;
    };
    const std::string path_a = name(a);
    const std::string path_b = name(b);
    if (!path_a.empty() && !path_b.empty()) return file_name(path_a) == file_name(path_b);
    const bool counts = a.contains("points") && a.at("points").is_number_integer() &&
                        b.contains("points") && b.at("points").is_number_integer();
    return counts && a.at("points").get<long long>() == b.at("points").get<long long>();
}

Rigid2 gt_from_plan_by_frames(const model::FloorPlan& plan, const model::FloorPlan& gt,
                              std::vector<std::string>* warnings) {
    // point_in_plan = Rp (sp (p - op)) + tp and point_in_gt = Rg (sg (p - og)) + tg, so with
    // sp = sg point_in_gt = Rg Rp^T (point_in_plan - tp) + tg + Rg sg (op - og).
    const model::Mat3 gt_from_plan = gt.frame.rotation * plan.frame.rotation.transpose();
    const Eigen::Vector3d up_in_gt = gt_from_plan * Eigen::Vector3d::UnitZ();
    const double tilt = std::acos(std::clamp(up_in_gt.z() / up_in_gt.norm(), -1.0, 1.0));
    if (tilt > kPi / 180.0) {
        warnings->push_back(log::str("the frames disagree about up by ", tilt * 180.0 / kPi,
                                     " degrees; only the rotation about z is used"));
    }
    const double sp = plan.frame.scale_to_m;
    const double sg = gt.frame.scale_to_m;
    if (std::abs(sp - sg) > 1e-9 * std::max(std::abs(sp), std::abs(sg))) {
        warnings->push_back(log::str("the frames use different scales (", sp, " and ", sg,
                                     "); the plan is not rescaled"));
    }
    Rigid2 t;
    // The rotation about z closest (least squares) to the horizontal block.
    t.angle_rad = std::atan2(gt_from_plan(1, 0) - gt_from_plan(0, 1),
                             gt_from_plan(0, 0) + gt_from_plan(1, 1));
    // The large offsets of a georeferenced scan (op in the plan, folded into tg by a GT that
    // keeps file coordinates) cancel here, in double: centimetre scores stay exact at 1e7 m.
    const Eigen::Vector3d offset =
        gt.frame.translation - gt_from_plan * plan.frame.translation +
        gt.frame.rotation * (sg * (plan.frame.origin_in_input - gt.frame.origin_in_input));
    t.translation = offset.head<2>();
    t.z_offset = offset.z();
    return t;
}

double dominant_direction(const model::Level& level) {
    std::vector<Segment> segments;
    collect_segments(level, &segments);
    return dominant_direction_of(segments);
}

namespace {

Vec2 area_weighted_centroid(const std::vector<FitRoom>& rooms) {
    Vec2 sum = Vec2::Zero();
    double total = 0;
    for (const auto& r : rooms) {
        sum += r.area * r.centroid;
        total += r.area;
    }
    return total > 0 ? Vec2(sum / total) : rooms.front().centroid;
}

// The rooms of both sides, their centroids and levels as the matcher takes them.
struct FitSides {
    std::vector<FitRoom> plan, gt;
    std::vector<Vec2> gt_centroids;
    std::vector<int> plan_levels, gt_levels;
};

// One least-squares step over matched room centroids (weighted by the smaller area): the
// rotation stays at the walls' dominant direction while the fit agrees with it within
// kDirectionTrust, so that a few matched rooms cannot turn a plan off its walls.
Rigid2 centroid_step(const FitSides& sides, const std::vector<std::pair<int, int>>& pairs,
                     const Rigid2& t, double direction_angle) {
    auto weight = [&](int i, int j) {
        return std::max(1e-6, std::min(sides.plan[i].area, sides.gt[j].area));
    };
    Vec2 cp = Vec2::Zero(), cg = Vec2::Zero();
    double total = 0;
    for (const auto& [i, j] : pairs) {
        cp += weight(i, j) * sides.plan[i].centroid;
        cg += weight(i, j) * sides.gt[j].centroid;
        total += weight(i, j);
    }
    cp /= total;
    cg /= total;
    double angle = t.angle_rad;
    if (pairs.size() >= 2) {
        double s = 0, c = 0;
        for (const auto& [i, j] : pairs) {
            const Vec2 p = sides.plan[i].centroid - cp;
            const Vec2 g = sides.gt[j].centroid - cg;
            s += weight(i, j) * (p.x() * g.y() - p.y() * g.x());
            c += weight(i, j) * (p.x() * g.x() + p.y() * g.y());
        }
        const double kabsch = std::atan2(s, c);
        if (std::hypot(s, c) > 1e-6) {
            angle = std::abs(wrap_angle(kabsch - direction_angle)) <= kDirectionTrust
                        ? direction_angle
                        : kabsch;
        }
    }
    Rigid2 next = t;
    next.angle_rad = angle;
    next.translation = cg - rotation(angle) * cp;
    return next;
}

// Iterative closest rooms from a start transform, the match gate halving to kMinGate.
Rigid2 fit_from(const FitSides& sides, Rigid2 t, double gate) {
    const double direction_angle = t.angle_rad;
    for (int iteration = 0; iteration < kFitIterations; ++iteration) {
        std::vector<Vec2> plan_centroids;
        for (const auto& r : sides.plan) plan_centroids.push_back(t.apply(r.centroid));
        // The nearest few are enough while the gate is wide; it shrinks to 0.75 m.
        const auto pairs =
            match_points_within(plan_centroids, sides.gt_centroids, gate, &sides.plan_levels,
                                &sides.gt_levels, kFitCandidates, kFitSteps);
        gate = std::max(kMinGate, 0.5 * gate);
        if (pairs.empty()) continue;
        Rigid2 next = centroid_step(sides, pairs, t, direction_angle);
        const bool converged = std::abs(wrap_angle(next.angle_rad - t.angle_rad)) < 1e-12 &&
                               (next.translation - t.translation).norm() < 1e-12;
        t = next;
        if (converged && gate <= kMinGate) break;
    }
    return t;
}

}  // namespace

Rigid2 fit_gt_from_plan(const std::vector<LevelPair>& levels, double* score) {
    FitSides sides;
    sides.plan = fit_rooms(levels, false);
    sides.gt = fit_rooms(levels, true);
    double plan_floor = std::numeric_limits<double>::infinity();
    double gt_floor = plan_floor;
    std::vector<Segment> plan_segments, gt_segments;
    for (const auto& pair : levels) {
        collect_segments(*pair.plan, &plan_segments);
        collect_segments(*pair.gt, &gt_segments);
        plan_floor = std::min(plan_floor, pair.plan->floor_z);
        gt_floor = std::min(gt_floor, pair.gt->floor_z);
    }
    Rigid2 best;
    best.z_offset = levels.empty() ? 0.0 : gt_floor - plan_floor;
    if (sides.plan.empty() || sides.gt.empty()) {
        if (score) *score = 0;
        return best;
    }
    const Vec2 plan_centre = area_weighted_centroid(sides.plan);
    const Vec2 gt_centre = area_weighted_centroid(sides.gt);
    double extent = 0;
    for (const auto& r : sides.gt) extent = std::max(extent, (r.centroid - gt_centre).norm());
    for (const auto& r : sides.gt) {
        sides.gt_centroids.push_back(r.centroid);
        sides.gt_levels.push_back(r.level);
    }
    for (const auto& r : sides.plan) sides.plan_levels.push_back(r.level);
    const double base_angle =
        dominant_direction_of(gt_segments) - dominant_direction_of(plan_segments);

    // The walls fix the rotation up to quarter turns: try each, keep the best overlap.
    double best_score = -1;
    for (int turn = 0; turn < 4; ++turn) {
        Rigid2 t = best;
        t.angle_rad = wrap_angle(base_angle + turn * kQuarter);
        t.translation = gt_centre - rotation(t.angle_rad) * plan_centre;
        t = fit_from(sides, t, 2.0 * extent + 2.0);
        const double s =
            iou_score(sides.plan, sides.gt, t) + kOpeningBonus * matched_openings(levels, t);
        log::verbose(log::str("eval: fit turn ", turn, ": ", t.angle_rad * 180 / kPi,
                              " degrees, summed IoU ", s));
        if (s > best_score + 1e-9) {
            best_score = s;
            best = t;
        }
    }
    best = refine_translation(levels, best);
    if (score) *score = iou_score(sides.plan, sides.gt, best);
    return best;
}

model::FloorPlan transformed(const model::FloorPlan& plan, const Rigid2& gt_from_plan) {
    model::FloorPlan out = plan;
    for (auto& level : out.levels) {
        level.floor_z += gt_from_plan.z_offset;
        level.ceiling_z += gt_from_plan.z_offset;
        for (auto& room : level.rooms) {
            room.polygon = moved(room.polygon, gt_from_plan);
            model::finish_room_geometry(room);
        }
        for (auto& wall : level.walls) {
            wall.start = gt_from_plan.apply(wall.start);
            wall.end = gt_from_plan.apply(wall.end);
        }
        for (auto& opening : level.openings) opening.center = gt_from_plan.apply(opening.center);
    }
    return out;
}

}  // namespace floorscan::eval
