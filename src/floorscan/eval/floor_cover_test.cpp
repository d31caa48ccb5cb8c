#include "floorscan/eval/floor_cover.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "floorscan/eval/evaluate.h"

namespace floorscan::eval {
namespace {

using model::Vec2;

Polygon rect(double x0, double y0, double x1, double y1) {
    return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
}

model::Room room(const std::string& id, Polygon polygon) {
    model::Room r;
    r.id = id;
    r.polygon = std::move(polygon);
    model::finish_room_geometry(r);
    return r;
}

TEST(FloorCover, ExactAreasOfUnionsHolesAndOverlaps) {
    // GT: two rooms 4 x 3 and 3 x 3; a 1 x 1 stair hole in the first.
    std::vector<Polygon> gt{rect(0, 0, 4, 3), rect(4.1, 0, 7.1, 3)};
    std::vector<Polygon> holes{rect(1, 1, 2, 2)};
    // Plan: one room over the first and half of the second, one more over the second that
    // overlaps the first plan room by 0.5 x 3 m, and a triangle outside.
    std::vector<Polygon> plan{
        rect(0, 0, 5.6, 3), rect(5.1, 0, 7.1, 3), {{10, 10}, {12, 10}, {10, 12}}};
    FloorAreas a = floor_areas(gt, holes, plan);
    EXPECT_NEAR(a.floor_m2, 12 + 9 - 1, 1e-9);
    // Covered: all of room 1 but the hole (11), room 2 from 4.1 to 7.1 (9).
    EXPECT_NEAR(a.covered_m2, 20, 1e-9);
    EXPECT_NEAR(a.overlap_m2, 0.5 * 3, 1e-9);
    EXPECT_NEAR(a.plan_m2, 7.1 * 3 + 2, 1e-9);
    // A turned copy gives the same areas (no axis is special).
    auto turn = [](std::vector<Polygon> ps) {
        Eigen::Rotation2Dd r(0.7);
        for (auto& p : ps) {
            for (auto& v : p) v = r * v;
        }
        return ps;
    };
    FloorAreas b = floor_areas(turn(gt), turn(holes), turn(plan));
    EXPECT_NEAR(b.floor_m2, a.floor_m2, 1e-9);
    EXPECT_NEAR(b.covered_m2, a.covered_m2, 1e-9);
    EXPECT_NEAR(b.overlap_m2, a.overlap_m2, 1e-9);
    // Rooms that share an edge do not overlap; an empty plan covers nothing.
    EXPECT_NEAR(floor_areas(gt, {}, {rect(0, 0, 2, 3), rect(2, 0, 4, 3)}).overlap_m2, 0, 1e-12);
    EXPECT_NEAR(floor_areas(gt, {}, {}).covered_m2, 0, 1e-12);
}

TEST(FloorCover, EvaluateReportsCoverageMergesSplitsAndStairRooms) {
    model::FloorPlan gt, plan;
    gt.levels.resize(1);
    gt.levels[0].rooms = {room("a", rect(0, 0, 4, 3)), room("b", rect(4.1, 0, 7.1, 3)),
                          room("c", rect(0, 3.1, 7.1, 6))};
    gt.extra["stairs"] = {{{"level", 0}, {"polygon", {{1, 1}, {2, 1}, {2, 2}, {1, 2}}}}};
    plan.levels.resize(1);
    // a and b merged into one plan room; c split into two; a plan room on the stair.
    plan.levels[0].rooms = {room("ab", rect(0, 0, 7.1, 3)), room("c1", rect(0, 3.1, 3.5, 6)),
                            room("c2", rect(3.5, 3.1, 7.1, 6)),
                            room("st", rect(1.1, 1.1, 1.9, 1.9))};
    EvalOptions o;
    o.align = AlignMode::kNone;
    const EvalResult r = evaluate(plan, gt, o);
    const FloorScore& f = r.overall.floor;
    EXPECT_NEAR(f.gt_floor_m2, 12 + 9 + 7.1 * 2.9 - 1, 1e-9);
    EXPECT_NEAR(f.coverage(), 1.0, 1e-9);
    EXPECT_NEAR(f.overlap_m2, 0.8 * 0.8, 1e-9);  // the stair room inside "ab"
    EXPECT_EQ(f.merging_rooms, 1);
    EXPECT_EQ(f.split_rooms, 1);
    EXPECT_EQ(f.stair_rooms, 1);
    const auto j = to_json(r);
    EXPECT_NEAR(j["overall"]["floor"]["coverage"].get<double>(), 1.0, 1e-9);
    EXPECT_EQ(j["level_count"]["missed"], 0);
}

TEST(FloorCover, UpCheckFromTheFrames) {
    model::FloorPlan gt, plan;
    gt.levels.resize(1);
    plan.levels.resize(1);
    gt.input = {{"file", "scan.ply"}};
    plan.input = {{"path", "/x/scan.ply"}};
    // GT: the file is y-up, so its frame turns y onto z.
    gt.frame.rotation << 1, 0, 0, 0, 0, -1, 0, 1, 0;
    plan.frame.rotation = gt.frame.rotation;
    EXPECT_EQ(check_up(plan, gt).verdict, "right");
    // Read upside down: a half turn about x after the right reading.
    Eigen::Matrix3d flip = Eigen::Vector3d(1, -1, -1).asDiagonal();
    plan.frame.rotation = flip * gt.frame.rotation;
    EXPECT_EQ(check_up(plan, gt).verdict, "upside down");
    // The width axis taken as up.
    plan.frame.rotation = Eigen::Matrix3d::Identity();
    EXPECT_EQ(check_up(plan, gt).verdict, "axis wrong");
    // Up right but one horizontal axis flipped: a mirror image.
    plan.frame.rotation = Eigen::Vector3d(-1, 1, 1).asDiagonal() * gt.frame.rotation;
    EXPECT_EQ(check_up(plan, gt).verdict, "mirrored");
    plan.input = {{"path", "other.ply"}};
    EXPECT_FALSE(check_up(plan, gt).known);
}

}  // namespace
}  // namespace floorscan::eval
