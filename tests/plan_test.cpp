#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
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
    for (const char* name : {"plan.json", "plan.svg", "plan.png", "plan.pdf", "plan.dxf",
                             "plan-over-scan.png", "plan.html", "options.json"}) {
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
    EXPECT_DOUBLE_EQ(overall["rooms"]["f1"].get<double>(), 1.0);
    EXPECT_LT(overall["width_error"]["max"].get<double>(), 0.015);
    EXPECT_LT(overall["length_error"]["max"].get<double>(), 0.015);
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
    EXPECT_GE(overall["rooms"]["f1"].get<double>(), 0.99);
    EXPECT_LT(overall["width_error"]["mean"].get<double>(), 0.01);
    EXPECT_LT(overall["length_error"]["mean"].get<double>(), 0.01);
    EXPECT_GE(overall["doors"]["recall"].get<double>(), 0.5);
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
