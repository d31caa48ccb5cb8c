#include "floorscan/sensor/metrics.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <ctime>
#include <numeric>
#include <random>

#include "floorscan/sensor/simulate.h"
#include "floorscan/sim/depth_noise.h"

namespace floorscan::sensor {
namespace {

depth::Intrinsics intrinsics(int w, int h, double f = 500) {
    depth::Intrinsics in;
    in.fx = in.fy = f;
    in.cx = (w - 1) / 2.0;
    in.cy = (h - 1) / 2.0;
    in.known = true;
    return in;
}

depth::DepthFrame constant_frame(int w, int h, float v) {
    depth::DepthFrame f;
    f.width = w;
    f.height = h;
    f.mm.assign(static_cast<std::size_t>(w) * h, v);
    return f;
}

TEST(RangeBins, CeilingBinningCoversEveryRange) {
    EXPECT_EQ(range_bin(0), 0);
    EXPECT_EQ(range_bin(0.2), 1);
    EXPECT_EQ(range_bin(1), 1);
    EXPECT_EQ(range_bin(1.01), 2);
    EXPECT_EQ(range_bin(5), 5);
    EXPECT_EQ(range_bin(5.5), 6);
    EXPECT_EQ(range_bin(10), 6);
    EXPECT_EQ(range_bin(10.5), 7);
    EXPECT_EQ(range_bin(15), 7);
    EXPECT_EQ(range_bin(25), 8);
    EXPECT_EQ(range_bin(25.01), 9);
    EXPECT_EQ(range_bin(3200), 9);
    EXPECT_STREQ(range_bin_labels()[6], "6-10");
}

// 10 x 10 pixels, 4 frames at a GT of 1000 mm: pixel 0 never valid; pixel 1 alternates 990/1030
// (range 40: noisy); pixel 2 reads 3500 constantly (far but steady: not noisy, the old script's
// mean-vs-25 mm bug would flag it); pixel 3 reads 500 then 3700 (range 3200, not capped at 3 m);
// pixel 4 is valid in one frame only; the rest read 1000, 1001, 1000, 1001 (range 1).
TEST(SeriesAccumulator, DissertationMetricsOnKnownFrames) {
    const int w = 10, h = 10;
    SeriesAccumulator acc(1000.0, intrinsics(w, h), AnalysisOptions{});
    for (int i = 0; i < 4; ++i) {
        auto f = constant_frame(w, h, i % 2 ? 1001.0f : 1000.0f);
        f.mm[0] = 0;
        f.mm[1] = i % 2 ? 1030.0f : 990.0f;
        f.mm[2] = 3500.0f;
        f.mm[3] = i < 2 ? 500.0f : 3700.0f;
        f.mm[4] = i == 0 ? 1000.0f : 0.0f;
        acc.add(f);
    }
    DistanceMetrics m = acc.finish();
    EXPECT_EQ(m.frames, 4);
    EXPECT_NEAR(m.zero_pixels_pct, 100.0 * (4 + 3) / 400.0, 1e-9);
    EXPECT_NEAR(m.never_valid_pct, 1.0, 1e-9);
    // 98 pixels have >= 2 samples: two are noisy (range 40 and 3200).
    EXPECT_NEAR(m.noisy_pixels_pct, 100.0 * 2 / 98, 1e-9);
    EXPECT_NEAR(m.range_bins_pct[0], 100.0 / 98, 1e-9);  // the 3500 pixel
    EXPECT_NEAR(m.range_bins_pct[1], 100.0 * 95 / 98, 1e-9);
    EXPECT_NEAR(m.range_bins_pct[9], 100.0 * 2 / 98, 1e-9);
    double bin_sum = std::accumulate(m.range_bins_pct.begin(), m.range_bins_pct.end(), 0.0);
    EXPECT_NEAR(bin_sum, 100.0, 1e-9);
    EXPECT_NEAR(m.avg_range_mm, (95 * 1.0 + 40 + 3200 + 0) / 98, 1e-9);
    EXPECT_NEAR(m.avg_range_clean_mm, 95.0 / 96, 1e-9);
    // Mean depth: 99 pixels with a sample; pixel 4's mean is 1000.
    double mean_all = (95 * 1000.5 + 1010 + 3500 + 2100 + 1000) / 99;
    EXPECT_NEAR(m.mean_depth_mm, mean_all, 1e-6);
    EXPECT_NEAR(m.mean_depth_clean_mm, (95 * 1000.5 + 3500) / 96, 1e-6);
    EXPECT_NEAR(m.offset_pct, (mean_all - 1000) / 10, 1e-6);
    ASSERT_EQ(m.range_image.size(), 100u);
    EXPECT_FLOAT_EQ(m.range_image[3], 3200.0f);
    EXPECT_TRUE(std::isnan(m.range_image[0]));
    EXPECT_FLOAT_EQ(m.valid_image[4], 25.0f);

    // The dissertation's definitions on the same frames: zero samples are depth 0, so pixel 4
    // (1000 then three zeros) has range 1000 and mean 250; shares are of all 100 pixels.
    const DissertationSet& d = m.dissertation;
    EXPECT_NEAR(d.noisy_pixels_pct, 3.0, 1e-9);
    EXPECT_NEAR(d.range_bins_pct[0], 2.0, 1e-9);  // never valid and the steady 3500 pixel
    EXPECT_NEAR(d.range_bins_pct[1], 95.0, 1e-9);
    EXPECT_NEAR(d.range_bins_pct[9], 3.0, 1e-9);
    EXPECT_NEAR(d.avg_range_mm, (40 + 3200 + 1000 + 95) / 100.0, 1e-9);
    EXPECT_NEAR(d.avg_range_clean_mm, 95.0 / 97, 1e-9);
    const double diss_mean = (1010 + 3500 + 2100 + 250 + 95 * 1000.5) / 100;
    EXPECT_NEAR(d.mean_depth_mm, diss_mean, 1e-6);
    EXPECT_NEAR(d.offset_pct, std::abs(diss_mean - 1000) / 10, 1e-6);
    const double diss_clean = (3500 + 95 * 1000.5) / 97;
    EXPECT_NEAR(d.mean_depth_clean_mm, diss_clean, 1e-6);
    EXPECT_NEAR(d.offset_clean_pct, std::abs(diss_clean - 1000) / 10, 1e-6);
}

TEST(RangeBins, UnitSnappingKeepsEdgesExact) {
    EXPECT_EQ(range_bin(10.999, 1.0), 7);  // 11 mm
    EXPECT_EQ(range_bin(11.0001, 1.0), 7);
    EXPECT_EQ(range_bin(10.0002, 1.0), 6);  // 10 mm
    EXPECT_EQ(range_bin(1.0000001, 1.0), 1);
    EXPECT_EQ(range_bin(25.0001, 1.0), 8);
    EXPECT_EQ(range_bin(9.9999, 0.2), 6);  // 10.0 mm on a 0.2 mm grid
    EXPECT_EQ(range_bin(10.2001, 0.2), 7);
    EXPECT_EQ(range_bin(0.2, 0.2), 1);
    EXPECT_EQ(range_bin(10.0002, 0.0), 7);  // continuous: as given
}

// The DQT definitions, computed here from the tool's description with other means (SVD, a full
// sort, the upper median) on one noisy tilted frame.
TEST(SeriesAccumulator, DqtDefinitionsMatchAnIndependentComputation) {
    const int w = 60, h = 40;
    depth::Intrinsics in = intrinsics(w, h, 300);
    in.baseline_mm = 50;
    const double gt = 1480;
    std::mt19937_64 rng(9);
    std::normal_distribution<double> noise(0.0, 5.0);
    depth::DepthFrame f = constant_frame(w, h, 0);
    const double t = 12 * 3.14159265358979 / 180;
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            double z = 1500 * std::cos(t) / (std::sin(t) * (x - in.cx) / in.fx + std::cos(t));
            f.mm[y * w + x] = static_cast<float>(z + noise(rng));
        }
    }
    AnalysisOptions opt;
    opt.roi_px = {10, 5, 50, 35};
    SeriesAccumulator acc(gt, in, opt);
    acc.add(f);
    acc.add(f);
    DistanceMetrics m = acc.finish(false);
    EXPECT_EQ(m.roi.x0, 10);
    EXPECT_EQ(m.roi.y1, 35);
    std::vector<Eigen::Vector3d> pts;
    for (int y = 5; y < 35; ++y) {
        for (int x = 10; x < 50; ++x) {
            double z = f.at(x, y);
            pts.emplace_back((x - in.cx) * z / in.fx, (y - in.cy) * z / in.fy, z);
        }
    }
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (const auto& p : pts) c += p;
    c /= pts.size();
    Eigen::MatrixXd a(pts.size(), 3);
    for (std::size_t i = 0; i < pts.size(); ++i) a.row(i) = (pts[i] - c).transpose();
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(a, Eigen::ComputeThinV);
    Eigen::Vector3d n = svd.matrixV().col(2);
    if (n.z() < 0) n = -n;
    const double off = n.dot(c);
    std::sort(pts.begin(), pts.end(), [](const auto& p, const auto& q) { return p.z() < q.z(); });
    const std::size_t k = pts.size() / 200;
    std::vector<double> dist, err;
    double ss = 0, ss_disp = 0;
    for (std::size_t i = k; i < pts.size() - k; ++i) {
        double d = n.dot(pts[i]) - off;
        dist.push_back(d);
        err.push_back(off / n.z() - gt + d);
        ss += d * d;
        double e = 50 * 300 / pts[i].norm() - 50 * 300 / (pts[i] - d * n).norm();
        ss_disp += e * e;
    }
    std::sort(err.begin(), err.end());
    EXPECT_NEAR(m.dqt.z_accuracy_mm, err[err.size() / 2], 1e-6);
    EXPECT_NEAR(m.dqt.z_accuracy_pct, 100 * err[err.size() / 2] / gt, 1e-6);
    EXPECT_NEAR(m.dqt.plane_fit_rms_mm, std::sqrt(ss / dist.size()), 1e-6);
    EXPECT_NEAR(m.dqt.plane_fit_rms_pct, 100 * std::sqrt(ss / dist.size()) / off, 1e-6);
    EXPECT_NEAR(m.dqt.subpixel_rms_px, std::sqrt(ss_disp / dist.size()), 1e-6);
    // The wall stands 20 mm behind the stated distance; 5 mm of noise along z is 5 cos 12 deg
    // perpendicular to it.
    EXPECT_NEAR(m.tilt_deg, 12.0, 0.3);
    EXPECT_NEAR(m.z_accuracy_mm, 20.0, 1.0);
    EXPECT_NEAR(m.dqt.z_accuracy_mm, 20.0, 1.0);
    EXPECT_NEAR(m.dqt.plane_fit_rms_mm, 5.0 * std::cos(t), 0.3);
}

TEST(SeriesAccumulator, TemporalNoiseIgnoresEmptyPixels) {
    const int w = 20, h = 20;
    SeriesAccumulator acc(2000.0, intrinsics(w, h), AnalysisOptions{});
    std::mt19937_64 rng(3);
    std::normal_distribution<double> noise(0.0, 4.0);
    for (int i = 0; i < 40; ++i) {
        auto f = constant_frame(w, h, 0);
        for (int y = 0; y < h; ++y) {
            for (int x = 0; x < w; ++x) {
                // Every other ROI column is empty: counting it as zero noise would halve the
                // median.
                if (x % 2 == 0) f.mm[y * w + x] = static_cast<float>(2000.0 + noise(rng));
            }
        }
        acc.add(f);
    }
    DistanceMetrics m = acc.finish();
    EXPECT_NEAR(m.temporal_noise_pct, 100.0 * 4.0 / 2000.0, 0.02);
    EXPECT_NEAR(m.temporal_std_mm, 4.0, 0.25);
    EXPECT_NEAR(m.fill_rate_pct, 50.0, 1e-9);
}

TEST(SeriesAccumulator, PlaneFitRecoversTiltAccuracyAndSubpixel) {
    const auto& ideal = sim::noise_model("ideal");
    const int w = 160, h = 120;
    depth::Intrinsics in = intrinsics(w, h, ideal.focal_px * w / ideal.width_px);
    in.baseline_mm = 50;
    SeriesAccumulator acc(1500.0, in, AnalysisOptions{});
    for (int i = 0; i < 3; ++i) acc.add(render_wall(ideal, w, h, in.fx, 1500.0, 5.0, i));
    DistanceMetrics m = acc.finish();
    EXPECT_NEAR(m.tilt_deg, 5.0, 0.01);
    EXPECT_LT(m.plane_fit_rms_mm, 0.01);
    EXPECT_NEAR(m.z_accuracy_pct, 0.0, 0.01);  // the GT plane passes through z = 1500 on the axis
    EXPECT_NEAR(m.fill_rate_pct, 100.0, 1e-9);
    EXPECT_GE(m.subpixel_rms_px, 0.0);
    EXPECT_LT(m.subpixel_rms_px, 1e-3);
    EXPECT_NEAR(m.random_error_mm, 0.0, 1e-9);

    // A 20 mm offset of the whole wall shows as +20 mm Z accuracy and systematic error.
    SeriesAccumulator off(1480.0, in, AnalysisOptions{});
    for (int i = 0; i < 3; ++i) off.add(render_wall(ideal, w, h, in.fx, 1500.0, 0.0, i));
    DistanceMetrics o = off.finish();
    EXPECT_NEAR(o.z_accuracy_mm, 20.0, 0.01);
    EXPECT_NEAR(o.systematic_error_mm, 20.0, 0.01);
    EXPECT_NEAR(o.tilt_deg, 0.0, 0.01);
}

TEST(SeriesAccumulator, NoisyWallGivesPlaneRmsAndSubpixelFromSigma) {
    const int w = 120, h = 90;
    depth::Intrinsics in = intrinsics(w, h, 400);
    in.baseline_mm = 50;
    SeriesAccumulator acc(2000.0, in, AnalysisOptions{});
    std::mt19937_64 rng(5);
    std::normal_distribution<double> noise(0.0, 6.0);
    for (int i = 0; i < 10; ++i) {
        auto f = constant_frame(w, h, 0);
        for (auto& v : f.mm) v = static_cast<float>(2000.0 + noise(rng));
        acc.add(f);
    }
    DistanceMetrics m = acc.finish();
    // Trimming 0.5 % at each end of a Gaussian shrinks the RMS by about 2 %.
    EXPECT_NEAR(m.plane_fit_rms_mm, 6.0, 0.3);
    // Disparity error = f B sigma / z^2 = 400 * 50 * 6 / 2000^2 = 0.03 px.
    EXPECT_NEAR(m.subpixel_rms_px, 0.03, 0.002);
    EXPECT_NEAR(m.random_error_mm, 6.0, 0.2);
    EXPECT_EQ(m.quantization_step_mm, 0.0);
}

TEST(Metrics, QuantizationStepAndPolynomialFit) {
    std::vector<float> v;
    for (int i = 0; i < 200; ++i) v.push_back(1000.0f + 16.0f * (i % 7));
    EXPECT_FLOAT_EQ(quantization_step(v), 16.0f);
    std::vector<float> cont;
    for (int i = 0; i < 200; ++i) cont.push_back(1000.0f + 0.37f * i);
    EXPECT_EQ(quantization_step(cont), 0.0);
    Polynomial p = fit_polynomial(
        {0.5, 1, 2, 3}, {1.2 + 1.9 * 0.01, 1.2 + 1.9 * 0.36, 1.2 + 1.9 * 2.56, 1.2 + 1.9 * 6.76});
    EXPECT_NEAR(p(1.5), 1.2 + 1.9 * 1.21, 1e-9);
    EXPECT_EQ(p.degree, 2);
    EXPECT_EQ(fit_polynomial({1, 2}, {3, 5}).degree, 1);
}

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kSanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif
#else
constexpr bool kSanitized = false;
#endif

// A 60-frame 640 x 480 series: the accumulation must take well under a second. Under a sanitizer
// the timing means nothing, so a few frames only check that the path runs clean.
TEST(SeriesAccumulator, SixtyVgaFramesAreFast) {
    const auto& kinect = sim::noise_model("kinect_v1");
    const int frames = kSanitized ? 4 : 60;
    std::vector<depth::DepthFrame> images;
    for (int i = 0; i < 4; ++i) images.push_back(render_wall(kinect, 640, 480, 580, 1500, 0, i));
    SeriesAccumulator acc(1500.0, intrinsics(640, 480, 580), AnalysisOptions{});
    // Processor time, not wall time: the build machine is shared.
    std::clock_t start = std::clock();
    for (int i = 0; i < frames; ++i) acc.add(images[i % 4]);
    DistanceMetrics m = acc.finish();
    double s = static_cast<double>(std::clock() - start) / CLOCKS_PER_SEC;
    EXPECT_EQ(m.frames, frames);
    std::printf("%d frames 640x480 accumulated in %.3f s of processor time\n", frames, s);
    if (!kSanitized) {
        EXPECT_LT(s, 1.0);
    }
}

}  // namespace
}  // namespace floorscan::sensor
