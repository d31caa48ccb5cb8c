#include "floorscan/model/drawing_frame.h"

#include <gtest/gtest.h>

#include <random>

#include "floorscan/core/error.h"

namespace floorscan::model {
namespace {

Level box_level(double degrees) {
    Level level;
    std::vector<Vec2> corners{{0, 0}, {5, 0}, {5, 3}, {0, 3}};
    for (std::size_t i = 0; i < corners.size(); ++i) {
        Wall w;
        w.id = "w" + std::to_string(i);
        w.start = rotate_deg(corners[i], degrees);
        w.end = rotate_deg(corners[(i + 1) % 4], degrees);
        level.walls.push_back(w);
    }
    Room room;
    for (const auto& c : corners) room.polygon.push_back(rotate_deg(c, degrees));
    level.rooms.push_back(room);
    return level;
}

TEST(DrawingFrame, DominantDirectionIsFoldedIntoAQuarterTurn) {
    for (double degrees : {0.0, 12.0, 30.0, -20.0, 44.0, 60.0, 117.0, -135.5}) {
        SCOPED_TRACE(degrees);
        double expected = std::remainder(degrees, 90.0);
        EXPECT_NEAR(dominant_wall_direction_deg(box_level(degrees)), expected, 1e-6);
    }
}

TEST(DrawingFrame, LongWallsOutvoteShortOnes) {
    // A 35° building with a few short walls at other angles and noise of ±0.5°.
    std::mt19937 rng(3);
    std::normal_distribution<double> noise(0, 0.25);
    Level level;
    for (int i = 0; i < 20; ++i) {
        Wall w;
        double a = 35 + 90 * (i % 2) + noise(rng);
        w.start = Vec2(i, 0);
        w.end = w.start + rotate_deg(Vec2(3, 0), a);
        level.walls.push_back(w);
    }
    for (double a : {5.0, 70.0, 12.0}) {
        Wall w;
        w.end = rotate_deg(Vec2(0.8, 0), a);
        level.walls.push_back(w);
    }
    EXPECT_NEAR(dominant_wall_direction_deg(level), 35, 0.2);
}

TEST(DrawingFrame, RoomsVoteWithoutWallsAndNothingGivesZero) {
    Level level = box_level(20);
    level.walls.clear();
    EXPECT_NEAR(dominant_wall_direction_deg(level), 20, 1e-6);
    EXPECT_EQ(dominant_wall_direction_deg(Level{}), 0);
}

TEST(DrawingFrame, RotationsAreSetPerLevelAndScanKeepsTheFrame) {
    FloorPlan plan;
    plan.levels = {box_level(30), box_level(-10)};
    set_drawing_rotations(plan, "building");
    EXPECT_NEAR(plan.levels[0].drawing_rotation_deg, -30, 1e-6);
    EXPECT_NEAR(plan.levels[1].drawing_rotation_deg, 10, 1e-6);
    Level drawn = level_in_drawing_frame(plan.levels[0]);
    EXPECT_EQ(drawn.drawing_rotation_deg, 0);
    EXPECT_NEAR(drawn.walls[0].start.y(), drawn.walls[0].end.y(), 1e-9);  // horizontal
    EXPECT_NEAR(drawn.walls[0].length_m(), 5, 1e-9);
    // The plan's coordinates themselves stay as they were.
    EXPECT_NEAR(plan.levels[0].walls[0].end.y(), rotate_deg(Vec2(5, 0), 30).y(), 1e-12);
    set_drawing_rotations(plan, "scan");
    EXPECT_EQ(plan.levels[0].drawing_rotation_deg, 0);
    EXPECT_THROW(set_drawing_rotations(plan, "north"), UsageError);
}

TEST(DrawingFrame, RotationRoundTripsThroughJson) {
    FloorPlan plan;
    plan.levels = {box_level(25)};
    set_drawing_rotations(plan, "building");
    FloorPlan back = plan_from_json(to_json(plan), "test");
    ASSERT_EQ(back.levels.size(), 1u);
    EXPECT_DOUBLE_EQ(back.levels[0].drawing_rotation_deg, plan.levels[0].drawing_rotation_deg);
    // Older files without the field draw in the plan frame.
    auto j = to_json(plan);
    j["levels"][0].erase("drawing_rotation_deg");
    EXPECT_EQ(plan_from_json(j, "test").levels[0].drawing_rotation_deg, 0);
}

}  // namespace
}  // namespace floorscan::model
