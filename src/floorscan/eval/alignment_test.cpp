#include "floorscan/eval/alignment.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

namespace floorscan::eval {
namespace {

using model::Vec2;

constexpr double kPi = 3.14159265358979323846;

TEST(Alignment, DominantDirectionIgnoresAnObliqueWall) {
    // A 5 x 4 room turned 21 degrees, with one corner cut by a 45-degree wall.
    const double angle = 21.0 * kPi / 180.0;
    const Eigen::Rotation2Dd r(angle);
    model::Level level;
    model::Room room;
    for (const Vec2& p : {Vec2(0, 0), Vec2(5, 0), Vec2(5, 3), Vec2(4, 4), Vec2(0, 4)}) {
        room.polygon.push_back(r * p);
    }
    level.rooms.push_back(room);
    EXPECT_NEAR(dominant_direction(level), angle, 1e-9);
    model::Level empty;
    EXPECT_EQ(dominant_direction(empty), 0.0);
}

TEST(Alignment, FramesComposeRotationAndTranslation) {
    // The same input point seen by both files: point_in_plan = Rp p + tp, point_in_gt = Rg p + tg.
    model::FloorPlan plan, gt;
    plan.frame.rotation = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    plan.frame.translation = {2.0, -1.0, 0.3};
    gt.frame.rotation = Eigen::AngleAxisd(-1.1, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    gt.frame.translation = {-5.0, 4.0, -0.2};
    std::vector<std::string> warnings;
    const Rigid2 t = gt_from_plan_by_frames(plan, gt, &warnings);
    EXPECT_TRUE(warnings.empty());
    EXPECT_NEAR(t.angle_rad, -1.5, 1e-12);
    EXPECT_NEAR(t.z_offset, -0.5, 1e-12);
    for (const Eigen::Vector3d& p_in_input :
         {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(3, -7, 1)}) {
        const Eigen::Vector3d in_plan = plan.frame.plan_from_input(p_in_input);
        const Eigen::Vector3d in_gt = gt.frame.plan_from_input(p_in_input);
        EXPECT_NEAR((t.apply(in_plan.head<2>()) - in_gt.head<2>()).norm(), 0.0, 1e-12);
    }
}

TEST(Alignment, FramesWarnAboutDifferentScales) {
    model::FloorPlan plan, gt;
    plan.frame.scale_to_m = 0.001;
    std::vector<std::string> warnings;
    gt_from_plan_by_frames(plan, gt, &warnings);
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_NE(warnings[0].find("scale"), std::string::npos);
}

TEST(Alignment, SameInputByFileNameOrPointCount) {
    model::FloorPlan plan, gt;
    EXPECT_FALSE(frames_refer_to_same_input(plan, gt));
    plan.input = {{"path", "/x/y/scan.pcd"}};
    gt.input = {{"file", "scan.pcd"}};
    EXPECT_TRUE(frames_refer_to_same_input(plan, gt));
    gt.input = {{"file", "other.pcd"}};
    EXPECT_FALSE(frames_refer_to_same_input(plan, gt));
    plan.input = {{"points", 12}};
    gt.input = {{"points", 12}};
    EXPECT_TRUE(frames_refer_to_same_input(plan, gt));
}

}  // namespace
}  // namespace floorscan::eval
