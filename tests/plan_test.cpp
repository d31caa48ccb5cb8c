#include <gtest/gtest.h>

#include <Eigen/LU>
#include <filesystem>
#include <nlohmann/json.hpp>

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
    for (const char* name :
         {"plan.json", "plan.svg", "plan.png", "plan.pdf", "plan.dxf", "options.json"}) {
        EXPECT_TRUE(std::filesystem::exists(dir + "/out/" + name)) << name;
    }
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

}  // namespace
}  // namespace floorscan
