#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <vector>

#include "floorscan/model/floor_plan.h"
#include "support/test_support.h"

namespace floorscan {
namespace {

using testing::run_floorscan;

nlohmann::json eval_json(const std::string& dir) {
    auto eval = run_floorscan("eval '" + dir + "/out/plan.json' '" + dir + "/gt.json' --json");
    EXPECT_EQ(eval.exit_code, 0) << eval.output;
    auto start = eval.output.find('{');
    return nlohmann::json::parse(eval.output.substr(start == std::string::npos ? 0 : start));
}

TEST(PlanCli, RotatedSimulatedRoomScoresPerfectly) {
    std::string dir = testing::temp_dir("rotated");
    auto sim = run_floorscan("-q simulate --preset room-rotated --points 300000 --rotate 37 -o '" +
                             dir + "'");
    ASSERT_EQ(sim.exit_code, 0) << sim.output;
    auto plan = run_floorscan("-q plan '" + dir + "/scan.ply' -o '" + dir + "/out'");
    ASSERT_EQ(plan.exit_code, 0) << plan.output;
    for (const char* name : {"plan.json", "plan.svg", "plan.png", "plan.pdf", "plan.dxf",
                             "plan.ifc", "plan-over-scan.png", "plan.html", "options.json"}) {
        EXPECT_TRUE(std::filesystem::exists(dir + "/out/" + name)) << name;
    }
    // Drawn square to the walls: the turn is stored, the plan's coordinates keep the scan's 37°.
    model::FloorPlan drawn = model::load_plan(dir + "/out/plan.json");
    ASSERT_EQ(drawn.levels.size(), 1u);
    EXPECT_NEAR(std::remainder(drawn.levels[0].drawing_rotation_deg + 37, 90.0), 0, 0.5);
    const auto& wall = drawn.levels[0].walls.at(0);
    double angle = std::atan2(wall.end.y() - wall.start.y(), wall.end.x() - wall.start.x());
    EXPECT_NEAR(std::remainder(angle * 180 / M_PI - 37, 90.0), 0, 0.5);
    auto scan_frame = run_floorscan("-q plan '" + dir + "/scan.ply' -o '" + dir +
                                    "/scan-frame' --orientation scan --no-render");
    ASSERT_EQ(scan_frame.exit_code, 0) << scan_frame.output;
    EXPECT_EQ(model::load_plan(dir + "/scan-frame/plan.json").levels[0].drawing_rotation_deg, 0);
    nlohmann::json scores = eval_json(dir);
    const auto& overall = scores["overall"];
    // Measured: the room, its door and window found, width 0.14 %, length 0.09 % off, the whole
    // floor in the room. Limits: every item found, errors within 0.5 % (three times the measured).
    EXPECT_DOUBLE_EQ(overall["rooms"]["f1"].get<double>(), 1.0);
    EXPECT_LT(overall["width_error"]["max"].get<double>(), 0.005);
    EXPECT_LT(overall["length_error"]["max"].get<double>(), 0.005);
    EXPECT_EQ(overall["doors"]["tp"], overall["doors"]["ground_truth"]);
    EXPECT_EQ(overall["windows"]["tp"], overall["windows"]["ground_truth"]);
    EXPECT_GE(overall["floor"]["coverage"].get<double>(), 0.99);
    EXPECT_EQ(scores["up_direction"]["verdict"], "right");
    EXPECT_EQ(overall["walls"]["spurious_short"].get<int>(), 0);
    // The frame maps the input to the plan: a pure rotation about z, scale 1.
    model::FloorPlan result = model::load_plan(dir + "/out/plan.json");
    EXPECT_NEAR(result.frame.rotation.determinant(), 1.0, 1e-6);
    EXPECT_NEAR(result.frame.scale_to_m, 1.0, 1e-9);
}

TEST(PlanCli, ApartmentWithDoorsIsSegmented) {
    std::string dir = testing::temp_dir("apartment");
    auto sim = run_floorscan("-q simulate --preset apartment-3 --points 600000 -o '" + dir + "'");
    ASSERT_EQ(sim.exit_code, 0) << sim.output;
    auto plan = run_floorscan("-q plan '" + dir + "/scan.ply' -o '" + dir + "/out' --no-render");
    ASSERT_EQ(plan.exit_code, 0) << plan.output;
    nlohmann::json scores = eval_json(dir);
    const auto& overall = scores["overall"];
    // Measured: 4 of 4 rooms, 4 of 4 doors, 2 of 2 windows (and one extra), width 0.02 % mean
    // (0.04 % max), length 0.17 % mean (0.31 % max), floor covered, no overlap. Limits: every
    // room, door and window found; errors within three times the measured.
    EXPECT_DOUBLE_EQ(overall["rooms"]["f1"].get<double>(), 1.0);
    EXPECT_LT(overall["width_error"]["mean"].get<double>(), 0.005);
    EXPECT_LT(overall["length_error"]["mean"].get<double>(), 0.005);
    EXPECT_LT(overall["width_error"]["max"].get<double>(), 0.01);
    EXPECT_LT(overall["length_error"]["max"].get<double>(), 0.01);
    EXPECT_EQ(overall["doors"]["ground_truth"], 4);
    EXPECT_EQ(overall["doors"]["tp"], 4);
    EXPECT_EQ(overall["doors"]["predicted"], 4);
    EXPECT_EQ(overall["windows"]["tp"], overall["windows"]["ground_truth"]);
    EXPECT_GE(overall["floor"]["coverage"].get<double>(), 0.99);
    EXPECT_LE(overall["floor"]["overlap_m2"].get<double>(), 0.01);
}

TEST(PlanCli, NoWallsGivesAClearErrorAndNoOutputs) {
    std::string dir = testing::temp_dir("flat");
    std::string ply =
        "ply\nformat ascii 1.0\nelement vertex 2500\nproperty float x\nproperty float y\n"
        "property float z\nend_header\n";
    for (int i = 0; i < 2500; ++i)
        ply += std::to_string((i % 50) * 0.05) + " " + std::to_string((i / 50) * 0.05) + " 0\n";
    testing::write_text(dir + "/flat.ply", ply);
    auto plan = run_floorscan("plan '" + dir + "/flat.ply' -o '" + dir + "/out'");
    EXPECT_EQ(plan.exit_code, 1) << plan.output;
    EXPECT_NE(plan.output.find("floorscan plan:"), std::string::npos) << plan.output;
    EXPECT_FALSE(std::filesystem::exists(dir + "/out/plan.json"));
}

// Every number of plan.json's levels (walls, rooms, openings, dimensions), depth first, but for
// the rooms' outlines: where a room ends at the seen floor (an open side) its outline follows the
// floor's raster cells, which the two files' voxel grids shift; the rooms' areas, widths and
// lengths stay.
void level_numbers(const nlohmann::json& j, std::vector<double>& out) {
    if (j.is_number()) out.push_back(j.get<double>());
    if (j.is_object()) {
        for (const auto& [key, v] : j.items()) {
            if (key != "polygon" && key != "perimeter_m") level_numbers(v, out);
        }
    }
    if (j.is_array()) {
        for (const auto& v : j) level_numbers(v, out);
    }
}

// The Kaarta LAZ scan (y up) and its PLY twin (decoded by npm laz-perf, turned to z up): both go
// through unit and up-axis detection, and must give the same plan.
TEST(PlanCli, KaartaLazAndItsPlyTwinGiveTheSamePlan) {
    const std::string dir = "kaarta-two-storey-laz";
    if (!testing::have_shared_data(dir + "/indoor.laz")) {
        GTEST_SKIP() << "../shared/data/" << dir << " is absent: skipping real-data test";
    }
    const std::string out = testing::temp_dir("kaarta");
    std::vector<double> numbers[2];
    const char* inputs[2] = {"indoor.laz", "indoor_zup.ply"};
    for (int i = 0; i < 2; ++i) {
        auto plan = run_floorscan("-q plan '" + testing::shared_data(dir + "/" + inputs[i]) +
                                  "' -o '" + out + "/" + std::to_string(i) + "' --no-render");
        ASSERT_EQ(plan.exit_code, 0) << plan.output;
        std::ifstream in(out + "/" + std::to_string(i) + "/plan.json");
        level_numbers(nlohmann::json::parse(in)["levels"], numbers[i]);
    }
    ASSERT_EQ(numbers[0].size(), numbers[1].size());
    ASSERT_FALSE(numbers[0].empty());
    for (std::size_t k = 0; k < numbers[0].size(); ++k) {
        // Within the 1.5 cm voxel: the grid is laid in each file's own axes and origin, so the
        // two downsampled clouds differ by a fraction of a voxel.
        EXPECT_NEAR(numbers[0][k], numbers[1][k], 0.015) << "number " << k;
    }
}

}  // namespace
}  // namespace floorscan
