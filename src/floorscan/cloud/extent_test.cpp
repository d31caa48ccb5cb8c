#include "floorscan/cloud/extent.h"

#include <gtest/gtest.h>

#include <random>

#include "floorscan/core/error.h"

namespace floorscan::cloud {
namespace {

// A 4 x 5 m room's floor and walls at about 2 cm spacing.
PointCloud room(std::mt19937& rng) {
    PointCloud c;
    std::uniform_real_distribution<float> u(0.f, 1.f);
    for (int i = 0; i < 60000; ++i) c.positions.emplace_back(4 * u(rng), 5 * u(rng), 0.f);
    for (int i = 0; i < 20000; ++i) {
        c.positions.emplace_back(4 * u(rng), 0.f, 2.5f * u(rng));
        c.positions.emplace_back(0.f, 5 * u(rng), 2.5f * u(rng));
    }
    return c;
}

TEST(DenseExtent, FarClustersOfAFewPointsAreLeftOut) {
    std::mt19937 rng(1);
    PointCloud c = room(rng);
    std::uniform_real_distribution<float> u(0.f, 0.1f);
    for (const Vec2d& at : {Vec2d(1000, 0), Vec2d(-1000, 3), Vec2d(2, 1000), Vec2d(700, -700)}) {
        for (int i = 0; i < 30; ++i)
            c.positions.emplace_back(at.x() + u(rng), at.y() + u(rng), 1.f + u(rng));
    }
    // A few returns 10 m out (through a window, a single-position scan's far wall) stay in.
    for (int i = 0; i < 30; ++i) c.positions.emplace_back(14.f + u(rng), 2.f + u(rng), 1.f);
    const Extent2 e = dense_extent(c);
    // The bounds of the points that stay, to the point (images add their own margin).
    EXPECT_NEAR(e.min.x(), 0.0, 1e-3);
    EXPECT_NEAR(e.max.x(), 14.1, 1e-2);
    EXPECT_NEAR(e.min.y(), 0.0, 1e-3);
    EXPECT_NEAR(e.max.y(), 5.0, 1e-3);
    EXPECT_EQ(e.points_outside, 120u);
}

TEST(DenseExtent, APartWithAShareOfThePointsStays) {
    std::mt19937 rng(2);
    PointCloud c = room(rng);
    PointCloud wing = room(rng);
    for (auto& p : wing.positions) p.x() += 30;  // a second room 26 m away, as many points
    c.positions.insert(c.positions.end(), wing.positions.begin(), wing.positions.end());
    const Extent2 e = dense_extent(c);
    EXPECT_NEAR(e.max.x(), 34.0, 1e-3);
    EXPECT_EQ(e.points_outside, 0u);
}

TEST(DenseExtent, SparseScansKeepAllTheirPoints) {
    PointCloud c;
    for (int i = 0; i < 50; ++i) c.positions.emplace_back(0.7f * i, 0.3f * i, 0.f);
    const Extent2 e = dense_extent(c);
    EXPECT_NEAR(e.min.x(), 0.0, 1e-6);
    EXPECT_NEAR(e.max.x(), 0.7 * 49, 1e-4);
    EXPECT_EQ(e.points_inside, 50u);
}

TEST(RasterExtent, BeyondTheCapIsAProcessingErrorOfTheWallsStage) {
    std::mt19937 rng(3);
    PointCloud c = room(rng);
    PointCloud far = room(rng);
    for (auto& p : far.positions) p += Vec3f(900, 900, 0);  // two buildings 1.3 km apart
    c.positions.insert(c.positions.end(), far.positions.begin(), far.positions.end());
    ExtentOptions options;
    try {
        raster_extent(c, options, 0.02);
        FAIL() << "a 900 m wide image at 2 cm was accepted";
    } catch (const ProcessingError& e) {
        EXPECT_EQ(e.stage(), "walls");
        EXPECT_NE(std::string(e.what()).find("M cells"), std::string::npos) << e.what();
    }
    options.max_raster_cells = 2e9;
    EXPECT_NO_THROW(raster_extent(c, options, 0.1));
}

TEST(DenseExtent, NonFiniteAndEmptyClouds) {
    PointCloud c;
    EXPECT_EQ(dense_extent(c).points_inside, 0u);
    c.positions.emplace_back(std::numeric_limits<float>::infinity(), 0.f, 0.f);
    c.positions.emplace_back(1e30f, -1e30f, 0.f);
    const Extent2 e = dense_extent(c);
    EXPECT_EQ(e.points_inside, 1u);
}

}  // namespace
}  // namespace floorscan::cloud
