#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include "support/test_support.h"

namespace floorscan::testing {
namespace {

// A 4 x 3 room and a 3 x 3 room with their walls and a door; `dx` shifts the whole plan.
std::string plan_json(double dx, bool second_room) {
    auto point = [dx](double x, double y) { return nlohmann::json::array({x + dx, y}); };
    nlohmann::json rooms = nlohmann::json::array();
    rooms.push_back({{"id", "a"},
                     {"polygon", {point(0, 0), point(4, 0), point(4, 3), point(0, 3)}},
                     {"ceiling_height_m", 2.5}});
    if (second_room) {
        rooms.push_back({{"id", "b"},
                         {"polygon", {point(4.1, 0), point(7.1, 0), point(7.1, 3), point(4.1, 3)}},
                         {"ceiling_height_m", 2.5}});
    }
    nlohmann::json walls = nlohmann::json::array();
    walls.push_back({{"id", "w0"}, {"start", point(-0.05, -0.05)}, {"end", point(7.15, -0.05)}});
    walls.push_back({{"id", "w1"}, {"start", point(4.05, -0.05)}, {"end", point(4.05, 3.05)}});
    nlohmann::json openings = nlohmann::json::array();
    openings.push_back({{"id", "d0"},
                        {"type", "door"},
                        {"wall", "w1"},
                        {"center", point(4.05, 1.5)},
                        {"width_m", 0.9}});
    nlohmann::json j = {{"schema", "floorscan.plan/1"},
                        {"levels",
                         {{{"name", "ground"},
                           {"floor_z", 0.0},
                           {"ceiling_z", 2.5},
                           {"rooms", rooms},
                           {"walls", walls},
                           {"openings", openings}}}}};
    return j.dump(1);
}

TEST(EvalCli, ScoresAPlanAndWritesJson) {
    const std::string dir = temp_dir("eval");
    write_text(dir + "/gt.json", plan_json(0.0, true));
    write_text(dir + "/plan.json", plan_json(0.03, false));
    auto r = run_floorscan("eval '" + dir + "/plan.json' '" + dir + "/gt.json' --align none -o '" +
                           dir + "/result.json'");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("rooms"), std::string::npos);
    EXPECT_NE(r.output.find("corners within 5 cm"), std::string::npos);
    EXPECT_NE(r.output.find("alignment: none"), std::string::npos);
    const auto j = nlohmann::json::parse(read_text(dir + "/result.json"));
    EXPECT_EQ(j["schema"], "floorscan.eval/1");
    EXPECT_EQ(j["overall"]["rooms"]["tp"], 1);
    EXPECT_DOUBLE_EQ(j["overall"]["rooms"]["recall"].get<double>(), 0.5);
    EXPECT_DOUBLE_EQ(j["overall"]["rooms"]["precision"].get<double>(), 1.0);
    EXPECT_NEAR(j["overall"]["width_error"]["max"].get<double>(), 0.0, 1e-9);
    EXPECT_DOUBLE_EQ(j["overall"]["corners"][0]["recall"].get<double>(), 0.5);
    EXPECT_DOUBLE_EQ(j["overall"]["doors"]["recall"].get<double>(), 1.0);
}

TEST(EvalCli, JsonOnStdoutAndFitAlignment) {
    const std::string dir = temp_dir("eval_json");
    write_text(dir + "/gt.json", plan_json(0.0, true));
    write_text(dir + "/plan.json", plan_json(0.5, true));
    auto r = run_floorscan("-q eval '" + dir + "/plan.json' '" + dir + "/gt.json' --json");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const auto j = nlohmann::json::parse(r.output);
    EXPECT_EQ(j["alignment"]["method"], "fit");
    EXPECT_NEAR(j["alignment"]["translation_m"][0].get<double>(), -0.5, 1e-9);
    EXPECT_DOUBLE_EQ(j["overall"]["rooms"]["f1"].get<double>(), 1.0);
    EXPECT_DOUBLE_EQ(j["overall"]["wall_endpoints"][0]["f1"].get<double>(), 1.0);
}

TEST(EvalCli, SimulatedGroundTruthAgainstItselfIsPerfect) {
    const std::string dir = temp_dir("eval_sim");
    auto sim = run_floorscan(
        "-q simulate --preset apartment-2 --sensor ideal --points 20000 "
        "--rotate 25 -o '" +
        dir + "'");
    ASSERT_EQ(sim.exit_code, 0) << sim.output;
    const std::string gt = "'" + dir + "/gt.json'";
    for (const char* align : {"auto", "fit"}) {
        auto r = run_floorscan("-q eval " + gt + " " + gt + " --json --align " + align);
        ASSERT_EQ(r.exit_code, 0) << r.output;
        const auto j = nlohmann::json::parse(r.output);
        EXPECT_EQ(j["alignment"]["method"], std::string(align) == "fit" ? "fit" : "frames");
        EXPECT_NEAR(j["alignment"]["rotation_deg"].get<double>(), 0.0, 1e-9) << align;
        const auto& o = j["overall"];
        EXPECT_GT(o["rooms"]["ground_truth"].get<int>(), 1);
        EXPECT_DOUBLE_EQ(o["rooms"]["f1"].get<double>(), 1.0) << align;
        EXPECT_NEAR(o["rooms"]["mean_iou"].get<double>(), 1.0, 1e-9) << align;
        EXPECT_DOUBLE_EQ(o["corners"][0]["f1"].get<double>(), 1.0) << align;
        EXPECT_DOUBLE_EQ(o["wall_endpoints"][0]["f1"].get<double>(), 1.0) << align;
        EXPECT_DOUBLE_EQ(o["doors"]["recall"].get<double>(), 1.0) << align;
        EXPECT_NEAR(o["area_error"]["max"].get<double>(), 0.0, 1e-12) << align;
    }
}

TEST(EvalCli, BadFilesExitOneWithOneLine) {
    const std::string dir = temp_dir("eval_bad");
    write_text(dir + "/gt.json", plan_json(0.0, true));
    write_text(dir + "/broken.json", "{\"levels\": [");
    write_text(dir + "/norooms.json", "{\"schema\": \"floorscan.plan/1\"}");
    for (const std::string& bad :
         {dir + "/missing.json", dir + "/broken.json", dir + "/norooms.json"}) {
        auto r = run_floorscan("eval '" + bad + "' '" + dir + "/gt.json'");
        EXPECT_EQ(r.exit_code, 1) << bad << ": " << r.output;
        EXPECT_NE(r.output.find(bad), std::string::npos) << r.output;
        EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
    }
    auto usage = run_floorscan("eval '" + dir + "/gt.json' '" + dir + "/gt.json' --align best");
    EXPECT_EQ(usage.exit_code, 2) << usage.output;
}

}  // namespace
}  // namespace floorscan::testing
