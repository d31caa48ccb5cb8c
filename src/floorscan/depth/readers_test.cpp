#include "floorscan/depth/readers.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "floorscan/core/error.h"
#include "floorscan/depth/bag.h"
#include "floorscan/depth/testing_bag.h"
#include "support/test_support.h"

namespace floorscan::depth {
namespace {

using floorscan::testing::shared_data;
using floorscan::testing::temp_dir;
using floorscan::testing::write_text;

std::string npy(const std::string& descr, int h, int w, const std::string& payload) {
    std::string dict = "{'descr': '" + descr + "', 'fortran_order': False, 'shape': (" +
                       std::to_string(h) + ", " + std::to_string(w) + "), }";
    while ((10 + dict.size() + 1) % 64 != 0) dict += ' ';
    dict += '\n';
    std::string out = "\x93NUMPY";
    out += '\x01';
    out += '\x00';
    out += static_cast<char>(dict.size() & 0xFF);
    out += static_cast<char>(dict.size() >> 8);
    return out + dict + payload;
}

float median_valid(const DepthFrame& f) {
    std::vector<float> v;
    for (float x : f.mm) {
        if (x > 0) v.push_back(x);
    }
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
}

std::pair<float, float> valid_range(const DepthFrame& f) {
    float lo = 1e9f, hi = 0;
    for (float x : f.mm) {
        if (x > 0) lo = std::min(lo, x), hi = std::max(hi, x);
    }
    return {lo, hi};
}

TEST(CsvReader, ReadsMatrixWithSeparatorsAndInvalidPixels) {
    std::string dir = temp_dir("csv");
    write_text(dir + "/a.csv", "1000,1001.5,0\n999,,1002\n");
    DepthFrame f = read_csv_frame(dir + "/a.csv");
    ASSERT_EQ(f.width, 3);
    ASSERT_EQ(f.height, 2);
    EXPECT_FLOAT_EQ(f.at(1, 0), 1001.5f);
    EXPECT_FLOAT_EQ(f.at(2, 0), 0.0f);
    EXPECT_FLOAT_EQ(f.at(1, 1), 0.0f);
    EXPECT_EQ(f.valid_pixels(), 4u);
    write_text(dir + "/b.tsv", "1\t2\r\n3\t4\r\n");
    DepthFrame t = read_csv_frame(dir + "/b.tsv", 1000.0);
    EXPECT_EQ(t.width, 2);
    EXPECT_FLOAT_EQ(t.at(1, 1), 4000.0f);
}

TEST(CsvReader, ReadsBlankSeparatedMatrices) {
    std::string dir = temp_dir("csvblank");
    write_text(dir + "/b.txt", "1000 1001.5   0\n  999  1000 1002 \r\n\n998 997 996\n");
    DepthFrame f = read_csv_frame(dir + "/b.txt");
    ASSERT_EQ(f.width, 3);
    ASSERT_EQ(f.height, 3);
    EXPECT_FLOAT_EQ(f.at(1, 0), 1001.5f);
    EXPECT_FLOAT_EQ(f.at(2, 0), 0.0f);
    EXPECT_FLOAT_EQ(f.at(1, 1), 1000.0f);
    EXPECT_FLOAT_EQ(f.at(2, 2), 996.0f);
    EXPECT_DOUBLE_EQ(f.unit_mm, 0.1);             // one decimal written: tenths of a millimetre
    write_text(dir + "/t.tsv", "1 \t 2\t\t3\n");  // blanks around a tab are padding
    DepthFrame t = read_csv_frame(dir + "/t.tsv");
    EXPECT_EQ(t.mm, (std::vector<float>{1, 2, 0, 3}));
    write_text(dir + "/c.csv", "1000, 1001 1002\n");
    EXPECT_THROW(read_csv_frame(dir + "/c.csv"), FormatError);  // commas and blanks mixed
}

TEST(CsvReader, RejectsRaggedRowsAndTextNamingFileAndLine) {
    std::string dir = temp_dir("csvbad");
    write_text(dir + "/r.csv", "1,2,3\n4,5\n");
    try {
        read_csv_frame(dir + "/r.csv");
        FAIL() << "ragged CSV accepted";
    } catch (const FormatError& e) {
        EXPECT_NE(std::string(e.what()).find("r.csv"), std::string::npos);
        EXPECT_EQ(e.position(), "line 2");
    }
    write_text(dir + "/t.csv", "1,abc\n");
    EXPECT_THROW(read_csv_frame(dir + "/t.csv"), FormatError);
    write_text(dir + "/n.csv", "1,-5\n");
    EXPECT_THROW(read_csv_frame(dir + "/n.csv"), FormatError);
    write_text(dir + "/e.csv", "\n\n");
    EXPECT_THROW(read_csv_frame(dir + "/e.csv"), FormatError);
    EXPECT_THROW(read_csv_frame(dir + "/missing.csv"), InputError);
}

TEST(CsvReader, WriterRoundTrips) {
    std::string dir = temp_dir("csvrt");
    DepthFrame f;
    f.width = 3;
    f.height = 2;
    f.mm = {1000.25f, 0.0f, 2000.0f, 1.5f, 2.0f, 3.0f};
    write_csv_frame(dir + "/x.csv", f, 2);
    DepthFrame g = read_csv_frame(dir + "/x.csv");
    EXPECT_EQ(g.mm, f.mm);
}

TEST(NpyReader, ReadsU2F4F8AndRejectsBadHeaders) {
    std::string dir = temp_dir("npy");
    std::vector<std::uint16_t> u = {0, 1000, 1500, 2000, 2500, 3000};
    write_text(dir + "/u.npy",
               npy("<u2", 2, 3, std::string(reinterpret_cast<char*>(u.data()), 12)));
    DepthFrame a = read_npy_frame(dir + "/u.npy");
    EXPECT_EQ(a.width, 3);
    EXPECT_EQ(a.height, 2);
    EXPECT_FLOAT_EQ(a.at(2, 1), 3000.0f);
    std::vector<float> f = {1.0f, 1.25f};
    write_text(dir + "/f.npy", npy("<f4", 1, 2, std::string(reinterpret_cast<char*>(f.data()), 8)));
    DepthFrame b = read_npy_frame(dir + "/f.npy", 1000.0);
    EXPECT_FLOAT_EQ(b.at(1, 0), 1250.0f);
    std::vector<double> d = {2.5, std::nan("")};
    write_text(dir + "/d.npy",
               npy("<f8", 2, 1, std::string(reinterpret_cast<char*>(d.data()), 16)));
    DepthFrame c = read_npy_frame(dir + "/d.npy");
    EXPECT_FLOAT_EQ(c.at(0, 0), 2.5f);
    EXPECT_FLOAT_EQ(c.at(0, 1), 0.0f);  // NaN = invalid
    write_text(dir + "/t.npy", npy("<u2", 20, 30, "xx"));
    EXPECT_THROW(read_npy_frame(dir + "/t.npy"), FormatError);
    write_text(dir + "/i.npy", npy("<i8", 1, 1, std::string(8, '\0')));
    EXPECT_THROW(read_npy_frame(dir + "/i.npy"), FormatError);
    write_text(dir + "/m.npy", "NUMPY");
    EXPECT_THROW(read_npy_frame(dir + "/m.npy"), FormatError);
}

TEST(PgmReader, KinectDisparityFollowsNyuModel) {
    EXPECT_NEAR(kinect_disparity_to_mm(0), 351.3 / 1092.5 * 1000, 1e-3);
    EXPECT_NEAR(kinect_disparity_to_mm(900), 351.3 / 192.5 * 1000, 1e-2);
    EXPECT_EQ(kinect_disparity_to_mm(2047), 0.0f);
    EXPECT_EQ(kinect_disparity_to_mm(1092), 0.0f);
    std::string dir = temp_dir("pgm");
    // Little-endian samples, as fakenect writes them.
    std::string px = {'\x84', '\x03', '\xFF', '\x07'};  // 900, 2047
    write_text(dir + "/d.pgm", "P5 2 1 65535\n" + px);
    DepthFrame f = read_pgm_frame(dir + "/d.pgm");
    EXPECT_NEAR(f.at(0, 0), 351.3 / 192.5 * 1000, 0.01);
    EXPECT_EQ(f.at(1, 0), 0.0f);
    DepthFrame g = read_pgm_frame(dir + "/d.pgm", PgmMode::kMillimetres);  // big-endian mm
    EXPECT_EQ(g.at(0, 0), static_cast<float>(0x8403));
    write_text(dir + "/s.pgm", "P5 4 4 65535\n" + px);
    EXPECT_THROW(read_pgm_frame(dir + "/s.pgm"), FormatError);
    write_text(dir + "/e.pgm", "P5 2 1 255\nab");
    EXPECT_THROW(read_pgm_frame(dir + "/e.pgm"), FormatError);
}

TEST(PngReader, RoundTripsAndRejectsNonDepthPng) {
    std::string dir = temp_dir("png");
    DepthFrame f;
    f.width = 4;
    f.height = 3;
    f.mm = {0, 1, 2, 3, 500, 1000, 1500, 2000, 65535, 40000, 12075, 7};
    write_png_frame(dir + "/a.png", f);
    DepthFrame g = read_png_frame(dir + "/a.png");
    EXPECT_EQ(g.mm, f.mm);
    DepthFrame t = read_png_frame(dir + "/a.png", PngScale::kTum);
    EXPECT_FLOAT_EQ(t.at(2, 2), 12075 / 5.0f);
    DepthFrame s = read_png_frame(dir + "/a.png", PngScale::kSun);
    EXPECT_FLOAT_EQ(s.at(0, 2), 65535.0f);
    EXPECT_FLOAT_EQ(s.at(1, 1), static_cast<float>(((1000u >> 3) | (1000u << 13)) & 0xFFFF));
    write_text(dir + "/b.png", "\x89PNG\r\n\x1a\nbroken");
    EXPECT_THROW(read_png_frame(dir + "/b.png"), FormatError);
    write_text(dir + "/c.png", "not a png at all");
    EXPECT_THROW(read_png_frame(dir + "/c.png"), FormatError);
}

TEST(RealFiles, TumPngMatchesSourceFacts) {
    FLOORSCAN_REQUIRE_SHARED("sensor-open3d-rgbd-formats/TUM_depth.png");
    DepthFrame f =
        read_png_frame(shared_data("sensor-open3d-rgbd-formats/TUM_depth.png"), PngScale::kTum);
    EXPECT_EQ(f.width, 640);
    EXPECT_EQ(f.height, 480);
    EXPECT_EQ(f.pixels() - f.valid_pixels(), 58950u);
    auto [lo, hi] = valid_range(f);
    EXPECT_NEAR(lo, 7320 / 5.0, 1e-3);
    EXPECT_NEAR(hi, 46655 / 5.0, 1e-3);
    EXPECT_NEAR(median_valid(f), 12075 / 5.0, 1e-3);
}

TEST(RealFiles, SunPngMatchesSourceFacts) {
    FLOORSCAN_REQUIRE_SHARED("sensor-open3d-rgbd-formats/SUN_depth.png");
    DepthFrame f =
        read_png_frame(shared_data("sensor-open3d-rgbd-formats/SUN_depth.png"), PngScale::kSun);
    EXPECT_EQ(f.pixels() - f.valid_pixels(), 56012u);
    auto [lo, hi] = valid_range(f);
    EXPECT_EQ(lo, 1057.0f);
    EXPECT_EQ(hi, 9870.0f);
    EXPECT_EQ(median_valid(f), 2723.0f);
}

TEST(RealFiles, NyuPgmIsLittleEndianKinectDisparity) {
    FLOORSCAN_REQUIRE_SHARED("sensor-open3d-rgbd-formats/NYU_depth.pgm");
    DepthFrame f = read_pgm_frame(shared_data("sensor-open3d-rgbd-formats/NYU_depth.pgm"));
    EXPECT_EQ(f.width, 640);
    EXPECT_EQ(f.height, 480);
    EXPECT_EQ(f.pixels() - f.valid_pixels(), 22199u);  // raw 2047
    auto [lo, hi] = valid_range(f);
    EXPECT_NEAR(lo, 351.3 / (1092.5 - 839) * 1000, 0.01);  // raw minimum 839
    EXPECT_GT(lo, 1000.0f);
    EXPECT_LT(hi, 8000.0f);
}

TEST(RealFiles, RedwoodFramesAreMillimetres) {
    FLOORSCAN_REQUIRE_SHARED("sensor-open3d-rgbd-formats/redwood-5frames/depth/00000.png");
    for (int i = 0; i < 5; ++i) {
        DepthFrame f = read_png_frame(shared_data(
            "sensor-open3d-rgbd-formats/redwood-5frames/depth/0000" + std::to_string(i) + ".png"));
        std::size_t invalid = f.pixels() - f.valid_pixels();
        EXPECT_GE(invalid, 37000u);
        EXPECT_LE(invalid, 41000u);
        auto [lo, hi] = valid_range(f);
        EXPECT_GE(lo, 955.0f);
        EXPECT_LE(hi, 2702.0f);
    }
}

TEST(BagReader, ReadsSyntheticBagsWithAndWithoutLz4) {
    std::string dir = temp_dir("bag");
    for (bool lz4 : {false, true}) {
        std::string path = dir + (lz4 ? "/l.bag" : "/n.bag");
        write_text(path, testing::make_bag(8, 6, 3, 1200, lz4));
        BagRecording rec = read_bag(path);
        ASSERT_EQ(rec.frames.size(), 3u);
        EXPECT_EQ(rec.frames[2].width, 8);
        EXPECT_FLOAT_EQ(rec.frames[2].at(3, 3), 1202.0f);
        EXPECT_FLOAT_EQ(rec.frames[0].at(0, 0), 0.0f);
        EXPECT_DOUBLE_EQ(rec.intrinsics.fx, 400.0);
        EXPECT_DOUBLE_EQ(rec.intrinsics.fy, 401.0);
        EXPECT_DOUBLE_EQ(rec.intrinsics.cx, 4.0);
        EXPECT_DOUBLE_EQ(rec.intrinsics.baseline_mm, 50.0);
        EXPECT_TRUE(rec.depth_units_from_file);
        EXPECT_EQ(rec.compressions[0], lz4 ? "lz4" : "none");
        EXPECT_EQ(read_bag(path, 2).frames.size(), 2u);
    }
}

TEST(BagReader, RejectsTruncatedAndCorruptBags) {
    std::string dir = temp_dir("badbag");
    std::string bag = testing::make_bag(8, 6, 2, 1000, true);
    write_text(dir + "/t.bag", bag.substr(0, bag.size() - 50));
    EXPECT_THROW(read_bag(dir + "/t.bag"), FormatError);
    std::string corrupt = bag;
    std::size_t magic = corrupt.find("\x04\x22\x4d\x18");  // the LZ4 frame magic
    ASSERT_NE(magic, std::string::npos);
    corrupt[magic + 1] ^= 0x5A;
    write_text(dir + "/c.bag", corrupt);
    EXPECT_THROW(read_bag(dir + "/c.bag"), InputError);
    write_text(dir + "/m.bag", "#ROSBAG V1.2\n");
    EXPECT_THROW(read_bag(dir + "/m.bag"), FormatError);
}

TEST(RealFiles, RealsenseBagMatchesSourceFacts) {
    const std::string rel = "sensor-realsense-d435-bag/single_depth_color_640x480.bag";
    FLOORSCAN_REQUIRE_SHARED(rel);
    BagRecording rec = read_bag(shared_data(rel));
    EXPECT_EQ(rec.chunks, 2);
    EXPECT_EQ(rec.compressions, (std::vector<std::string>{"lz4", "lz4"}));
    EXPECT_EQ(rec.device, "Intel RealSense D435");
    EXPECT_EQ(rec.depth_topic, "/device_0/sensor_0/Depth_0/image/data");
    EXPECT_EQ(rec.encoding, "mono16");
    ASSERT_EQ(rec.frames.size(), 2u);
    EXPECT_NEAR(rec.depth_units_m, 0.001, 1e-9);
    EXPECT_NEAR(rec.intrinsics.baseline_mm, 50.17, 1e-3);
    EXPECT_NEAR(rec.intrinsics.fx, 390.431, 1e-3);
    EXPECT_NEAR(rec.intrinsics.fy, 390.431, 1e-3);
    EXPECT_NEAR(rec.intrinsics.cx, 331.388, 1e-3);
    EXPECT_NEAR(rec.intrinsics.cy, 242.187, 1e-3);
    const DepthFrame& f = rec.frames[0];
    EXPECT_EQ(f.width, 640);
    EXPECT_EQ(f.height, 480);
    EXPECT_EQ(f.valid_pixels(), 286520u);
    auto [lo, hi] = valid_range(f);
    EXPECT_NEAR(lo, 341.0, 1e-3);
    EXPECT_NEAR(hi, 3182.0, 1e-3);
    EXPECT_NEAR(median_valid(f), 1471.0, 1e-3);
}

// Writes the tiny fuzz seeds and checks that each is accepted by its reader. With
// FLOORSCAN_WRITE_FUZZ_SEEDS=1 they go to fuzz/corpus/<target>/ (committed), else to a temp dir.
TEST(FuzzSeeds, AreValidInputs) {
    namespace fs = std::filesystem;
    bool commit = std::getenv("FLOORSCAN_WRITE_FUZZ_SEEDS") != nullptr;
    std::string root =
        commit ? floorscan::testing::source_dir() + "/fuzz/corpus" : temp_dir("seeds");
    auto dir = [&](const std::string& target) {
        fs::create_directories(root + "/" + target);
        return root + "/" + target + "/";
    };
    write_text(dir("bag_fuzz") + "none.bag", testing::make_bag(4, 3, 2, 1000, false));
    write_text(dir("bag_fuzz") + "lz4.bag", testing::make_bag(4, 3, 2, 1000, true));
    EXPECT_EQ(read_bag(root + "/bag_fuzz/lz4.bag").frames.size(), 2u);
    DepthFrame f;
    f.width = 3;
    f.height = 2;
    f.mm = {0, 1000, 1001, 999, 2000, 65535};
    write_png_frame(dir("depth_png_fuzz") + "small.png", f);
    EXPECT_EQ(read_png_frame(root + "/depth_png_fuzz/small.png").mm, f.mm);
    std::vector<std::uint16_t> u = {0, 1000, 1500, 2000};
    write_text(dir("npy_fuzz") + "u2.npy",
               npy("<u2", 2, 2, std::string(reinterpret_cast<char*>(u.data()), 8)));
    std::vector<float> fl = {1.5f, 0.0f};
    write_text(dir("npy_fuzz") + "f4.npy",
               npy("<f4", 1, 2, std::string(reinterpret_cast<char*>(fl.data()), 8)));
    EXPECT_EQ(read_npy_frame(root + "/npy_fuzz/u2.npy").valid_pixels(), 3u);
    write_text(dir("depth_csv_fuzz") + "a.csv", "1000,1001,0\n999,,1002.5\n");
    write_text(dir("depth_csv_fuzz") + "b.tsv", "1\t2\n3\t4\n");
    EXPECT_EQ(read_csv_frame(root + "/depth_csv_fuzz/a.csv").valid_pixels(), 4u);
}

}  // namespace
}  // namespace floorscan::depth
