#include "floorscan/eval/evaluate.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "floorscan/core/error.h"

namespace floorscan::eval {
namespace {

using model::Vec2;

constexpr double kPi = 3.14159265358979323846;

model::Room make_room(const std::string& id, std::vector<Vec2> polygon, double ceiling = 2.5) {
    model::Room room;
    room.id = id;
    room.name = id;
    room.polygon = std::move(polygon);
    room.ceiling_height_m = ceiling;
    model::finish_room_geometry(room);
    return room;
}

std::vector<Vec2> rect(double x0, double y0, double x1, double y1) {
    return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
}

void add_wall(model::Level& level, Vec2 a, Vec2 b) {
    model::Wall w;
    w.id = "w" + std::to_string(level.walls.size());
    w.start = a;
    w.end = b;
    w.thickness_m = 0.1;
    level.walls.push_back(w);
}

void add_opening(model::Level& level, model::OpeningType type, Vec2 center, double width) {
    model::Opening o;
    o.id = "o" + std::to_string(level.openings.size());
    o.type = type;
    o.center = center;
    o.width_m = width;
    level.openings.push_back(o);
}

// Two rooms side by side (4 x 3 and 3 x 3, a 0.1 m wall between), their walls, a door between
// them and a window.
model::FloorPlan two_rooms() {
    model::FloorPlan plan;
    model::Level level;
    level.name = "ground";
    level.ceiling_z = 2.5;
    level.rooms.push_back(make_room("a", rect(0, 0, 4, 3)));
    level.rooms.push_back(make_room("b", rect(4.1, 0, 7.1, 3), 2.6));
    add_wall(level, {-0.05, -0.05}, {7.15, -0.05});
    add_wall(level, {7.15, -0.05}, {7.15, 3.05});
    add_wall(level, {7.15, 3.05}, {-0.05, 3.05});
    add_wall(level, {-0.05, 3.05}, {-0.05, -0.05});
    add_wall(level, {4.05, -0.05}, {4.05, 3.05});
    add_opening(level, model::OpeningType::kDoor, {4.05, 1.5}, 0.9);
    add_opening(level, model::OpeningType::kWindow, {2.0, -0.05}, 1.2);
    plan.levels.push_back(level);
    return plan;
}

model::FloorPlan moved(const model::FloorPlan& plan, double angle, Vec2 offset) {
    Rigid2 t;
    t.angle_rad = angle;
    t.translation = offset;
    return transformed(plan, t);
}

EvalOptions no_alignment() {
    EvalOptions o;
    o.align = AlignMode::kNone;
    return o;
}

const Prf& at(const std::vector<ToleranceScore>& scores, double tolerance) {
    for (const auto& s : scores) {
        if (std::abs(s.tolerance_m - tolerance) < 1e-9) return s.prf;
    }
    ADD_FAILURE() << "no tolerance " << tolerance;
    return scores.front().prf;
}

TEST(Evaluate, PerfectMatch) {
    const auto gt = two_rooms();
    const auto r = evaluate(gt, gt, no_alignment());
    const Scores& s = r.overall;
    EXPECT_EQ(r.matched_levels, 1);
    EXPECT_DOUBLE_EQ(s.rooms.precision(), 1.0);
    EXPECT_DOUBLE_EQ(s.rooms.recall(), 1.0);
    EXPECT_DOUBLE_EQ(s.rooms.f1(), 1.0);
    EXPECT_NEAR(s.iou_sum / s.rooms.tp, 1.0, 1e-12);
    EXPECT_NEAR(s.width_error.max, 0.0, 1e-12);
    EXPECT_NEAR(s.length_error.max, 0.0, 1e-12);
    EXPECT_NEAR(s.area_error.max, 0.0, 1e-12);
    EXPECT_NEAR(s.ceiling_error_m.max, 0.0, 1e-12);
    EXPECT_EQ(s.ceiling_error_m.count, 2);
    for (const auto& c : s.corners) EXPECT_DOUBLE_EQ(c.prf.f1(), 1.0) << c.tolerance_m;
    for (const auto& w : s.wall_endpoints) EXPECT_DOUBLE_EQ(w.prf.f1(), 1.0) << w.tolerance_m;
    EXPECT_EQ(at(s.corners, 0.05).tp, 8);
    EXPECT_EQ(at(s.wall_endpoints, 0.05).tp, 10);
    EXPECT_DOUBLE_EQ(s.doors.prf.recall(), 1.0);
    EXPECT_DOUBLE_EQ(s.windows.prf.precision(), 1.0);
    EXPECT_NEAR(s.doors.width_error_m.max, 0.0, 1e-12);
    EXPECT_EQ(s.spurious_short_walls, 0);
}

TEST(Evaluate, ShiftedByThreeCentimetres) {
    const auto gt = two_rooms();
    const auto plan = moved(gt, 0.0, {0.03, 0.0});
    const Scores s = evaluate(plan, gt, no_alignment()).overall;
    EXPECT_DOUBLE_EQ(s.rooms.f1(), 1.0);
    EXPECT_DOUBLE_EQ(at(s.corners, 0.05).f1(), 1.0);
    EXPECT_DOUBLE_EQ(at(s.wall_endpoints, 0.05).f1(), 1.0);
    EXPECT_NEAR(s.width_error.max, 0.0, 1e-9);
    EXPECT_NEAR(s.length_error.max, 0.0, 1e-9);
    // Room a: the overlap is 3.97 x 3 of 4 x 3 each, IoU = 11.91 / 12.09.
    EXPECT_NEAR(s.room_matches[0].iou, 11.91 / 12.09, 1e-9);
}

TEST(Evaluate, ShiftedByTwelveCentimetres) {
    const auto gt = two_rooms();
    // Along y: along x, room a's corners would land 2 cm from room b's across the 0.1 m wall.
    const auto plan = moved(gt, 0.0, {0.0, 0.12});
    const Scores s = evaluate(plan, gt, no_alignment()).overall;
    EXPECT_DOUBLE_EQ(s.rooms.f1(), 1.0);
    EXPECT_DOUBLE_EQ(at(s.corners, 0.05).f1(), 0.0);
    EXPECT_DOUBLE_EQ(at(s.corners, 0.10).f1(), 0.0);
    EXPECT_DOUBLE_EQ(at(s.corners, 0.20).f1(), 1.0);
    EXPECT_DOUBLE_EQ(at(s.wall_endpoints, 0.10).f1(), 0.0);
    // The door and the window moved 0.12 m, inside the 0.3 m centre tolerance.
    EXPECT_DOUBLE_EQ(s.doors.prf.recall(), 1.0);
    EXPECT_DOUBLE_EQ(s.windows.prf.recall(), 1.0);
}

TEST(Evaluate, MissingRoomLowersRecall) {
    const auto gt = two_rooms();
    auto plan = gt;
    plan.levels[0].rooms.pop_back();
    const Scores s = evaluate(plan, gt, no_alignment()).overall;
    EXPECT_EQ(s.rooms.tp, 1);
    EXPECT_DOUBLE_EQ(s.rooms.precision(), 1.0);
    EXPECT_DOUBLE_EQ(s.rooms.recall(), 0.5);
    EXPECT_NEAR(s.rooms.f1(), 2.0 / 3.0, 1e-12);
    EXPECT_DOUBLE_EQ(at(s.corners, 0.05).recall(), 0.5);
    EXPECT_DOUBLE_EQ(at(s.corners, 0.05).precision(), 1.0);
}

TEST(Evaluate, ExtraRoomLowersPrecision) {
    const auto gt = two_rooms();
    auto plan = gt;
    plan.levels[0].rooms.push_back(make_room("extra", rect(0, 4, 2, 6)));
    // A wall stub of 0.2 m with nothing in GT is spurious.
    add_wall(plan.levels[0], {1, 5}, {1.2, 5});
    const Scores s = evaluate(plan, gt, no_alignment()).overall;
    EXPECT_EQ(s.rooms.tp, 2);
    EXPECT_NEAR(s.rooms.precision(), 2.0 / 3.0, 1e-12);
    EXPECT_DOUBLE_EQ(s.rooms.recall(), 1.0);
    EXPECT_EQ(s.spurious_short_walls, 1);
    EXPECT_NEAR(at(s.wall_endpoints, 0.05).precision(), 10.0 / 12.0, 1e-12);
}

TEST(Evaluate, RoomBelowIouThresholdIsNotMatched) {
    auto gt = two_rooms();
    auto plan = gt;
    // Half of room a: IoU 0.5 - epsilon is not a match.
    plan.levels[0].rooms[0] = make_room("a", rect(0, 0, 1.99, 3));
    const Scores s = evaluate(plan, gt, no_alignment()).overall;
    EXPECT_EQ(s.rooms.tp, 1);
}

TEST(Evaluate, SizeErrorsOfMatchedRooms) {
    const auto gt = two_rooms();
    auto plan = gt;
    plan.levels[0].rooms[0] = make_room("a", rect(0, 0, 4.04, 3), 2.55);  // length +1 %
    const Scores s = evaluate(plan, gt, no_alignment()).overall;
    ASSERT_EQ(s.rooms.tp, 2);
    EXPECT_NEAR(s.length_error.max, 0.01, 1e-9);
    EXPECT_NEAR(s.length_error.mean(), 0.005, 1e-9);
    EXPECT_NEAR(s.width_error.max, 0.0, 1e-9);
    EXPECT_NEAR(s.area_error.max, 0.01, 1e-9);
    EXPECT_NEAR(s.ceiling_error_m.max, 0.05, 1e-9);
}

TEST(Evaluate, OpeningsMatchOnlyTheirOwnType) {
    const auto gt = two_rooms();
    auto plan = gt;
    // The plan calls the window a door and finds the door 5 cm off and 10 cm too wide.
    plan.levels[0].openings[0].center += Vec2(0, 0.05);
    plan.levels[0].openings[0].width_m = 1.0;
    plan.levels[0].openings[1].type = model::OpeningType::kDoor;
    const Scores s = evaluate(plan, gt, no_alignment()).overall;
    EXPECT_EQ(s.doors.prf.predicted, 2);
    EXPECT_EQ(s.doors.prf.tp, 1);
    EXPECT_DOUBLE_EQ(s.doors.prf.precision(), 0.5);
    EXPECT_DOUBLE_EQ(s.doors.prf.recall(), 1.0);
    EXPECT_NEAR(s.doors.width_error_m.max, 0.1, 1e-9);
    EXPECT_EQ(s.windows.prf.predicted, 0);
    EXPECT_DOUBLE_EQ(s.windows.prf.recall(), 0.0);
}

TEST(Evaluate, FramesMapThePlanExactly) {
    auto gt = two_rooms();
    gt.input = {{"file", "scan.ply"}, {"sensor", "ideal"}};
    // The same input seen through a plan frame turned 30 degrees and shifted: the plan holds
    // point_in_plan = R (point_in_input) + t, GT holds the identity frame.
    const double angle = 30.0 * kPi / 180.0;
    auto plan = moved(gt, angle, {1.5, -2.0});
    plan.input = {{"path", "/data/scene/scan.ply"}, {"points", 1000}};
    plan.frame.rotation = Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    plan.frame.translation = {1.5, -2.0, 0.0};
    const auto r = evaluate(plan, gt, EvalOptions{});
    EXPECT_EQ(r.alignment, AlignMode::kFrames);
    EXPECT_NEAR(r.gt_from_plan.angle_rad, -angle, 1e-12);
    EXPECT_TRUE(r.warnings.empty());
    EXPECT_NEAR(r.overall.iou_sum, 2.0, 1e-9);
    EXPECT_DOUBLE_EQ(at(r.overall.corners, 0.05).f1(), 1.0);
    EXPECT_DOUBLE_EQ(at(r.overall.wall_endpoints, 0.05).f1(), 1.0);
}

TEST(Evaluate, FramesThatDisagreeAboutUpWarn) {
    auto gt = two_rooms();
    gt.input = {{"path", "scan.ply"}};
    auto plan = gt;
    plan.frame.rotation = Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX()).toRotationMatrix();
    const auto r = evaluate(plan, gt, EvalOptions{});
    EXPECT_EQ(r.alignment, AlignMode::kFrames);
    ASSERT_EQ(r.warnings.size(), 1u);
    EXPECT_NE(r.warnings[0].find("up"), std::string::npos);
}

TEST(Evaluate, FitRecoversRotationAndOffset) {
    const auto gt = two_rooms();
    const double angle = 37.0 * kPi / 180.0;
    const auto plan = moved(gt, angle, {5.0, -3.0});  // no input recorded: frames unusable
    const auto r = evaluate(plan, gt, EvalOptions{});
    EXPECT_EQ(r.alignment, AlignMode::kFit);
    EXPECT_NEAR(std::remainder(r.gt_from_plan.angle_rad + angle, 2 * kPi), 0.0, 1e-9);
    // gt_from_plan undoes plan = R gt + t: translation = -R^-1 t.
    const Vec2 expected =
        -(Eigen::Matrix2d() << std::cos(angle), std::sin(angle), -std::sin(angle), std::cos(angle))
             .finished() *
        Vec2(5.0, -3.0);
    EXPECT_NEAR((r.gt_from_plan.translation - expected).norm(), 0.0, 1e-9);
    EXPECT_DOUBLE_EQ(r.overall.rooms.f1(), 1.0);
    EXPECT_DOUBLE_EQ(at(r.overall.corners, 0.05).f1(), 1.0);
    EXPECT_DOUBLE_EQ(at(r.overall.wall_endpoints, 0.05).f1(), 1.0);
}

TEST(Evaluate, FitHandlesAnLShapedSingleRoomAndAMissingRoom) {
    model::FloorPlan gt;
    gt.levels.emplace_back();
    gt.levels[0].rooms.push_back(make_room("l", {{0, 0}, {5, 0}, {5, 2}, {2, 2}, {2, 4}, {0, 4}}));
    gt.levels[0].rooms.push_back(make_room("s", rect(5.1, 0, 7, 2)));
    auto plan = gt;
    plan.levels[0].rooms.pop_back();
    plan = moved(plan, 200.0 * kPi / 180.0, {-1.0, 2.0});
    const auto r = evaluate(plan, gt, EvalOptions{});
    EXPECT_EQ(r.alignment, AlignMode::kFit);
    EXPECT_EQ(r.overall.rooms.tp, 1);
    EXPECT_NEAR(r.overall.iou_sum, 1.0, 1e-9);
    EXPECT_DOUBLE_EQ(r.overall.rooms.recall(), 0.5);
}

TEST(Evaluate, FitIsRobustToNoiseAndAnExtraRoom) {
    // A three-room GT; the plan jitters every vertex by up to 1 cm, adds a spurious room and is
    // turned 123 degrees and shifted.
    auto gt = two_rooms();
    gt.levels[0].rooms.push_back(make_room("c", rect(0, 3.1, 7.1, 5.0)));
    auto plan = gt;
    std::srand(3);
    for (auto& room : plan.levels[0].rooms) {
        for (auto& p : room.polygon) {
            p += Vec2(std::rand() % 21 - 10, std::rand() % 21 - 10) * 0.001;
        }
        model::finish_room_geometry(room);
    }
    plan.levels[0].rooms.push_back(make_room("junk", rect(8, 8, 10, 9)));
    const double angle = 123.0 * kPi / 180.0;
    plan = moved(plan, angle, {-4.0, 7.5});
    const auto r = evaluate(plan, gt, EvalOptions{});
    EXPECT_EQ(r.alignment, AlignMode::kFit);
    EXPECT_NEAR(std::remainder(r.gt_from_plan.angle_rad + angle, 2 * kPi), 0.0, 0.2 * kPi / 180);
    const Vec2 back =
        r.gt_from_plan.apply(Eigen::Rotation2Dd(angle) * Vec2(3, 2) + Vec2(-4.0, 7.5));
    EXPECT_LT((back - Vec2(3, 2)).norm(), 0.02);
    EXPECT_EQ(r.overall.rooms.tp, 3);
    EXPECT_NEAR(r.overall.rooms.precision(), 0.75, 1e-12);
    EXPECT_GT(at(r.overall.corners, 0.05).recall(), 0.9);
}

TEST(Evaluate, CornersIgnoreCollinearVertices) {
    const auto corners = room_corners({{0, 0}, {2, 0}, {4, 0.001}, {4, 3}, {4, 3}, {0, 3}}, 0.005);
    EXPECT_EQ(corners.size(), 4u);
}

TEST(Evaluate, LevelsAreMatchedByFloorHeight) {
    auto gt = two_rooms();
    auto upper = gt.levels[0];
    upper.name = "first";
    upper.floor_z = 2.8;
    gt.levels.push_back(upper);
    auto plan = gt;
    std::swap(plan.levels[0], plan.levels[1]);
    plan.levels.pop_back();  // only the upper level was found
    const auto r = evaluate(plan, gt, no_alignment());
    EXPECT_EQ(r.plan_levels, 1);
    EXPECT_EQ(r.gt_levels, 2);
    EXPECT_EQ(r.matched_levels, 1);
    ASSERT_EQ(r.levels.size(), 2u);
    EXPECT_EQ(r.levels[0].gt_level, "first");
    EXPECT_DOUBLE_EQ(r.overall.rooms.recall(), 0.5);
    const auto j = to_json(r);
    EXPECT_EQ(j["level_count"]["ground_truth"], 2);
    EXPECT_EQ(j["overall"]["rooms"]["tp"], 2);
    EXPECT_TRUE(j["levels"][1]["plan_level"].is_null());
}

TEST(Evaluate, OptionsAreValidated) {
    EvalOptions o;
    o.room_iou_threshold = 0;
    EXPECT_THROW(o.validate(), UsageError);
    o = EvalOptions{};
    o.corner_tolerances_m = {0.05, -1};
    EXPECT_THROW(o.validate(), UsageError);
    EXPECT_THROW(align_mode_from_name("best"), UsageError);
    EXPECT_EQ(align_mode_from_name("fit"), AlignMode::kFit);
}

}  // namespace
}  // namespace floorscan::eval
