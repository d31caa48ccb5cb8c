#include "floorscan/depth/series.h"

#include <gtest/gtest.h>

#include "floorscan/core/error.h"
#include "support/test_support.h"

namespace floorscan::depth {
namespace {

using floorscan::testing::temp_dir;
using floorscan::testing::write_text;

TEST(Series, GroupsByTheSecondTokenOfTheName) {
    EXPECT_EQ(distance_from_name("/x/kinect_1500_07.csv"), 1500.0);
    EXPECT_EQ(distance_from_name("kinect_750.5_1.csv"), 750.5);
    EXPECT_EQ(distance_from_name("d435_800mm.bag"), 800.0);
    EXPECT_EQ(distance_from_name("kv2_12_3.png"), 12.0);  // two digits: a distance (then warned)
    EXPECT_FALSE(distance_from_name("depth.csv").has_value());
    EXPECT_FALSE(distance_from_name("a_b_c.csv").has_value());
    // A frame number is not a distance: leading zeros, one digit, no sensor token.
    EXPECT_FALSE(distance_from_name("depth_005.csv").has_value());
    EXPECT_FALSE(distance_from_name("wall_5_01.csv").has_value());
    EXPECT_FALSE(distance_from_name("1500_07.csv").has_value());
    EXPECT_FALSE(distance_from_name("_1500_07.csv").has_value());
    EXPECT_FALSE(distance_from_name("k_15e2_0.csv").has_value());
    EXPECT_FALSE(distance_from_name("k_1500.x_0.csv").has_value());
    std::string dir = temp_dir("names");
    for (int d : {1000, 2000}) {
        for (int i = 0; i < 3; ++i) {
            write_text(dir + "/kinect_" + std::to_string(d) + "_" + std::to_string(i) + ".csv",
                       "1,2\n3,4\n");
        }
    }
    write_text(dir + "/notes.md", "ignored");
    auto series = discover_series(dir, {});
    ASSERT_EQ(series.size(), 2u);
    EXPECT_EQ(series[0].distance_mm, 1000.0);
    EXPECT_EQ(series[1].files.size(), 3u);
    EXPECT_EQ(series[1].sensor, "kinect");
    std::size_t frames = 0;
    for_each_frame(series[0], {}, [&](const DepthFrame& f) {
        EXPECT_EQ(f.width, 2);
        ++frames;
    });
    EXPECT_EQ(frames, 3u);
}

TEST(Series, ReadsJsonAndCsvManifestsWithIntrinsics) {
    std::string dir = temp_dir("manifest");
    write_text(dir + "/a.csv", "1,2\n3,4\n");
    write_text(dir + "/b.csv", "1,2\n3,4\n");
    write_text(
        dir + "/manifest.json",
        R"({"frames":[{"file":"a.csv","distance_mm":800,"sensor":"d435","fx":400,"fy":401,)"
        R"("cx":1,"cy":1,"baseline_mm":50},{"file":"b.csv","distance_mm":1600,"sensor":"d435"}]})");
    auto series = discover_series(dir, {});
    ASSERT_EQ(series.size(), 2u);
    EXPECT_EQ(series[0].sensor, "d435");
    ASSERT_TRUE(series[0].intrinsics.has_value());
    EXPECT_EQ(series[0].intrinsics->fy, 401.0);
    EXPECT_EQ(series[0].intrinsics->baseline_mm, 50.0);
    EXPECT_FALSE(series[1].intrinsics.has_value());
    std::string csv_dir = temp_dir("manifestcsv");
    write_text(csv_dir + "/a.csv", "1,2\n3,4\n");
    write_text(csv_dir + "/list.csv", "file,distance_mm,sensor,depth_scale\na.csv,1200,k1,0.2\n");
    InputOptions opt;
    opt.manifest = csv_dir + "/list.csv";
    auto s2 = discover_series(csv_dir, opt);
    ASSERT_EQ(s2.size(), 1u);
    EXPECT_EQ(s2[0].distance_mm, 1200.0);
    float last = 0;
    for_each_frame(s2[0], opt, [&](const DepthFrame& f) { last = f.at(1, 1); });
    EXPECT_FLOAT_EQ(last, 0.8f);  // 4 stored units x 0.2 mm per unit
    write_text(csv_dir + "/bad.csv", "file,distance_mm\na.csv,far\n");
    opt.manifest = csv_dir + "/bad.csv";
    EXPECT_THROW(discover_series(csv_dir, opt), FormatError);
}

TEST(Series, BadFramesGiveErrorsNamingTheFile) {
    std::string dir = temp_dir("bad");
    write_text(dir + "/k_1000_0.csv", "1,2\n3,4\n");
    write_text(dir + "/k_1000_1.csv", "1,2,3\n3,4,5\n");
    auto series = discover_series(dir, {});
    try {
        for_each_frame(series[0], {}, [](const DepthFrame&) {});
        FAIL() << "mixed resolutions accepted";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("k_1000_1.csv"), std::string::npos);
        EXPECT_NE(std::string(e.what()).find("mixed resolutions"), std::string::npos);
    }
    // A frame without any valid pixel is handed on (it counts as 0 % fill), not refused.
    std::string dir2 = temp_dir("empty");
    write_text(dir2 + "/k_1000_0.csv", "0,0\n0,0\n");
    auto s2 = discover_series(dir2, {});
    std::size_t empty = 0;
    for_each_frame(s2[0], {}, [&](const DepthFrame& f) { empty += f.valid_pixels() == 0; });
    EXPECT_EQ(empty, 1u);
    std::string dir3 = temp_dir("noname");
    write_text(dir3 + "/frame.csv", "1\n");
    EXPECT_THROW(discover_series(dir3, {}), InputError);
    InputOptions opt;
    opt.distance_mm = 900;
    EXPECT_EQ(discover_series(dir3 + "/frame.csv", opt)[0].distance_mm, 900.0);
    EXPECT_THROW(discover_series(dir3 + "/none", {}), InputError);
}

TEST(Series, DistancesCsvGivesDistancesByPatternAndNamesTheUnmatchedFile) {
    std::string dir = temp_dir("distances");
    for (int i = 0; i < 3; ++i) {
        write_text(dir + "/depth_00" + std::to_string(i) + ".csv", "1,2\n3,4\n");
        write_text(dir + "/far_00" + std::to_string(i) + ".csv", "1,2\n3,4\n");
    }
    write_text(dir + "/distances.csv",
               "file,distance_mm,sensor\ndepth_*.csv,1500,kinect\nfar_00?.csv,2500.5,kinect\n");
    auto series = discover_series(dir, {});
    ASSERT_EQ(series.size(), 2u);
    EXPECT_EQ(series[0].distance_mm, 1500.0);
    EXPECT_EQ(series[0].sensor, "kinect");
    EXPECT_EQ(series[0].files.size(), 3u);
    EXPECT_EQ(series[1].distance_mm, 2500.5);
    write_text(dir + "/other_001.csv", "1,2\n3,4\n");
    try {
        discover_series(dir, {});
        FAIL() << "a frame without a distance was accepted";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("other_001.csv"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("distances.csv"), std::string::npos) << e.what();
    }
    write_text(dir + "/distances.csv", "file,distance_mm\ndepth_*.csv,near\n");
    try {
        discover_series(dir, {});
        FAIL() << "a bad distance was accepted";
    } catch (const FormatError& e) {
        EXPECT_EQ(e.position(), "line 2");
    }
}

// Values scaled from float metres or float32 depth units come out as the whole millimetres they
// encode, and the unit is stated.
TEST(Series, FramesAreSnappedToTheirDepthUnit) {
    std::string dir = temp_dir("units");
    write_text(dir + "/k_2000_0.csv", "2.012999963760375977e+00 2.0240001678466797\n0 2.0\n");
    write_text(dir + "/k_2000_1.csv", "2.013 2.024\n0 2.001\n");
    InputOptions opt;
    opt.read.value_scale = 1000;
    auto series = discover_series(dir, opt);
    std::vector<DepthFrame> frames;
    for_each_frame(series[0], opt, [&](const DepthFrame& f) { frames.push_back(f); });
    ASSERT_EQ(frames.size(), 2u);
    EXPECT_EQ(frames[0].mm, (std::vector<float>{2013, 2024, 0, 2000}));
    EXPECT_EQ(frames[0].unit_mm, 1.0);
    EXPECT_EQ(frames[1].mm, (std::vector<float>{2013, 2024, 0, 2001}));
    DepthFrame tum;
    tum.mm = {2400.2f, 2415.0f, 0.0f, 1464.4f};
    EXPECT_DOUBLE_EQ(detect_depth_unit(tum, 0.2), 0.2);
    EXPECT_DOUBLE_EQ(detect_depth_unit(tum, 0.0), 0.2);
    DepthFrame noisy;
    for (int i = 0; i < 100; ++i) noisy.mm.push_back(1000.0f + 0.0137f * i * i);
    EXPECT_EQ(detect_depth_unit(noisy, 1.0), 0.0);
    EXPECT_EQ(decimal_from_float(0.001f), 0.001);
}

}  // namespace
}  // namespace floorscan::depth
