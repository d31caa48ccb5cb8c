// Range bins are exact whatever the encoding: the same whole-millimetre frames as integer CSV,
// 16-bit PNG, float32 metres (CSV written at full precision, NPY), a RealSense bag's 16-bit
// units of 0.001f m and its 32FC1 metres all give the same bin counts.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "floorscan/depth/readers.h"
#include "floorscan/depth/testing_bag.h"
#include "floorscan/sensor/analysis.h"
#include "support/test_support.h"

namespace floorscan::sensor {
namespace {

using floorscan::testing::temp_dir;
using floorscan::testing::write_text;

constexpr int kW = 40, kH = 30, kFrames = 8;

// Per pixel a base depth and a temporal range that lands on every bin edge (0-5, 10, 15, 25)
// and next to it; one column drops out in frame 3.
std::vector<std::vector<float>> edge_frames() {
    const int ranges[] = {0, 1, 2, 3, 4, 5, 6, 10, 11, 15, 16, 25, 26, 40};
    std::vector<std::vector<float>> frames(kFrames, std::vector<float>(kW * kH));
    for (int i = 0; i < kW * kH; ++i) {
        const int base = 1000 + (i * 37) % 2000, r = ranges[i % 14];
        for (int k = 0; k < kFrames; ++k) {
            int v = k == 0 ? base : k == 1 ? base + r : base + (k * r) / 7;
            frames[k][i] = (k == 3 && i % kW == 5) ? 0.0f : static_cast<float>(v);
        }
    }
    return frames;
}

std::string npy_f4(const std::vector<float>& metres) {
    std::string dict = "{'descr': '<f4', 'fortran_order': False, 'shape': (" + std::to_string(kH) +
                       ", " + std::to_string(kW) + "), }";
    while ((10 + dict.size() + 1) % 64 != 0) dict += ' ';
    dict += '\n';
    std::string out = "\x93NUMPY";
    out += '\x01';
    out += '\x00';
    out += static_cast<char>(dict.size() & 0xFF);
    out += static_cast<char>(dict.size() >> 8);
    out += dict;
    out.append(reinterpret_cast<const char*>(metres.data()), metres.size() * 4);
    return out;
}

// Float32 metres as text, at full float precision ("%.9g") or as numpy.savetxt writes ("%.18e").
std::string csv_metres(const std::vector<float>& mm, const char* format) {
    std::string out;
    char buf[64];
    for (int y = 0; y < kH; ++y) {
        for (int x = 0; x < kW; ++x) {
            float m = static_cast<float>(mm[y * kW + x] / 1000.0);
            std::snprintf(buf, sizeof buf, format, static_cast<double>(m));
            out += (x ? " " : "") + std::string(buf);
        }
        out += "\n";
    }
    return out;
}

void write_all(const std::string& dir) {
    namespace fs = std::filesystem;
    const auto frames = edge_frames();
    for (const char* sub : {"int", "png", "g9", "e18", "npy", "bag16", "bag32"}) {
        fs::create_directories(dir + "/" + sub);
    }
    for (int k = 0; k < kFrames; ++k) {
        depth::DepthFrame f;
        f.width = kW;
        f.height = kH;
        f.mm = frames[k];
        const std::string n = "/k_2000_" + std::to_string(k);
        depth::write_csv_frame(dir + "/int" + n + ".csv", f, 0);
        depth::write_png_frame(dir + "/png" + n + ".png", f);
        write_text(dir + "/g9" + n + ".csv", csv_metres(frames[k], "%.9g"));
        write_text(dir + "/e18" + n + ".csv", csv_metres(frames[k], "%.18e"));
        std::vector<float> metres;
        for (float v : frames[k]) metres.push_back(static_cast<float>(v / 1000.0));
        write_text(dir + "/npy" + n + ".npy", npy_f4(metres));
    }
    write_text(dir + "/bag16/k_2000.bag",
               depth::testing::make_bag_of(kW, kH, frames, 0.001f, false));
    write_text(dir + "/bag32/k_2000.bag",
               depth::testing::make_bag_of(kW, kH, frames, 0.001f, true));
}

depth::Intrinsics analyze_intrinsics() {
    depth::Intrinsics in;
    in.fx = in.fy = 400;
    in.cx = kW / 2.0;
    in.cy = kH / 2.0;
    return in;
}

DistanceMetrics analyze_one(const std::string& dir, double value_scale) {
    depth::InputOptions in;
    in.read.value_scale = value_scale;
    auto reports = analyze_input(dir, in, AnalysisOptions{}, Thresholds{}, false);
    EXPECT_EQ(reports.size(), 1u);
    return reports.at(0).distances.at(0);
}

TEST(ExactBins, FloatMetresAndBagsBinLikeIntegerMillimetres) {
    const std::string dir = temp_dir("bins");
    write_all(dir);
    const DistanceMetrics ref = analyze_one(dir + "/int", 1);
    // Every bin is populated and the edges hold: 1 of 14 pixels per range value.
    EXPECT_NEAR(ref.range_bins_pct[0], 100.0 / 14, 2.0);
    EXPECT_GT(ref.range_bins_pct[9], 0.0);
    EXPECT_EQ(ref.depth_unit_mm, 1.0);
    // Teeth: the same float32 metres read without snapping bin differently.
    SeriesAccumulator unsnapped(2000, analyze_intrinsics(), AnalysisOptions{});
    for (int k = 0; k < kFrames; ++k) {
        unsnapped.add(
            depth::read_csv_frame(dir + "/e18/k_2000_" + std::to_string(k) + ".csv", 1000));
    }
    EXPECT_NE(unsnapped.finish(false).range_bins_pct, ref.range_bins_pct);
    for (const auto& [sub, scale] : std::vector<std::pair<std::string, double>>{
             {"png", 1}, {"g9", 1000}, {"e18", 1000}, {"npy", 1000}, {"bag16", 1}, {"bag32", 1}}) {
        SCOPED_TRACE(sub);
        const DistanceMetrics m = analyze_one(dir + "/" + sub, scale);
        EXPECT_EQ(m.frames, kFrames);
        EXPECT_EQ(m.depth_unit_mm, 1.0);
        EXPECT_EQ(m.range_bins_pct, ref.range_bins_pct);
        EXPECT_EQ(m.dissertation.range_bins_pct, ref.dissertation.range_bins_pct);
        EXPECT_EQ(m.noisy_pixels_pct, ref.noisy_pixels_pct);
        EXPECT_NEAR(m.avg_range_mm, ref.avg_range_mm, 1e-9);
        EXPECT_NEAR(m.mean_depth_mm, ref.mean_depth_mm, 1e-6);
    }
}

}  // namespace
}  // namespace floorscan::sensor
