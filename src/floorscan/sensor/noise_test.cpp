// The robust noise figures: flying pixels left out of the temporal std, the sigma(z) fit and its
// confidence interval.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "floorscan/sensor/analysis.h"
#include "floorscan/sensor/metrics.h"
#include "floorscan/sensor/simulate.h"
#include "support/test_support.h"

namespace floorscan::sensor {
namespace {

depth::Intrinsics intrinsics(int w, int h, double f) {
    depth::Intrinsics in;
    in.fx = in.fy = f;
    in.cx = (w - 1) / 2.0;
    in.cy = (h - 1) / 2.0;
    in.known = true;
    return in;
}

// A recording made independently of the simulator: a flat wall, sigma = 0.6 + 0.5 z^2 mm,
// +0.8 % bias, 2 % dropouts, a never-valid column, 0.5 % flying samples (0.5 to 1.5 times the
// depth), continuous depths.
depth::DepthFrame independent_frame(int w, int h, double gt_mm, std::mt19937_64& rng) {
    const double z = gt_mm / 1000;
    std::normal_distribution<double> noise(0.0, 0.6 + 0.5 * z * z);
    std::uniform_real_distribution<double> u(0, 1), fly(0.5, 1.5);
    depth::DepthFrame f;
    f.width = w;
    f.height = h;
    f.mm.resize(static_cast<std::size_t>(w) * h);
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            double v = gt_mm * 1.008 + noise(rng);
            if (u(rng) < 0.005) v = gt_mm * fly(rng);
            if (u(rng) < 0.02 || x == 3) v = 0;
            f.mm[static_cast<std::size_t>(y) * w + x] = static_cast<float>(v);
        }
    }
    return f;
}

TEST(RobustNoise, SigmaModelWithin5PercentOnAnIndependentRecordingWithFlyingPixels) {
    const int w = 80, h = 60;
    std::mt19937_64 rng(14);
    SensorReport report;
    report.sensor = "independent";
    for (int i = 0; i < 10; ++i) {
        const double gt = 800 + i * 2200.0 / 9;
        SeriesAccumulator acc(gt, intrinsics(w, h, 300), AnalysisOptions{});
        for (int k = 0; k < 60; ++k) acc.add(independent_frame(w, h, gt, rng));
        report.distances.push_back(acc.finish(false));
    }
    summarize(report, AnalysisOptions{});
    for (const auto& d : report.distances) {
        const double z = d.distance_mm / 1000, sigma = 0.6 + 0.5 * z * z;
        SCOPED_TRACE(d.distance_mm);
        EXPECT_NEAR(report.noise_model(z), sigma, 0.05 * sigma);
        EXPECT_NEAR(d.random_error_mm, sigma, 0.05 * sigma);
        EXPECT_NEAR(d.temporal_std_median_mm, sigma, 0.05 * sigma);
        // 1 - 0.995^60 of the pixels hold a flying sample; with them the RMS std is many sigmas.
        EXPECT_NEAR(d.flying_pixels_pct, 100 * (1 - std::pow(0.995, 60 * 0.98)), 4.0);
        EXPECT_GT(d.temporal_std_all_mm, 3 * sigma);
        EXPECT_NEAR(d.systematic_error_mm, 0.008 * d.distance_mm, 0.5);
    }
    // The 95 % interval of the fit covers the true model at 1 m and 3 m and is tight.
    for (double z : {1.0, 3.0}) {
        const double sigma = 0.6 + 0.5 * z * z;
        EXPECT_LE(std::abs(report.noise_model(z) - sigma), report.noise_model.ci95(z)) << z;
        EXPECT_LT(report.noise_model.ci95(z), 0.05 * sigma) << z;
    }
}

// The simulator's flying pixels on every model with noise: the fitted sigma(z) is within 5 % of
// the model (simulation.json) at every distance.
class FlyingRecovery : public ::testing::TestWithParam<std::string> {};

TEST_P(FlyingRecovery, FittedSigmaWithin5PercentOfTheModel) {
    std::string dir = floorscan::testing::temp_dir("fly_" + GetParam());
    SimulateOptions sim;
    sim.model = GetParam();
    sim.distances_mm = parse_distances("800:3000:200");
    sim.frames = 60;
    sim.width = 64;
    sim.height = 48;
    sim.flying_fraction = 0.005;
    sim.bias_pct = 0.8;
    sim.resolution_scene = false;
    simulate_recording(dir, sim);
    auto reports = analyze_input(dir, {}, AnalysisOptions{}, Thresholds{}, false);
    ASSERT_EQ(reports.size(), 1u);
    nlohmann::json truth =
        nlohmann::json::parse(floorscan::testing::read_text(dir + "/simulation.json"));
    const SensorReport& r = reports[0];
    ASSERT_EQ(r.distances.size(), truth["distances"].size());
    for (std::size_t i = 0; i < r.distances.size(); ++i) {
        const double sigma = truth["distances"][i]["sigma_mm"].get<double>();
        const auto& d = r.distances[i];
        SCOPED_TRACE(GetParam() + " at " + std::to_string(d.distance_mm));
        EXPECT_NEAR(r.noise_model(d.distance_mm / 1000), sigma, 0.05 * sigma);
        EXPECT_GT(d.flying_pixels_pct, 15.0);
    }
}

INSTANTIATE_TEST_SUITE_P(NoisyModels, FlyingRecovery,
                         ::testing::Values("kinect_v1", "kinect_v2", "realsense_d435", "tls",
                                           "phone_lidar"));

TEST(RobustNoise, IdealWallWithFlyingPixelsHasZeroNoise) {
    const int w = 40, h = 30;
    SeriesAccumulator acc(1500, intrinsics(w, h, 300), AnalysisOptions{});
    for (int k = 0; k < 20; ++k) {
        depth::DepthFrame f;
        f.width = w;
        f.height = h;
        f.mm.assign(static_cast<std::size_t>(w) * h, 1500.0f);
        // One flier per frame, each in another pixel of the 16 x 12 ROI (x 12-27, y 9-20).
        f.mm[static_cast<std::size_t>(10 + k / 10) * w + 13 + k % 10] = 1900.0f;
        acc.add(f);
    }
    DistanceMetrics m = acc.finish(false);
    EXPECT_EQ(m.random_error_mm, 0.0);
    EXPECT_GT(m.temporal_std_all_mm, 10.0);
    EXPECT_NEAR(m.flying_pixels_pct, 100.0 * 20 / (16 * 12), 1e-9);
}

TEST(Statistics, StudentAndNormalQuantilesAndTheFitCovariance) {
    EXPECT_DOUBLE_EQ(student_t975(7), 2.365);
    EXPECT_NEAR(student_t975(60), 2.000, 0.002);
    EXPECT_TRUE(std::isnan(student_t975(0)));
    EXPECT_NEAR(normal_quantile(0.975), 1.959964, 1e-5);
    EXPECT_NEAR(normal_quantile(1 - 1e-6), 4.753424, 1e-5);
    EXPECT_NEAR(normal_quantile(0.1), -1.281552, 1e-5);
    // A straight line through exact points: zero residual, zero interval.
    Polynomial p = fit_polynomial({1, 2, 3, 4}, {3, 5, 7, 9}, 1);
    EXPECT_EQ(p.dof, 2);
    EXPECT_NEAR(p.ci95(2.5), 0.0, 1e-9);
    // Three points, three coefficients: no degrees of freedom, no interval.
    EXPECT_TRUE(std::isnan(fit_polynomial({1, 2, 3}, {1, 4, 9}).ci95(2)));
    // The interval of a noisy fit covers the truth in about 95 % of repeated experiments.
    std::mt19937_64 rng(3);
    std::normal_distribution<double> e(0, 0.2);
    int covered = 0;
    const int trials = 400;
    for (int t = 0; t < trials; ++t) {
        std::vector<double> x, y;
        for (int i = 0; i < 10; ++i) {
            x.push_back(0.8 + 0.25 * i);
            y.push_back(0.6 + 0.5 * x.back() * x.back() + e(rng));
        }
        Polynomial q = fit_polynomial(x, y);
        covered += std::abs(q(2.0) - 2.6) <= q.ci95(2.0);
    }
    EXPECT_NEAR(covered / double(trials), 0.95, 0.035);
}

}  // namespace
}  // namespace floorscan::sensor
