#include "floorscan/cloud/level.h"

#include <gtest/gtest.h>

#include "floorscan/cloud/normals.h"
#include "floorscan/cloud/synthetic.h"
#include "floorscan/cloud/voxel.h"
#include "floorscan/core/error.h"

namespace floorscan::cloud {
namespace {

TEST(Level, CorrectsASmallTiltAndFindsFloorAndCeiling) {
    SyntheticScene scene;
    scene.rooms = {rectangle(0, 0, 4, 3)};
    scene.tilt_deg = 2.5;
    scene.floor_z = 0.3;
    scene.ceiling_z = 2.8;
    PointCloud cloud = voxel_downsample(make_synthetic_scan(scene), 0.02);
    estimate_normals(cloud);
    LevelResult result = level_cloud(cloud);
    EXPECT_NEAR(result.tilt_deg, 2.5, 0.1);
    ASSERT_EQ(result.storeys.size(), 1u);
    EXPECT_NEAR(result.storeys[0].ceiling_z - result.storeys[0].floor_z, 2.5, 0.02);
    // The floor is flat afterwards: its points share one height.
    double lo = 1e9, hi = -1e9;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        double z = cloud.positions[i].z();
        if (std::abs(z - result.storeys[0].floor_z) < 0.1 &&
            std::abs(cloud.normals[i].z()) > 0.95) {
            lo = std::min(lo, z);
            hi = std::max(hi, z);
        }
    }
    EXPECT_LT(hi - lo, 0.04);
}

TEST(Level, SplitsTwoStoreysAtTheSlab) {
    SyntheticScene lower;
    lower.rooms = {rectangle(0, 0, 5, 4)};
    lower.ceiling_z = 2.5;
    SyntheticScene upper = lower;
    upper.floor_z = 2.75;
    upper.ceiling_z = 5.2;
    upper.seed = 2;
    PointCloud cloud = make_synthetic_scan(lower);
    PointCloud top = make_synthetic_scan(upper);
    cloud.positions.insert(cloud.positions.end(), top.positions.begin(), top.positions.end());
    cloud = voxel_downsample(cloud, 0.02);
    estimate_normals(cloud);
    LevelResult result = level_cloud(cloud);
    ASSERT_EQ(result.storeys.size(), 2u);
    EXPECT_NEAR(result.storeys[0].floor_z, 0.0, 0.02);
    EXPECT_NEAR(result.storeys[0].ceiling_z, 2.5, 0.02);
    EXPECT_NEAR(result.storeys[1].floor_z, 2.75, 0.02);
    EXPECT_NEAR(result.storeys[1].ceiling_z, 5.2, 0.02);
}

// A 5 x 4 m room whose ceiling rises from 2.2 m (y = 0) to 3.2 m (y = 4), sampled every 2 cm
// on a grid: the storey spans the whole slope, so that the wall band sits below its low end.
TEST(Level, SlopedCeilingSpansItsLowAndHighEnds) {
    PointCloud cloud;
    const float step = 0.02f;
    auto ceiling = [](float y) { return 2.2f + 0.25f * y; };
    for (float x = 0; x <= 5.0f; x += step) {
        for (float y = 0; y <= 4.0f; y += step) {
            cloud.positions.emplace_back(x, y, 0.0f);
            cloud.positions.emplace_back(x, y, ceiling(y));
        }
    }
    for (float t = 0; t <= 5.0f; t += step) {
        for (float z = 0; z <= 3.2f; z += step) {
            if (z <= ceiling(0)) cloud.positions.emplace_back(t, 0.0f, z);
            if (z <= ceiling(4)) cloud.positions.emplace_back(t, 4.0f, z);
            if (t <= 4.0f && z <= ceiling(t)) {
                cloud.positions.emplace_back(0.0f, t, z);
                cloud.positions.emplace_back(5.0f, t, z);
            }
        }
    }
    // One fit per point: with shared fits the normals differ only at the edges of this exact
    // grid, yet the median below moves by 0.23 m (the slope of 14 degrees sits just inside the
    // 15 degree tolerance, and its height histogram is flat); a known fragility of level_cloud.
    NormalOptions per_point;
    per_point.share_cube = 0;
    estimate_normals(cloud, per_point);
    LevelResult result = level_cloud(cloud);
    ASSERT_EQ(result.storeys.size(), 1u);
    const Storey& s = result.storeys[0];
    EXPECT_NEAR(s.floor_z, 0.0, 0.01);
    EXPECT_NEAR(s.ceiling_low_z, 2.25, 0.05);
    EXPECT_NEAR(s.ceiling_z, 2.7, 0.05);
    EXPECT_NEAR(s.ceiling_high_z, 3.18, 0.05);
}

TEST(Level, NoHorizontalSurfaceIsAnError) {
    PointCloud cloud;
    for (int i = 0; i < 5000; ++i)
        cloud.positions.emplace_back((i % 100) * 0.02f, 0.0f, (i / 100) * 0.02f);
    estimate_normals(cloud);
    EXPECT_THROW(level_cloud(cloud), Error);
}

// Rooms are 2-4.5 m high: a hall or a storey read from a table top is planned, and reported.
TEST(Level, CeilingsOutsideTheUsualRangeAreReported) {
    const LevelOptions options;
    Storey storey;
    storey.floor_z = 10.0;
    storey.ceiling_z = 12.6;
    EXPECT_EQ(unusual_ceiling(storey, options), "");
    storey.ceiling_z = 17.0;
    EXPECT_NE(unusual_ceiling(storey, options).find("7.00 m above the floor"), std::string::npos);
    EXPECT_NE(unusual_ceiling(storey, options).find("a hall"), std::string::npos);
    storey.ceiling_z = 11.2;
    EXPECT_NE(unusual_ceiling(storey, options).find("furniture tops"), std::string::npos);
    LevelOptions bad;
    bad.usual_ceiling_max_m = 1.0;
    EXPECT_THROW(bad.validate(), UsageError);
}

}  // namespace
}  // namespace floorscan::cloud
