#include "floorscan/cloud/voxel.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <map>
#include <random>
#include <thread>
#include <tuple>

#include "floorscan/core/error.h"

namespace floorscan::cloud {
namespace {

// The definition, plainly: a map from voxel coordinates to sums, in order of first occupation.
PointCloud reference_downsample(const PointCloud& cloud, double voxel) {
    std::map<std::tuple<std::int64_t, std::int64_t, std::int64_t>, std::size_t> slot;
    std::vector<Vec3d> sum;
    std::vector<std::array<double, 3>> normal;
    std::vector<double> intensity;
    std::vector<double> count;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        const Vec3f& p = cloud.positions[i];
        if (!p.allFinite()) continue;
        Vec3d local = p.cast<double>();
        Vec3d abs = local + cloud.origin;
        Vec3d f = abs * (1.0 / voxel);
        auto key = std::make_tuple(static_cast<std::int64_t>(std::floor(f.x())),
                                   static_cast<std::int64_t>(std::floor(f.y())),
                                   static_cast<std::int64_t>(std::floor(f.z())));
        auto [it, fresh] = slot.emplace(key, sum.size());
        if (fresh) {
            sum.emplace_back(Vec3d::Zero());
            normal.push_back({0, 0, 0});
            intensity.push_back(0);
            count.push_back(0);
        }
        std::size_t s = it->second;
        sum[s] += local;
        for (int k = 0; k < 3; ++k) normal[s][k] += cloud.normals[i][k];
        intensity[s] += cloud.intensities[i];
        count[s] += 1;
    }
    PointCloud out;
    out.origin = cloud.origin;
    for (std::size_t s = 0; s < sum.size(); ++s) {
        out.positions.push_back((sum[s] / count[s]).cast<float>());
        Vec3d n(normal[s][0], normal[s][1], normal[s][2]);
        out.normals.push_back(n.norm() > 1e-6 ? Vec3f(n.normalized().cast<float>())
                                              : Vec3f::Zero());
        out.intensities.push_back(static_cast<float>(intensity[s] / count[s]));
    }
    return out;
}

TEST(Voxel, MatchesAPlainMapOnRandomScanLikeInput) {
    // Runs of nearby points (scan lines) and jumps, over negative and positive coordinates, with
    // a few invalid points: enough voxels to grow the table many times.
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> u(-6.0f, 6.0f);
    std::normal_distribution<float> step(0.0f, 0.004f);
    PointCloud c;
    c.origin = Vec3d(2.5, -1.0, 0.25);
    Vec3f p(0, 0, 0);
    for (int i = 0; i < 300000; ++i) {
        if (i % 97 == 0) p = Vec3f(u(rng), u(rng), u(rng) / 3);
        p += Vec3f(step(rng), step(rng), step(rng));
        c.positions.push_back(i % 5003 == 0 ? Vec3f(NAN, 0, 0) : p);
        c.normals.push_back(Vec3f(u(rng), u(rng), u(rng)));
        c.intensities.push_back(u(rng));
    }
    PointCloud expected = reference_downsample(c, 0.02);
    PointCloud got = voxel_downsample(c, 0.02);
    ASSERT_EQ(got.size(), expected.size());
    EXPECT_GT(got.size(), 50000u);
    for (std::size_t i = 0; i < got.size(); ++i) {
        ASSERT_NEAR((got.positions[i] - expected.positions[i]).norm(), 0.0f, 1e-6f) << i;
        ASSERT_NEAR((got.normals[i] - expected.normals[i]).norm(), 0.0f, 1e-4f) << i;
        ASSERT_NEAR(got.intensities[i], expected.intensities[i], 1e-4f) << i;
    }
    // Chunked as a reader delivers it: the same bits.
    VoxelGrid grid(0.02);
    for (std::size_t start = 0; start < c.size(); start += 4099) {
        PointCloud chunk;
        chunk.origin = c.origin;
        for (std::size_t i = start; i < std::min(c.size(), start + 4099); ++i)
            chunk.push_back_from(c, i);
        grid.add(chunk);
    }
    PointCloud streamed = grid.take();
    ASSERT_EQ(streamed.size(), got.size());
    for (std::size_t i = 0; i < got.size(); ++i) ASSERT_EQ(streamed.positions[i], got.positions[i]);
}

TEST(Voxel, ShardsAddedFromSeveralThreadsGiveTheBitsOfOne) {
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> u(-3.0f, 3.0f);
    std::vector<PointCloud> chunks(9);
    for (auto& chunk : chunks) {
        chunk.origin = Vec3d(0.5, 0.25, -2.0);
        for (int i = 0; i < 20000; ++i) {
            chunk.positions.emplace_back(u(rng), u(rng), u(rng) / 4);
            chunk.colors.push_back(Rgb8{static_cast<std::uint8_t>(i % 256), 7, 9});
        }
    }
    VoxelGrid one(0.05);
    for (const auto& chunk : chunks) one.add(chunk);
    const PointCloud expected = one.take();
    for (unsigned shards : {2u, 3u, 5u}) {
        VoxelGrid grid(0.05, shards);
        std::vector<std::thread> threads;
        for (unsigned s = 0; s < shards; ++s) {
            threads.emplace_back([&grid, &chunks, s] {
                for (const auto& chunk : chunks) grid.add_to_shard(s, chunk);
            });
        }
        for (auto& t : threads) t.join();
        EXPECT_EQ(grid.points_added(), 9u * 20000u);
        EXPECT_EQ(grid.voxels(), expected.size());
        const PointCloud got = grid.take();
        ASSERT_EQ(got.size(), expected.size()) << shards << " shards";
        EXPECT_GT(got.size(), 50000u);
        for (std::size_t i = 0; i < got.size(); ++i) {
            ASSERT_EQ(got.positions[i], expected.positions[i]) << shards << " shards, " << i;
            ASSERT_EQ(got.colors[i], expected.colors[i]) << shards << " shards, " << i;
        }
        EXPECT_EQ(got.origin, expected.origin);
    }
}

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
