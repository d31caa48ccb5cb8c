#include "floorscan/plan/pipeline.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <filesystem>

#include "floorscan/cloud/synthetic.h"
#include "floorscan/core/error.h"
#include "floorscan/io/writers.h"
#include "floorscan/plan/outputs.h"
#include "floorscan/sim/coarse.h"
#include "support/test_support.h"

namespace floorscan::plan {
namespace {

using cloud::SyntheticScene;

Vec2d rotated(const Vec2d& p, double deg) { return Eigen::Rotation2Dd(deg * M_PI / 180) * p; }

// Largest distance from each expected corner to the nearest polygon vertex.
double corner_error(const std::vector<Vec2d>& polygon, const std::vector<Vec2d>& expected) {
    double worst = 0;
    for (const auto& e : expected) {
        double best = 1e9;
        for (const auto& p : polygon) best = std::min(best, (p - e).norm());
        worst = std::max(worst, best);
    }
    return worst;
}

PlanOptions quiet_options() {
    PlanOptions o;
    o.render = false;
    return o;
}

TEST(Pipeline, RotatedBoxRoomIsMeasuredToTheCentimetre) {
    SyntheticScene scene;
    scene.rooms = {cloud::rectangle(0, 0, 4, 3)};
    scene.rotation_deg = 27;
    scene.noise = 0.005;
    scene.offset = Vec3d(2, -1, 0.4);
    model::FloorPlan plan = plan_from_cloud(cloud::make_synthetic_scan(scene), quiet_options());
    ASSERT_EQ(plan.levels.size(), 1u);
    const auto& level = plan.levels[0];
    ASSERT_EQ(level.rooms.size(), 1u);
    const auto& room = level.rooms[0];
    EXPECT_NEAR(room.width_m, 3.0, 0.03);
    EXPECT_NEAR(room.length_m, 4.0, 0.04);
    EXPECT_NEAR(room.area_m2, 12.0, 0.2);
    EXPECT_NEAR(room.ceiling_height_m, 2.6, 0.03);
    EXPECT_NEAR(level.floor_z, 0.4, 0.02);
    std::vector<Vec2d> corners;
    for (const auto& c : scene.rooms[0]) corners.push_back(rotated(c, 27) + Vec2d(2, -1));
    EXPECT_EQ(room.polygon.size(), 4u);
    EXPECT_LT(corner_error(room.polygon, corners), 0.02);
    EXPECT_GT(model::polygon_area(room.polygon), 0) << "counter-clockwise";
    EXPECT_EQ(level.walls.size(), 4u);
    for (const auto& wall : level.walls) {
        EXPECT_GE(wall.length_m(), 0.3);
        EXPECT_FALSE(wall.thickness_m.has_value()) << "only the inner faces were seen";
        EXPECT_GT(wall.observed_fraction, 0.9);
    }
}

TEST(Pipeline, LShapeIsOneRoomWithSixCorners) {
    SyntheticScene scene;
    scene.rooms = {{{0, 0}, {5, 0}, {5, 2}, {2, 2}, {2, 4}, {0, 4}}};
    scene.rotation_deg = -12;
    model::FloorPlan plan = plan_from_cloud(cloud::make_synthetic_scan(scene), quiet_options());
    ASSERT_EQ(plan.levels.size(), 1u);
    ASSERT_EQ(plan.levels[0].rooms.size(), 1u);
    const auto& room = plan.levels[0].rooms[0];
    EXPECT_EQ(room.polygon.size(), 6u);
    EXPECT_NEAR(room.area_m2, 14.0, 0.2);
    std::vector<Vec2d> corners;
    for (const auto& c : scene.rooms[0]) corners.push_back(rotated(c, -12));
    EXPECT_LT(corner_error(room.polygon, corners), 0.03);
}

TEST(Pipeline, ObliqueWallIsKept) {
    SyntheticScene scene;
    scene.rooms = {{{0, 0}, {5, 0}, {5, 2}, {3, 4}, {0, 4}}};
    scene.rotation_deg = 8;
    model::FloorPlan plan = plan_from_cloud(cloud::make_synthetic_scan(scene), quiet_options());
    ASSERT_EQ(plan.levels.size(), 1u);
    ASSERT_EQ(plan.levels[0].rooms.size(), 1u);
    const auto& room = plan.levels[0].rooms[0];
    EXPECT_EQ(room.polygon.size(), 5u);
    EXPECT_NEAR(room.area_m2, 18.0, 0.25);
    std::vector<Vec2d> corners;
    for (const auto& c : scene.rooms[0]) corners.push_back(rotated(c, 8));
    EXPECT_LT(corner_error(room.polygon, corners), 0.03);
    EXPECT_EQ(plan.levels[0].walls.size(), 5u);
}

TEST(Pipeline, TwoRoomsWithADoorAreSeparatedByAThickWall) {
    SyntheticScene scene;
    scene.rooms = {cloud::rectangle(0, 0, 4, 3), cloud::rectangle(4.15, 0, 7.15, 3)};
    cloud::SyntheticOpening door;
    door.center = Vec2d(4.075, 1.5);
    door.width = 0.9;
    door.top = 2.05;
    door.depth = 0.15;
    scene.openings = {door};
    scene.rotation_deg = 33;
    model::FloorPlan plan = plan_from_cloud(cloud::make_synthetic_scan(scene), quiet_options());
    ASSERT_EQ(plan.levels.size(), 1u);
    const auto& level = plan.levels[0];
    ASSERT_EQ(level.rooms.size(), 2u);
    EXPECT_NEAR(level.rooms[0].area_m2, 12.0, 0.2);
    EXPECT_NEAR(level.rooms[1].area_m2, 9.0, 0.2);
    int thick = 0;
    for (const auto& wall : level.walls) {
        if (wall.thickness_m) {
            ++thick;
            EXPECT_NEAR(*wall.thickness_m, 0.15, 0.015);
        }
    }
    EXPECT_EQ(thick, 1);
    int doors = 0;
    for (const auto& o : level.openings) {
        if (o.type != model::OpeningType::kDoor) continue;
        ++doors;
        EXPECT_LT((o.center - rotated(door.center, 33)).norm(), 0.1);
        EXPECT_NEAR(o.width_m, 0.9, 0.1);
        EXPECT_NEAR(o.top_m, 2.05, 0.1);
    }
    EXPECT_EQ(doors, 1);
}

TEST(Pipeline, VoxelMapWithAWallThinnerThanItsVoxelsGivesBothRooms) {
    // Rooms 3.99 x 3 and 2.95 x 3 m either side of a 6 cm partition, as the centres of 8 cm
    // occupancy voxels, rotated: both faces of the partition fall in one column of voxels.
    SyntheticScene scene;
    scene.rooms = {cloud::rectangle(0.02, 0.02, 4.01, 3.02),
                   cloud::rectangle(4.07, 0.02, 7.02, 3.02)};
    PointCloud voxels = sim::occupancy_voxels(cloud::make_synthetic_scan(scene), 0.08);
    const Eigen::Matrix3f turn =
        Eigen::AngleAxisf(static_cast<float>(17 * M_PI / 180), Eigen::Vector3f::UnitZ())
            .toRotationMatrix();
    for (auto& p : voxels.positions) p = turn * p;
    model::FloorPlan plan = plan_from_cloud(voxels, quiet_options());
    ASSERT_EQ(plan.levels.size(), 1u);
    const auto& rooms = plan.levels[0].rooms;
    ASSERT_EQ(rooms.size(), 2u);
    // Voxel centres quantise each face by up to half a voxel: 4 cm along 3 m walls.
    EXPECT_NEAR(rooms[0].area_m2, 3.99 * 3, 0.35);
    EXPECT_NEAR(rooms[1].area_m2, 2.95 * 3, 0.35);
}

TEST(Pipeline, ClutterBelowTheBandIsIgnored) {
    SyntheticScene scene;
    scene.rooms = {cloud::rectangle(0, 0, 5, 4)};
    scene.boxes = {{{0.1, 0.1}, {2.0, 0.7}, 0.8},
                   {{4.3, 1.0}, {4.9, 3.0}, 0.9},
                   {{2.0, 2.0}, {3.0, 3.0}, 0.75}};
    scene.rotation_deg = 61;
    model::FloorPlan plan = plan_from_cloud(cloud::make_synthetic_scan(scene), quiet_options());
    ASSERT_EQ(plan.levels.size(), 1u);
    ASSERT_EQ(plan.levels[0].rooms.size(), 1u);
    const auto& room = plan.levels[0].rooms[0];
    EXPECT_NEAR(room.width_m, 4.0, 0.04);
    EXPECT_NEAR(room.length_m, 5.0, 0.05);
    EXPECT_EQ(plan.levels[0].walls.size(), 4u);
}

TEST(Pipeline, DoubledFacesFromDriftMergeIntoOneWall) {
    SyntheticScene scene;
    scene.rooms = {cloud::rectangle(0, 0, 4.5, 3.5)};
    scene.drift = 0.03;
    scene.rotation_deg = 14;
    model::FloorPlan plan = plan_from_cloud(cloud::make_synthetic_scan(scene), quiet_options());
    ASSERT_EQ(plan.levels.size(), 1u);
    ASSERT_EQ(plan.levels[0].rooms.size(), 1u);
    EXPECT_EQ(plan.levels[0].walls.size(), 4u);
    const auto& room = plan.levels[0].rooms[0];
    // The two copies are 3 cm apart; the merged face lies between them.
    EXPECT_NEAR(room.width_m, 3.5, 0.035);
    EXPECT_NEAR(room.length_m, 4.5, 0.045);
}

TEST(Pipeline, SingleWallIsAClearError) {
    PointCloud cloud;
    for (int i = 0; i < 20000; ++i) {
        float s = (i % 200) * 0.02f, z = (i / 200) * 0.025f;
        cloud.positions.emplace_back(s, 0.0f, z);
        cloud.positions.emplace_back(s, 0.5f + (i % 37) * 0.05f, 0.0f);
    }
    EXPECT_THROW(plan_from_cloud(cloud, quiet_options()), ProcessingError);
}

TEST(Pipeline, FlatCloudWithoutWallsIsAClearError) {
    PointCloud cloud;
    for (int i = 0; i < 40000; ++i)
        cloud.positions.emplace_back((i % 200) * 0.03f, (i / 200) * 0.03f, 0.0f);
    try {
        plan_from_cloud(cloud, quiet_options());
        FAIL() << "expected a ProcessingError";
    } catch (const ProcessingError& e) {
        EXPECT_NE(std::string(e.what()).find("indoor"), std::string::npos) << e.what();
    }
}

TEST(Pipeline, RunPlanWritesOutputsAndNothingOnFailure) {
    std::string dir = testing::temp_dir("out");
    SyntheticScene scene;
    scene.rooms = {cloud::rectangle(0, 0, 3.5, 3)};
    scene.rotation_deg = 40;
    io::write_ply(dir + "/scan.ply", cloud::make_synthetic_scan(scene));
    PlanOptions options;
    options.debug = true;
    model::FloorPlan plan = run_plan(dir + "/scan.ply", dir + "/plan", options);
    ASSERT_EQ(plan.levels.size(), 1u);
    for (const char* name : {"plan.json", "options.json", "plan.svg", "plan.png", "plan.pdf",
                             "plan.dxf", "plan.ifc", "plan-over-scan.png", "plan.html"}) {
        EXPECT_TRUE(std::filesystem::exists(dir + "/plan/" + name)) << name;
    }
    EXPECT_TRUE(std::filesystem::exists(dir + "/plan/debug/level1_rooms.png"));
    model::FloorPlan loaded = model::load_plan(dir + "/plan/plan.json");
    ASSERT_EQ(loaded.levels.size(), 1u);
    EXPECT_NEAR(loaded.levels[0].rooms[0].area_m2, 10.5, 0.2);

    PointCloud flat;
    for (int i = 0; i < 40000; ++i)
        flat.positions.emplace_back((i % 200) * 0.03f, (i / 200) * 0.03f, 0.0f);
    io::write_ply(dir + "/flat.ply", flat);
    EXPECT_THROW(run_plan(dir + "/flat.ply", dir + "/bad", options), ProcessingError);
    // Only the debug folder, which shows why, is left (and the manifest that lists its files);
    // no plan output at all.
    for (const auto& entry : std::filesystem::directory_iterator(dir + "/bad")) {
        const std::string name = entry.path().filename().string();
        if (name != OutputSet::manifest_name()) {
            EXPECT_EQ(name, "debug");
        }
    }
}

// The only room of the first level of a real scan's plan.
model::Room only_room_of(const std::string& relative) {
    model::FloorPlan plan =
        run_plan(testing::shared_data(relative),
                 testing::temp_dir(relative.substr(relative.rfind('/') + 1)), quiet_options());
    EXPECT_EQ(plan.levels.size(), 1u);
    if (!plan.levels.empty()) {
        EXPECT_EQ(plan.levels[0].rooms.size(), 1u) << relative;
    }
    if (plan.levels.empty() || plan.levels[0].rooms.empty()) return model::Room();
    return plan.levels[0].rooms[0];
}

// Both PCL scans see the same room from two positions, the second turned by about 40 degrees.
// The far short walls are seen in a few scan lines only, and the floor between them partly; the
// rays from the scanner still show the room reaching them. Measured 4.58 x 10.64 m (48.67 m2)
// and 4.60 x 10.63 m (48.77 m2): each within 1 % of that, and the two within 0.5 % of each other.
TEST(Pipeline, RealPclRoomScansAgreeWithinHalfAPercent) {
    FLOORSCAN_REQUIRE_SHARED("pcl-room-scans/room_scan1.pcd");
    FLOORSCAN_REQUIRE_SHARED("pcl-room-scans/room_scan2.pcd");
    model::Room first = only_room_of("pcl-room-scans/room_scan1.pcd");
    model::Room second = only_room_of("pcl-room-scans/room_scan2.pcd");
    EXPECT_NEAR(first.width_m, 4.58, 0.046);
    EXPECT_NEAR(first.length_m, 10.64, 0.106);
    EXPECT_NEAR(second.width_m, 4.60, 0.046);
    EXPECT_NEAR(second.length_m, 10.63, 0.106);
    EXPECT_NEAR(second.width_m, first.width_m, 0.005 * first.width_m);
    EXPECT_NEAR(second.length_m, first.length_m, 0.005 * first.length_m);
    EXPECT_NEAR(second.area_m2, first.area_m2, 0.005 * first.area_m2);
}

// A 180-degree corridor scan whose walls do not close still gives the corridor (about 2.4 m wide),
// without the hall seen through its side opening, and as far along as its floor was seen (its
// right wall alone is seen for about 6 m).
TEST(Pipeline, RealCorridorScanGivesTheCorridor) {
    FLOORSCAN_REQUIRE_SHARED("3dtk-corridor-scans/scan000.3d");
    model::Room room = only_room_of("3dtk-corridor-scans/scan000.3d");
    // Measured 2.36 x 9.04 m: the width within 2 %, the length (the floor seen solidly, which
    // moves with how far the scan's sparse far end counts) within 3 %.
    EXPECT_NEAR(room.width_m, 2.36, 0.047);
    EXPECT_NEAR(room.length_m, 9.04, 0.27);
}

}  // namespace
}  // namespace floorscan::plan
