// Golden outputs: plan.json of two scans compared with the stored plans in tests/golden/ within
// the tolerances below, so that any change the plan makes to them is seen and decided on.
// Regenerate (after checking that the change is right) with
//
//     FLOORSCAN_UPDATE_GOLDEN=1 build/release/tests/floorscan_slow_cli_tests
//     --gtest_filter='Golden.*'
//
// which rewrites tests/golden/*.plan.json (levels only) from the current plan.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "floorscan/eval/polygon_overlap.h"
#include "floorscan/model/floor_plan.h"
#include "support/test_support.h"

namespace floorscan {
namespace {

// Tolerances (metres unless said otherwise).
constexpr double kFloorZ = 0.02;
constexpr double kRoomIou = 0.97;
constexpr double kRoomArea = 0.01;  // relative
constexpr double kRoomSide = 0.02;
constexpr double kCeiling = 0.02;
constexpr double kWallEnd = 0.05;
constexpr double kWallMinLength = 0.5;  // shorter golden walls need no counterpart
constexpr double kOpeningCentre = 0.05;
constexpr double kOpeningWidth = 0.03;

std::string golden_path(const std::string& name) {
    return testing::source_dir() + "/tests/golden/" + name + ".plan.json";
}

void save_golden(const model::FloorPlan& plan, const std::string& name) {
    nlohmann::json j = model::to_json(plan);
    nlohmann::json kept = {{"schema", j["schema"]}, {"levels", j["levels"]}};
    std::filesystem::create_directories(testing::source_dir() + "/tests/golden");
    testing::write_text(golden_path(name), kept.dump(1) + "\n");
}

void expect_rooms_alike(const model::Level& golden, const model::Level& got) {
    ASSERT_EQ(got.rooms.size(), golden.rooms.size());
    for (const auto& g : golden.rooms) {
        const model::Room* best = nullptr;
        double best_iou = 0;
        for (const auto& r : got.rooms) {
            double iou = eval::polygon_iou(g.polygon, r.polygon);
            if (iou > best_iou) best_iou = iou, best = &r;
        }
        ASSERT_NE(best, nullptr) << g.id;
        EXPECT_GE(best_iou, kRoomIou) << g.id;
        EXPECT_NEAR(best->area_m2, g.area_m2, kRoomArea * g.area_m2) << g.id;
        EXPECT_NEAR(best->width_m, g.width_m, kRoomSide) << g.id;
        EXPECT_NEAR(best->length_m, g.length_m, kRoomSide) << g.id;
        EXPECT_NEAR(best->ceiling_height_m, g.ceiling_height_m, kCeiling) << g.id;
    }
}

void expect_walls_and_openings_alike(const model::Level& golden, const model::Level& got) {
    EXPECT_NEAR(static_cast<double>(got.walls.size()), static_cast<double>(golden.walls.size()), 1);
    for (const auto& g : golden.walls) {
        if (g.length_m() < kWallMinLength) continue;
        bool found = false;
        for (const auto& w : got.walls) {
            double same = std::max((w.start - g.start).norm(), (w.end - g.end).norm());
            double flip = std::max((w.start - g.end).norm(), (w.end - g.start).norm());
            found |= std::min(same, flip) <= kWallEnd;
        }
        EXPECT_TRUE(found) << "golden wall " << g.id;
    }
    ASSERT_EQ(got.openings.size(), golden.openings.size());
    for (const auto& g : golden.openings) {
        const model::Opening* best = nullptr;
        for (const auto& o : got.openings) {
            if (o.type != g.type) continue;
            if (!best || (o.center - g.center).norm() < (best->center - g.center).norm()) best = &o;
        }
        ASSERT_NE(best, nullptr) << g.id;
        EXPECT_LE((best->center - g.center).norm(), kOpeningCentre) << g.id;
        EXPECT_NEAR(best->width_m, g.width_m, kOpeningWidth) << g.id;
    }
}

void expect_like_golden(const std::string& plan_json, const std::string& name) {
    model::FloorPlan got = model::load_plan(plan_json);
    if (std::getenv("FLOORSCAN_UPDATE_GOLDEN")) {
        save_golden(got, name);
        GTEST_SKIP() << "rewrote " << golden_path(name);
    }
    ASSERT_TRUE(std::filesystem::exists(golden_path(name)))
        << "no golden plan; make it with FLOORSCAN_UPDATE_GOLDEN=1 (see golden_test.cpp)";
    model::FloorPlan golden = model::load_plan(golden_path(name));
    ASSERT_EQ(got.levels.size(), golden.levels.size());
    for (std::size_t i = 0; i < golden.levels.size(); ++i) {
        SCOPED_TRACE("level " + std::to_string(i + 1));
        EXPECT_NEAR(got.levels[i].floor_z, golden.levels[i].floor_z, kFloorZ);
        expect_rooms_alike(golden.levels[i], got.levels[i]);
        expect_walls_and_openings_alike(golden.levels[i], got.levels[i]);
    }
}

TEST(Golden, SimulatedApartmentWithDrift) {
    std::string dir = testing::temp_dir("golden_apartment");
    auto sim = testing::run_floorscan(
        "-q simulate --preset apartment-4 --sensor kinect_v1 --drift 1 --points 400000 -o '" + dir +
        "/scene'");
    ASSERT_EQ(sim.exit_code, 0) << sim.output;
    auto plan = testing::run_floorscan("-q plan '" + dir + "/scene/scan.ply' -o '" + dir +
                                       "/plan' --no-render");
    ASSERT_EQ(plan.exit_code, 0) << plan.output;
    expect_like_golden(dir + "/plan/plan.json", "apartment-4-kinect-drift");
    std::filesystem::remove_all(dir);
}

TEST(Golden, RealPclRoomScan) {
    FLOORSCAN_REQUIRE_SHARED("pcl-room-scans/room_scan1.pcd");
    std::string dir = testing::temp_dir("golden_pcl");
    auto plan =
        testing::run_floorscan("-q plan '" + testing::shared_data("pcl-room-scans/room_scan1.pcd") +
                               "' -o '" + dir + "/plan' --no-render");
    ASSERT_EQ(plan.exit_code, 0) << plan.output;
    expect_like_golden(dir + "/plan/plan.json", "pcl-room-scan1");
    std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace floorscan
