#include "floorscan/cloud/voxel.h"

#include <gtest/gtest.h>

#include <random>

#include "floorscan/core/error.h"

namespace floorscan::cloud {
namespace {

TEST(Voxel, CentroidPerVoxel) {
    PointCloud c;
    c.positions = {Vec3f(0.1f, 0.1f, 0.1f), Vec3f(0.3f, 0.3f, 0.3f), Vec3f(1.5f, 0.5f, 0.5f),
                   Vec3f(-0.5f, 0.5f, 0.5f)};
    c.intensities = {1, 3, 5, 7};
    c.colors = {Rgb8{0, 0, 0}, Rgb8{100, 200, 50}, Rgb8{1, 2, 3}, Rgb8{9, 9, 9}};
    PointCloud d = voxel_downsample(c, 1.0);
    ASSERT_EQ(d.size(), 3u);
    EXPECT_TRUE(d.consistent());
    EXPECT_NEAR(d.positions[0].x(), 0.2f, 1e-6f);
    EXPECT_NEAR(d.intensities[0], 2.0f, 1e-6f);
    EXPECT_EQ(d.colors[0][0], 50);
    EXPECT_EQ(d.colors[0][1], 100);
    EXPECT_NEAR(d.positions[2].x(), -0.5f, 1e-6f);  // negative side: floor, not truncation
}

TEST(Voxel, StreamingEqualsInMemoryAndBoundsMemory) {
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> u(0.0f, 4.0f);
    PointCloud all;
    for (int i = 0; i < 200000; ++i) all.positions.emplace_back(u(rng), u(rng), u(rng));
    PointCloud whole = voxel_downsample(all, 0.5);
    EXPECT_EQ(whole.size(), 512u);
    VoxelSink sink(0.5);
    for (std::size_t start = 0; start < all.size(); start += 7000) {
        PointCloud chunk;
        for (std::size_t i = start; i < std::min(all.size(), start + 7000); ++i) {
            chunk.positions.push_back(all.positions[i]);
        }
        sink.consume(chunk);
    }
    EXPECT_EQ(sink.grid().voxels(), 512u);
    EXPECT_EQ(sink.grid().points_added(), all.size());
    PointCloud streamed = sink.grid().take();
    ASSERT_EQ(streamed.size(), whole.size());
    for (std::size_t i = 0; i < whole.size(); ++i) {
        EXPECT_NEAR((streamed.positions[i] - whole.positions[i]).norm(), 0.0f, 1e-5f);
    }
}

TEST(Voxel, OriginIsHonouredAndNormalsRenormalised) {
    PointCloud c;
    c.origin = Vec3d(1000.0, 0, 0);
    c.positions = {Vec3f(0.2f, 0, 0), Vec3f(0.4f, 0, 0)};
    c.normals = {Vec3f(1, 0, 0), Vec3f(0, 1, 0)};
    PointCloud d = voxel_downsample(c, 1.0);
    ASSERT_EQ(d.size(), 1u);
    EXPECT_EQ(d.origin.x(), 1000.0);
    EXPECT_NEAR(d.positions[0].x(), 0.3f, 1e-6f);
    EXPECT_NEAR(d.normals[0].norm(), 1.0f, 1e-5f);
    EXPECT_THROW(voxel_downsample(c, 0.0), UsageError);
}

}  // namespace
}  // namespace floorscan::cloud
