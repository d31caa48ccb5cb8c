#include "floorscan/sim/depth_noise.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "floorscan/core/error.h"

namespace floorscan::sim {
namespace {

// Sample standard deviation of many measurements of true range z, before quantisation matters:
// the test ranges are where the noise is several quantisation steps wide.
double sample_sigma(const NoiseModel& m, double z, int n, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    double sum = 0, sum2 = 0;
    int count = 0;
    for (int i = 0; i < n; ++i) {
        double v = m.sample(z, rng);
        if (std::isnan(v)) continue;
        sum += v;
        sum2 += v * v;
        ++count;
    }
    double mean = sum / count;
    return std::sqrt(std::max(0.0, sum2 / count - mean * mean));
}

TEST(DepthNoise, KinectV1SigmaMatchesNguyen2012) {
    const NoiseModel& m = noise_model("kinect_v1");
    for (double z : {2.0, 3.0, 4.0}) {
        double expected = 0.0012 + 0.0019 * (z - 0.4) * (z - 0.4);
        EXPECT_NEAR(m.sigma_m(z), expected, 1e-12);
        // Quantisation adds step^2 / 12 of variance; it stays well inside the 10 % tolerance here.
        EXPECT_NEAR(sample_sigma(m, z, 40000, 7), expected, 0.1 * expected) << "z = " << z;
    }
}

TEST(DepthNoise, D435SigmaGrowsWithTheSquareOfRange) {
    const NoiseModel& m = noise_model("realsense_d435");
    for (double z : {2.0, 3.0, 5.0}) {
        double expected = z * z * 0.08 / (424.0 * 0.050);
        EXPECT_NEAR(m.sigma_m(z), expected, 1e-12);
        EXPECT_NEAR(sample_sigma(m, z, 40000, 11), expected, 0.1 * expected) << "z = " << z;
    }
}

TEST(DepthNoise, QuantisationSteps) {
    const NoiseModel& k1 = noise_model("kinect_v1");
    // Kinect v1 depths sit on an inverse-depth lattice: neighbours 2.85e-3 z^2 apart.
    std::set<double> values;
    for (double z = 2.9; z < 3.1; z += 1e-4) values.insert(k1.quantize(z));
    ASSERT_GT(values.size(), 3u);
    double prev = -1;
    for (double v : values) {
        if (prev > 0) {
            EXPECT_NEAR(v - prev, k1.quantization_step_m(v), 0.05 * k1.quantization_step_m(v));
        }
        prev = v;
    }
    EXPECT_NEAR(k1.quantization_step_m(3.0), 2.85e-3 * 9, 1e-12);
    const NoiseModel& d435 = noise_model("realsense_d435");
    EXPECT_DOUBLE_EQ(d435.quantize(1.23449), 1.234);
    EXPECT_DOUBLE_EQ(d435.quantization_step_m(2.0), 0.001);
    EXPECT_DOUBLE_EQ(noise_model("ideal").quantize(1.23456789), 1.23456789);
}

TEST(DepthNoise, RangeLimitsAndNames) {
    const NoiseModel& k1 = noise_model(SensorKind::kKinectV1);
    std::mt19937_64 rng(1);
    EXPECT_TRUE(std::isnan(k1.sample(5.0, rng)));
    EXPECT_TRUE(std::isnan(k1.sample(0.3, rng)));
    const NoiseModel& ideal = noise_model("ideal");
    EXPECT_DOUBLE_EQ(ideal.sample(3.25, rng), 3.25);
    EXPECT_EQ(noise_model_names().size(), 6u);
    EXPECT_THROW(noise_model("kinect_v9"), UsageError);
    EXPECT_NEAR(noise_model("kinect_v2").sigma_m(2.0), (1.5 - 1.0 + 1.2) * 1e-3, 1e-12);
}

}  // namespace
}  // namespace floorscan::sim
