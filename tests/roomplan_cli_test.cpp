#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "support/test_support.h"

// Apple RoomPlan captures simulated, planned and scored: against the gt.json of the simulation
// and against the capture file itself.
namespace floorscan {
namespace {

using testing::run_floorscan;

nlohmann::json scores(const std::string& plan, const std::string& gt) {
    auto eval = run_floorscan("eval '" + plan + "' '" + gt + "' --json");
    EXPECT_EQ(eval.exit_code, 0) << eval.output;
    const auto start = eval.output.find('{');
    if (start == std::string::npos) return nlohmann::json::object();
    return nlohmann::json::parse(eval.output.substr(start))["overall"];
}

nlohmann::json simulate_and_plan(const std::string& capture, const std::string& dir) {
    auto sim = run_floorscan("-q simulate --layout '" + capture +
                             "' --sensor ideal --points 1000000 -o '" + dir + "'");
    EXPECT_EQ(sim.exit_code, 0) << sim.output;
    auto plan = run_floorscan("-q plan '" + dir + "/scan.ply' -o '" + dir + "/plan' --no-render");
    EXPECT_EQ(plan.exit_code, 0) << plan.output;
    const nlohmann::json from_gt = scores(dir + "/plan/plan.json", dir + "/gt.json");
    const nlohmann::json from_capture = scores(dir + "/plan/plan.json", capture);
    // The capture is its own ground truth (aligned by a fit rather than by frames).
    EXPECT_EQ(from_gt["rooms"]["tp"], from_capture["rooms"]["tp"]);
    EXPECT_EQ(from_gt["rooms"]["ground_truth"], from_capture["rooms"]["ground_truth"]);
    return from_gt;
}

TEST(RoomPlanCli, LivingRoomScoresPerfectly) {
    FLOORSCAN_REQUIRE_SHARED("roomplan-captures/static_test-roomplan.json");
    const nlohmann::json s =
        simulate_and_plan(testing::shared_data("roomplan-captures/static_test-roomplan.json"),
                          testing::temp_dir("living"));
    EXPECT_DOUBLE_EQ(s["rooms"]["f1"].get<double>(), 1.0);
    EXPECT_LE(s["width_error"]["max"].get<double>(), 0.005);
    EXPECT_LE(s["length_error"]["max"].get<double>(), 0.005);
    EXPECT_LE(s["area_error"]["max"].get<double>(), 0.005);
}

TEST(RoomPlanCli, FlatFindsEveryRoom) {
    FLOORSCAN_REQUIRE_SHARED("roomplan-captures/test-roomplan.json");
    const nlohmann::json s = simulate_and_plan(
        testing::shared_data("roomplan-captures/test-roomplan.json"), testing::temp_dir("flat"));
    EXPECT_DOUBLE_EQ(s["rooms"]["f1"].get<double>(), 1.0);
    EXPECT_EQ(s["rooms"]["ground_truth"].get<int>(), 4);
}

TEST(RoomPlanCli, ABrokenCaptureIsOneLine) {
    const std::string dir = testing::temp_dir("broken");
    testing::write_text(dir + "/capture.json",
                        R"({"walls":[{"category":{"wall":{}},"dimensions":[4,2.5,0],)"
                        R"("transform":[1,0,0,0,0,1,0,0,0,0,1,0,0,1.25]}],"doors":[]})");
    auto sim =
        run_floorscan("-q simulate --layout '" + dir + "/capture.json' -o '" + dir + "/out'");
    EXPECT_EQ(sim.exit_code, 1) << sim.output;
    EXPECT_NE(sim.output.find("walls[0].transform"), std::string::npos) << sim.output;
    EXPECT_EQ(std::count(sim.output.begin(), sim.output.end(), '\n'), 1) << sim.output;
}

}  // namespace
}  // namespace floorscan
