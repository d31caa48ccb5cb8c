#include "floorscan/sensor/resolution.h"

#include <gtest/gtest.h>

#include <cmath>

#include "floorscan/core/error.h"
#include "floorscan/sensor/analysis.h"
#include "floorscan/sensor/room.h"
#include "floorscan/sensor/simulate.h"
#include "support/test_support.h"

namespace floorscan::sensor {
namespace {

TEST(Resolution, MeasuresKnownOffsetsOnASyntheticImage) {
    const int w = 20, h = 10;
    std::vector<float> img(w * h, 2000.0f);
    for (int y = 4; y < 8; ++y) {
        for (int x = 2; x < 6; ++x) img[y * w + x] = 1950.0f;    // 50 mm box
        for (int x = 10; x < 14; ++x) img[y * w + x] = 1905.0f;  // 100 mm box, measured 95
    }
    img[5 * w + 3] = NAN;  // a hole inside the first box
    ResolutionSpec spec;
    spec.wall = Region{"wall", 0, 0, w, 3, 0};
    spec.regions = {{"a", 2, 4, 6, 8, 50}, {"b", 10, 4, 14, 8, 100}, {"p", 11, 5, 12, 6, 100}};
    auto r = measure_resolution(img, w, h, spec);
    EXPECT_TRUE(r.wall_from_region);
    EXPECT_DOUBLE_EQ(r.wall_depth_mm, 2000.0);
    EXPECT_DOUBLE_EQ(r.regions[0].measured_offset_mm, 50.0);
    EXPECT_DOUBLE_EQ(r.regions[0].valid_pct, 100.0 * 15 / 16);
    EXPECT_DOUBLE_EQ(r.regions[1].error_mm, -5.0);
    EXPECT_DOUBLE_EQ(r.regions[2].measured_offset_mm, 95.0);
    EXPECT_DOUBLE_EQ(r.mean_abs_error_mm, 10.0 / 3);
    spec.regions.push_back({"out", 30, 0, 31, 1, 5});
    EXPECT_THROW(measure_resolution(img, w, h, spec), InputError);
}

// A region the sensor does not see (no valid pixel) is NA, left out of the averages, counted.
TEST(Resolution, UnseenRegionsAreNaAndErrorsArePercentOfTheObjectDistance) {
    const int w = 20, h = 10;
    std::vector<float> img(w * h, 2000.0f);
    for (int y = 4; y < 8; ++y) {
        for (int x = 2; x < 6; ++x) img[y * w + x] = 1948.0f;  // 50 mm box, measured 52
        for (int x = 10; x < 14; ++x) img[y * w + x] = NAN;    // 100 mm box: nothing returned
    }
    ResolutionSpec spec;
    spec.wall_distance_mm = 2000;
    spec.regions = {{"a", 2, 4, 6, 8, 50}, {"b", 10, 4, 14, 8, 100}};
    auto r = measure_resolution(img, w, h, spec);
    EXPECT_TRUE(r.regions[0].seen());
    EXPECT_FALSE(r.regions[1].seen());
    EXPECT_TRUE(std::isnan(r.regions[1].error_mm));
    EXPECT_EQ(r.missing, 1);
    EXPECT_DOUBLE_EQ(r.regions[0].true_distance_mm, 1950.0);
    EXPECT_DOUBLE_EQ(r.regions[0].error_pct, 100.0 * 2 / 1950);
    EXPECT_DOUBLE_EQ(r.mean_abs_error_mm, 2.0);
    EXPECT_DOUBLE_EQ(r.mean_abs_error_pct, 100.0 * 2 / 1950);
}

TEST(Resolution, SimulatedSceneRecoversTheBoxOffsets) {
    std::string dir = floorscan::testing::temp_dir("scene");
    SimulateOptions sim;
    sim.model = "realsense_d435";
    sim.distances_mm = {1000};
    sim.frames = 10;
    sim.width = 120;
    sim.height = 90;
    simulate_recording(dir, sim);
    auto spec = read_resolution_spec(dir + "/scene/regions.json");
    ASSERT_EQ(spec.regions.size(), 5u);
    auto reports = analyze_input(dir + "/scene", {}, AnalysisOptions{}, Thresholds{}, true);
    ASSERT_EQ(reports.size(), 1u);
    const auto& d = reports[0].distances[0];
    auto r = measure_resolution(d.mean_image, d.width, d.height, spec);
    for (const auto& region : r.regions) {
        // sigma at 1 m is 3.8 mm; the median of about 10 x 270 samples is within 1 mm.
        EXPECT_NEAR(region.measured_offset_mm, region.true_offset_mm, 1.0) << region.label;
    }
    EXPECT_LT(r.mean_abs_error_mm, 1.0);
}

TEST(Resolution, RejectsBadRegionFiles) {
    std::string dir = floorscan::testing::temp_dir("badregions");
    floorscan::testing::write_text(
        dir + "/a.json",
        R"({"regions":[{"x0":1,"y0":1,"x1":0,"y1":2,"offset_mm":5}],"wall_distance_mm":1000})");
    EXPECT_THROW(read_resolution_spec(dir + "/a.json"), FormatError);
    floorscan::testing::write_text(dir + "/b.json", R"({"regions":[{"x":1,"y":1,"offset_mm":5}]})");
    EXPECT_THROW(read_resolution_spec(dir + "/b.json"), FormatError);
    floorscan::testing::write_text(dir + "/c.json", "{");
    EXPECT_THROW(read_resolution_spec(dir + "/c.json"), FormatError);
}

TEST(Room, DimensionErrorsAgainstTheTape) {
    auto c = check_room({4.02, 3.05, 2.48}, {3.00, 4.00, 2.50});  // width/length swapped on purpose
    EXPECT_NEAR(c.dims[0].error_m, 0.05, 1e-12);
    EXPECT_NEAR(c.dims[1].error_m, 0.02, 1e-12);
    EXPECT_NEAR(c.dims[2].error_pct, -0.8, 1e-9);
    EXPECT_NEAR(c.max_abs_error_m, 0.05, 1e-12);
    EXPECT_NEAR(c.mean_abs_error_pct, (5.0 / 3 + 0.5 + 0.8) / 3, 1e-9);
    auto no_height = check_room({4, 3, 0}, {4, 3, 2.5});
    EXPECT_FALSE(no_height.dims[2].compared);
    EXPECT_THROW(check_room({4, 3, 0}, {0, 3, 0}), UsageError);
}

}  // namespace
}  // namespace floorscan::sensor
