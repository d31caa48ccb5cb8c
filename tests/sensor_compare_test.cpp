// `sensor compare` across simulated sensors with every test measured (wall tests, the resolution
// scene beside the frames, room modelling through the plan pipeline), and `--method
// dissertation` giving the structure of the dissertation's Tables 5.3-5.12.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "support/test_support.h"

namespace floorscan::testing {
namespace {

nlohmann::json read_json(const std::string& path) { return nlohmann::json::parse(read_text(path)); }

// Wall recordings (the dissertation's 60 frames a distance, small images), a room scan planned
// by `sensor room`, and `sensor analyze` with both: dir/m_<model>/metrics.json.
void measure(const std::string& dir, const std::string& model, const std::string& extra = "") {
    auto sim = run_floorscan("-q sensor simulate --model " + model +
                             " --distances 500:3000:500 --frames 60 --width 64 --height 48 -o '" +
                             dir + "/rec_" + model + "'");
    ASSERT_EQ(sim.exit_code, 0) << sim.output;
    auto scan = run_floorscan("-q simulate --preset room-medium --points 150000 --sensor " + model +
                              " -o '" + dir + "/scan_" + model + "'");
    ASSERT_EQ(scan.exit_code, 0) << scan.output;
    auto room = run_floorscan("-q sensor room --cloud '" + dir + "/scan_" + model +
                              "/scan.ply' --plan-dir '" + dir + "/plan_" + model +
                              "' --width 3.6 --length 4.2 --height 2.6 -o '" + dir + "/room_" +
                              model + ".json'");
    ASSERT_EQ(room.exit_code, 0) << room.output;
    auto an =
        run_floorscan("-q sensor analyze '" + dir + "/rec_" + model + "' --room '" + dir +
                      "/room_" + model + ".json' " + extra + " -o '" + dir + "/m_" + model + "'");
    ASSERT_EQ(an.exit_code, 0) << an.output;
}

TEST(SensorCompare, FourSensorsGetTheSummaryTableWithPassFailAndTheRankingExplained) {
    std::string dir = temp_dir("four");
    const char* models[] = {"kinect_v1", "kinect_v2", "realsense_d435", "ideal"};
    std::string files;
    for (const char* m : models) {
        measure(dir, m);
        files += " '" + dir + "/m_" + m + "/metrics.json'";
        // The resolution scene lies inside the model's range: every object seen.
        nlohmann::json j = read_json(dir + "/m_" + m + "/metrics.json");
        ASSERT_TRUE(j["resolution"].is_object()) << m;
        EXPECT_EQ(j["resolution"]["missing"], 0) << m;
        const double wall = j["resolution"]["distance_mm"];
        EXPECT_GE(wall - 200, std::string(m) == "realsense_d435" ? 200 : 500) << m;
        EXPECT_LE(wall, 4500) << m;
        EXPECT_TRUE(j["room"].is_object()) << m;
        EXPECT_EQ(j["summary"]["tests"].size(), 7u) << m;
        std::string md = read_text(dir + "/m_" + std::string(m) + "/report.md");
        EXPECT_NE(md.find("## Verdict: summary of all tests"), std::string::npos) << m;
    }
    auto cmp = run_floorscan("sensor compare" + files + " -o '" + dir + "/cmp'");
    ASSERT_EQ(cmp.exit_code, 0) << cmp.output;
    const std::string& out = cmp.output;
    EXPECT_NE(out.find("| test | threshold | ideal | kinectv2 | kinectv1 | realsensed435 |"),
              std::string::npos)
        << out;
    for (const char* row :
         {"| noise (noisy pixels) | <= 20.0 % | 0.0 PASS | 0.0 PASS | 100.0 FAIL | 100.0 FAIL |",
          "| usable range | >= 3000 mm | 3000 PASS | 3000 PASS | 1500 FAIL | 1000 FAIL |",
          "| verdict | all measured tests pass | PASS | PASS | FAIL | FAIL |"}) {
        EXPECT_NE(out.find(row), std::string::npos) << row << "\n" << out;
    }
    EXPECT_NE(out.find("| distance resolution | <= 5.0 mm |"), std::string::npos) << out;
    EXPECT_NE(out.find("| room modelling | <= 1.0 % |"), std::string::npos) << out;
    // The D435 misses its thresholds by more than the Kinect v1 (noisy from 1500 mm on, usable to
    // 1 m against 1.5 m): it ranks last, each with the reasons and the size of the miss.
    EXPECT_NE(out.find("3. kinectv1: FAIL (total miss 450 %)"), std::string::npos) << out;
    EXPECT_NE(out.find("4. realsensed435: FAIL (total miss 467 %)"), std::string::npos) << out;
    EXPECT_NE(out.find("usable range 1000 mm (from 500 to 1000 mm), needs 3000 mm: misses by 67 %"),
              std::string::npos)
        << out;
    nlohmann::json j = read_json(dir + "/cmp/compare.json");
    ASSERT_EQ(j["sensors"].size(), 4u);
    const char* order[] = {"ideal", "kinectv2", "kinectv1", "realsensed435"};
    for (int i = 0; i < 4; ++i) {
        EXPECT_EQ(j["sensors"][i]["sensor"], order[i]);
        EXPECT_EQ(j["sensors"][i]["rank"], i + 1);
        EXPECT_EQ(j["sensors"][i]["tests"]["resolution"]["measured"], true);
        EXPECT_EQ(j["sensors"][i]["tests"]["room"]["pass"], true);
    }
    EXPECT_EQ(j["sensors"][0]["pass"], true);
    EXPECT_EQ(j["sensors"][3]["pass"], false);
}

TEST(SensorCompare, DissertationMethodGivesTheStructureOfItsTables) {
    std::string dir = temp_dir("diss");
    measure(dir, "kinect_v1", "--method dissertation");
    const std::string md = read_text(dir + "/m_kinect_v1/report.md");
    const char* headings[] = {"## Tables 5.3-5.6: the wall tests per distance",
                              "### Zero pixels",
                              "### Per-pixel range bins (% of all pixels)",
                              "### Noisy pixels and average range",
                              "### Mean depth and accuracy offset",
                              "## Tables 5.7-5.9: distance resolution",
                              "### Table 5.7: measured offsets of the objects from the wall",
                              "### Table 5.8: offset errors (mm)",
                              "### Table 5.9: offset errors (% of the object's distance)",
                              "## Tables 5.10-5.11: room modelling",
                              "## Table 5.12: summary of all tests",
                              "## Differences from the default definitions"};
    std::size_t at = 0;
    for (const char* h : headings) {
        std::size_t next = md.find(h, at);
        EXPECT_NE(next, std::string::npos) << "missing or out of order: " << h;
        if (next != std::string::npos) at = next;
    }
    nlohmann::json m = read_json(dir + "/m_kinect_v1/metrics.json");
    EXPECT_EQ(m["method"], "dissertation");
    for (const auto& d : m["distances"]) {
        // Bins of all pixels sum to 100; with 1 % dropouts over 60 frames, 1 - 0.99^60 = 45 % of
        // the pixels hold a zero sample and so a range of about the distance: noisy.
        double sum = 0;
        for (const auto& [bin, v] : d["dissertation"]["range_bins_pct"].items())
            sum += v.get<double>();
        EXPECT_NEAR(sum, 100.0, 1e-6);
        EXPECT_GT(d["dissertation"]["noisy_pixels_pct"].get<double>(), 35.0);
        EXPECT_GE(d["dissertation"]["offset_pct"].get<double>(), 0.0);  // unsigned
        EXPECT_LE(d["noisy_pixels_pct"].get<double>(),
                  d["dissertation"]["noisy_pixels_pct"].get<double>());
    }
    // At 500 mm the zeros make the difference: 45 % noisy by the dissertation's definitions, none
    // by ours.
    EXPECT_LT(m["distances"][0]["noisy_pixels_pct"].get<double>(), 1.0);
    EXPECT_EQ(m["summary"]["tests"][0]["value"], 100.0);
    // compare takes the method from metrics.json.
    auto cmp = run_floorscan("sensor compare '" + dir + "/m_kinect_v1/metrics.json'");
    ASSERT_EQ(cmp.exit_code, 0) << cmp.output;
    EXPECT_NE(cmp.output.find("1. kinectv1: FAIL"), std::string::npos) << cmp.output;
}

}  // namespace
}  // namespace floorscan::testing
