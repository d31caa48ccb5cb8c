#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "floorscan/io/reader.h"
#include "floorscan/model/floor_plan.h"
#include "support/test_support.h"

namespace floorscan {
namespace {

using testing::read_text;
using testing::run_floorscan;
using testing::temp_dir;

TEST(SimulateCli, WritesCloudGroundTruthAndLayout) {
    std::string dir = temp_dir("sim");
    auto r = run_floorscan("simulate --preset room-small --points 50000 --seed 5 -o '" + dir + "'");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("50000 points"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("1 rooms"), std::string::npos) << r.output;
    io::Scan scan = io::read_scan(dir + "/scan.ply");
    EXPECT_EQ(scan.cloud.size(), 50000u);
    model::FloorPlan gt = model::load_plan(dir + "/gt.json");
    EXPECT_EQ(gt.schema, "floorscan.gt/1");
    ASSERT_EQ(gt.levels.size(), 1u);
    ASSERT_EQ(gt.levels[0].rooms.size(), 1u);
    EXPECT_NEAR(gt.levels[0].rooms[0].width_m, 2.5, 1e-9);
    EXPECT_NEAR(gt.levels[0].rooms[0].length_m, 3.0, 1e-9);
    EXPECT_EQ(gt.levels[0].walls.size(), 4u);
    EXPECT_EQ(gt.input.at("preset"), "room-small");
    EXPECT_NE(read_text(dir + "/layout.json").find("floorscan.layout/1"), std::string::npos);

    // The same seed gives the same bytes.
    std::string again = temp_dir("again");
    r = run_floorscan("-q simulate --preset room-small --points 50000 --seed 5 -o '" + again + "'");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_EQ(read_text(dir + "/scan.ply"), read_text(again + "/scan.ply"));
}

TEST(SimulateCli, TransformOptionsReachTheFrame) {
    std::string dir = temp_dir("frame");
    auto r = run_floorscan(
        "simulate --preset room-rotated --points 20000 --units cm --up +y --offset 5,0,1 --format "
        "pcd -o '" +
        dir + "'");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    model::FloorPlan gt = model::load_plan(dir + "/gt.json");
    EXPECT_DOUBLE_EQ(gt.frame.scale_to_m, 0.01);
    EXPECT_EQ(gt.input.at("rotate_deg"), 30.0);  // the preset's own rotation
    // The file's +y is up: plan z comes from file y.
    EXPECT_NEAR(gt.frame.rotation(2, 1), 1.0, 1e-12);
    EXPECT_TRUE(std::filesystem::exists(dir + "/scan.pcd"));
}

TEST(SimulateCli, ListsPresetsAndRejectsBadInput) {
    auto r = run_floorscan("simulate --list-presets");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    for (const char* name :
         {"room-small", "room-medium", "room-large", "room-rotated", "l-shape", "oblique-45",
          "cluttered-room", "apartment-2", "apartment-3", "apartment-4", "apartment-6", "corridor",
          "sloped-ceiling", "two-storey", "demo-apartment"}) {
        EXPECT_NE(r.output.find(name), std::string::npos) << name;
    }
    std::string dir = temp_dir("bad");
    r = run_floorscan("simulate --preset no-such-room -o '" + dir + "'");
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.output.find("unknown preset"), std::string::npos) << r.output;
    r = run_floorscan("simulate --preset room-small --format e58 -o '" + dir + "'");
    EXPECT_EQ(r.exit_code, 2) << r.output;
    r = run_floorscan("simulate --preset room-small --format e57 --units mm -o '" + dir + "'");
    EXPECT_EQ(r.exit_code, 2) << r.output;  // E57 is metres only
    testing::write_text(dir + "/layout.json", R"({"levels": [{"walls": [], "rooms": []}]})");
    r = run_floorscan("simulate --layout '" + dir + "/layout.json' -o '" + dir + "/out'");
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("levels[0].walls"), std::string::npos) << r.output;
    EXPECT_FALSE(std::filesystem::exists(dir + "/out/gt.json"));
}

TEST(SimulateCli, RandomApartment) {
    std::string dir = temp_dir("random");
    auto r = run_floorscan(
        "-q simulate --random-apartment --rooms 3 --seed 11 --points 30000 --sensor realsense_d435 "
        "-o '" +
        dir + "'");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    model::FloorPlan gt = model::load_plan(dir + "/gt.json");
    EXPECT_EQ(gt.levels.at(0).rooms.size(), 4u);  // three rooms and the corridor
}

}  // namespace
}  // namespace floorscan
