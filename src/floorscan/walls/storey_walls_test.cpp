#include "floorscan/walls/storey_walls.h"

#include <gtest/gtest.h>

#include <random>

#include "floorscan/cloud/synthetic.h"
#include "floorscan/walls/walls_step_test_support.h"

namespace floorscan::walls {
namespace {

// Vertical points with `per_bin` points in each 1 cm of height from z0 to z1.
void add_heights(VerticalPoints& points, double z0, double z1, int per_bin) {
    for (double z = z0 + 0.005; z < z1; z += 0.01) {
        for (int k = 0; k < per_bin; ++k) points.band_z.push_back(static_cast<float>(z));
    }
}

TEST(SeenBand, StaysUnderTheCeilingWhereTheWallsAreSeenUpToIt) {
    VerticalPoints points;
    add_heights(points, 0.05, 3.2, 10);
    WallOptions options;
    // Floor 0, ceiling 3.2: the band is 2.54-3.14 m.
    EXPECT_NEAR(seen_band_low(points, 0, 3.2, options), 2.54, 1e-9);
}

TEST(SeenBand, ReachesDownToWhereAShortRangeSensorSawTheWalls) {
    // A hall 3.8 m tall scanned close to its walls: the walls are seen up to 2.4 m, above that
    // they hold a few per cent of the points.
    VerticalPoints points;
    add_heights(points, 0.05, 2.4, 20);
    add_heights(points, 2.4, 3.8, 1);
    WallOptions options;
    const double low = seen_band_low(points, 0, 3.8, options);
    // The highest window with 60 % of the best one's points per height: 2.0-2.6 m.
    EXPECT_NEAR(low, 2.0, 0.06);
    // Never below the furniture guard, band_min_above_floor.
    VerticalPoints seen_low;
    add_heights(seen_low, 0.05, 1.0, 20);
    add_heights(seen_low, 1.0, 3.8, 1);
    EXPECT_GE(seen_band_low(seen_low, 0, 3.8, options), options.band_min_above_floor - 1e-9);
}

TEST(SeenBand, TurnedOffByAZeroShare) {
    VerticalPoints points;
    add_heights(points, 0.05, 2.4, 20);
    WallOptions options;
    options.band_min_seen_share = 0;
    // Under a 3.8 m ceiling the band ends at band_max_above_floor_m, 3.4 m.
    EXPECT_NEAR(seen_band_low(points, 0, 3.8, options), 2.8, 1e-9);
}

// A 12 x 8 m hall with a 3.6 m ceiling whose walls were seen up to 2.4 m only (3 % of the
// points above that): the band reaches down below 2.4 m and the four walls are found along
// their whole length.
TEST(SeenBand, FindsTheWallsOfATallHallSeenOnlyLow) {
    cloud::SyntheticScene scene;
    scene.rooms = {cloud::rectangle(0, 0, 12, 8)};
    scene.ceiling_z = 3.6;
    scene.spacing = 0.03;
    const PointCloud full = cloud::make_synthetic_scan(scene);
    PointCloud scan;
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(0, 1);
    for (std::size_t i = 0; i < full.size(); ++i) {
        const double z = full.positions[i].z();
        if (z > 2.4 && z < 3.5 && u(rng) > 0.03) continue;
        scan.push_back_from(full, i);
    }
    const StoreyWalls found = testing::walls_step(scan);
    EXPECT_TRUE(found.band_moved);
    EXPECT_LE(found.band_low_z, 2.05);  // 60 % of the best window: from 2.0 m
    EXPECT_GE(found.band_low_z, 1.4 - 1e-9);
    EXPECT_NEAR(found.band_high_z, 3.4, 0.01);  // 3.4 m above the floor found at about 0
    ASSERT_EQ(found.walls.size(), 4u);
    double length = 0;
    for (const auto& w : found.walls) length += (w.wall.end - w.wall.start).norm();
    // Centre lines: 2 x (12 + 8) m of interior plus the corners to the assumed thickness.
    EXPECT_NEAR(length, 40.0, 1.0);
}

}  // namespace
}  // namespace floorscan::walls
