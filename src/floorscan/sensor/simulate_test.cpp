#include "floorscan/sensor/simulate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numeric>

#include "floorscan/core/error.h"
#include "floorscan/sensor/analysis.h"
#include "support/test_support.h"

namespace floorscan::sensor {
namespace {

TEST(Simulate, ParsesDistanceLists) {
    EXPECT_EQ(parse_distances("500:1000:250"), (std::vector<double>{500, 750, 1000}));
    EXPECT_EQ(parse_distances("800,1600"), (std::vector<double>{800, 1600}));
    EXPECT_THROW(parse_distances("500:100:50"), UsageError);
    EXPECT_THROW(parse_distances("a:b"), UsageError);
    EXPECT_EQ(file_token("kinect_v1"), "kinectv1");
}

// Simulated recordings of every model: analyze must recover the model's sigma(z) within 10 % and
// the bias (zero) within 1 mm + 0.1 % of the distance, at every distance and through the fit.
class Recovery : public ::testing::TestWithParam<std::string> {};

TEST_P(Recovery, AnalyzeRecoversSigmaAndBias) {
    const std::string model_name = GetParam();
    const auto& model = sim::noise_model(model_name);
    std::string dir = floorscan::testing::temp_dir("rec_" + model_name);
    SimulateOptions sim;
    sim.model = model_name;
    sim.distances_mm = parse_distances("500:3000:500");
    sim.frames = 30;
    sim.width = 64;
    sim.height = 48;
    sim.resolution_scene = false;
    simulate_recording(dir, sim);
    auto reports = analyze_input(dir, {}, AnalysisOptions{}, Thresholds{}, false);
    ASSERT_EQ(reports.size(), 1u);
    const SensorReport& r = reports[0];
    EXPECT_EQ(r.sensor, file_token(model_name));
    ASSERT_EQ(r.distances.size(), 6u);
    EXPECT_NE(r.intrinsics_source.find(model_name), std::string::npos) << r.intrinsics_source;
    for (const auto& d : r.distances) {
        double z = d.distance_mm / 1000.0;
        double sigma = model.sigma_m(z) * 1000.0;
        SCOPED_TRACE(model_name + " at " + std::to_string(d.distance_mm) + " mm");
        EXPECT_NEAR(d.random_error_mm, sigma, 0.10 * sigma);
        EXPECT_NEAR(r.noise_model(z), sigma, 0.10 * sigma);
        double bias_tol = 1.0 + 0.001 * d.distance_mm;
        EXPECT_NEAR(d.systematic_error_mm, 0.0, bias_tol);
        EXPECT_NEAR(r.bias_model(z), 0.0, bias_tol);
        // Z accuracy is a median: on quantised depths it sits on a level, so up to half a step off.
        double step = model.quantization_step_m(z) * 1000.0;
        EXPECT_NEAR(d.z_accuracy_mm, 0.0, bias_tol + step / 2);
        double bins = std::accumulate(d.range_bins_pct.begin(), d.range_bins_pct.end(), 0.0);
        EXPECT_NEAR(bins, 100.0, 1e-9);
        EXPECT_NEAR(d.fill_rate_pct, 100.0 * (1 - model.dropout), 1.0);
        EXPECT_LT(d.tilt_deg, 1.0);
        if (step >= 1.0) {
            EXPECT_NEAR(d.quantization_step_mm, step, 0.15 * step);
        }
    }
    // The usable range ends where a wall test first fails, the noise test included: models whose
    // 30-frame ranges stay within 25 mm reach 3 m; the others stop where their noise grows.
    double usable = 0;
    for (const auto& v : r.summary.distances) {
        if (!v.pass) break;
        usable = v.distance_mm;
    }
    EXPECT_EQ(r.usable_range_mm, usable);
    if (model_name == "ideal" || model_name == "tls" || model_name == "kinect_v2") {
        EXPECT_EQ(r.usable_range_mm, 3000.0);
    }
}

INSTANTIATE_TEST_SUITE_P(EveryModel, Recovery,
                         ::testing::Values("ideal", "kinect_v1", "kinect_v2", "realsense_d435",
                                           "tls", "phone_lidar"));

TEST(Simulate, TiltedWallIsReportedAndWarned) {
    std::string dir = floorscan::testing::temp_dir("tilt");
    SimulateOptions sim;
    sim.model = "tls";
    sim.distances_mm = {1500};
    sim.frames = 5;
    sim.width = 96;
    sim.height = 72;
    sim.tilt_deg = 6.0;
    sim.format = "png";
    simulate_recording(dir, sim);
    EXPECT_TRUE(std::filesystem::exists(dir + "/scene/regions.json"));
    depth::InputOptions in;
    auto reports = analyze_input(dir, in, AnalysisOptions{}, Thresholds{}, false);
    ASSERT_EQ(reports.size(), 1u);
    EXPECT_NEAR(reports[0].distances[0].tilt_deg, 6.0, 0.3);
    ASSERT_FALSE(reports[0].warnings.empty());
    bool tilt_warned = false;
    for (const auto& w : reports[0].warnings) tilt_warned |= w.find("tilted") != std::string::npos;
    EXPECT_TRUE(tilt_warned);
}

TEST(Simulate, OutOfRangeDistancesAreSkippedAndBadOptionsRefused) {
    std::string dir = floorscan::testing::temp_dir("range");
    SimulateOptions sim;
    sim.model = "kinect_v1";
    sim.distances_mm = {300, 1000};
    sim.frames = 2;
    sim.width = 16;
    sim.height = 12;
    sim.resolution_scene = false;
    simulate_recording(dir, sim);
    EXPECT_FALSE(std::filesystem::exists(dir + "/kinectv1_300_00.csv"));
    EXPECT_TRUE(std::filesystem::exists(dir + "/kinectv1_1000_01.csv"));
    sim.model = "kinect_v9";
    EXPECT_THROW(simulate_recording(dir, sim), UsageError);
    sim.model = "tls";
    sim.frames = 0;
    EXPECT_THROW(simulate_recording(dir, sim), UsageError);
}

}  // namespace
}  // namespace floorscan::sensor
