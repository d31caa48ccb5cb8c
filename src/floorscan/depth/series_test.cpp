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
    EXPECT_FALSE(distance_from_name("depth.csv").has_value());
    EXPECT_FALSE(distance_from_name("a_b_c.csv").has_value());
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
    std::string dir2 = temp_dir("empty");
    write_text(dir2 + "/k_1000_0.csv", "0,0\n0,0\n");
    auto s2 = discover_series(dir2, {});
    try {
        for_each_frame(s2[0], {}, [](const DepthFrame&) {});
        FAIL() << "frame without valid pixels accepted";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("k_1000_0.csv"), std::string::npos);
        EXPECT_NE(std::string(e.what()).find("no valid pixels"), std::string::npos);
    }
    std::string dir3 = temp_dir("noname");
    write_text(dir3 + "/frame.csv", "1\n");
    EXPECT_THROW(discover_series(dir3, {}), UsageError);
    InputOptions opt;
    opt.distance_mm = 900;
    EXPECT_EQ(discover_series(dir3 + "/frame.csv", opt)[0].distance_mm, 900.0);
    EXPECT_THROW(discover_series(dir3 + "/none", {}), InputError);
}

}  // namespace
}  // namespace floorscan::depth
