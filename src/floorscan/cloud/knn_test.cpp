#include "floorscan/cloud/knn.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "floorscan/cloud/spacing.h"

namespace floorscan::cloud {
namespace {

std::vector<Vec3f> random_points(std::size_t n, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(-5.0f, 5.0f);
    std::vector<Vec3f> pts(n);
    for (auto& p : pts) p = Vec3f(u(rng), u(rng), u(rng));
    return pts;
}

TEST(KdTree, KnnMatchesBruteForce) {
    auto pts = random_points(3000, 1);
    KdTree tree(pts);
    ASSERT_EQ(tree.size(), pts.size());
    auto queries = random_points(50, 2);
    for (const auto& q : queries) {
        std::vector<std::pair<float, std::uint32_t>> brute;
        for (std::uint32_t i = 0; i < pts.size(); ++i)
            brute.push_back({(pts[i] - q).squaredNorm(), i});
        std::sort(brute.begin(), brute.end());
        auto nn = tree.knn(q, 7);
        ASSERT_EQ(nn.size(), 7u);
        for (std::size_t k = 0; k < 7; ++k) {
            EXPECT_EQ(nn[k].index, brute[k].second);
            EXPECT_NEAR(nn[k].distance_sq, brute[k].first, 1e-4f);
        }
    }
}

TEST(KdTree, RadiusMatchesBruteForceAndIsSorted) {
    auto pts = random_points(3000, 3);
    KdTree tree(pts);
    Vec3f q(0.5f, -0.25f, 1.0f);
    float r = 1.2f;
    auto hits = tree.radius(q, r);
    std::size_t expected = 0;
    for (const auto& p : pts) expected += (p - q).squaredNorm() < r * r;
    EXPECT_EQ(hits.size(), expected);
    EXPECT_GT(expected, 10u);
    for (std::size_t k = 1; k < hits.size(); ++k) {
        EXPECT_LE(hits[k - 1].distance_sq, hits[k].distance_sq);
    }
    for (const auto& h : hits) EXPECT_LT((pts[h.index] - q).norm(), r + 1e-5f);
}

TEST(KdTree, SmallAndEmptyTrees) {
    std::vector<Vec3f> none;
    KdTree empty(none);
    EXPECT_TRUE(empty.knn(Vec3f::Zero(), 3).empty());
    EXPECT_TRUE(empty.radius(Vec3f::Zero(), 1.0f).empty());
    std::vector<Vec3f> two{Vec3f(0, 0, 0), Vec3f(1, 0, 0)};
    KdTree small(two);
    auto nn = small.knn(Vec3f(0.9f, 0, 0), 5);
    ASSERT_EQ(nn.size(), 2u);
    EXPECT_EQ(nn[0].index, 1u);
}

TEST(Spacing, GridSpacingIsFound) {
    std::vector<Vec3f> grid;
    for (int i = 0; i < 200; ++i) {
        for (int j = 0; j < 200; ++j) grid.emplace_back(0.02f * i, 0.02f * j, 0.0f);
    }
    EXPECT_NEAR(median_spacing(grid), 0.02, 1e-4);
    // Cropped estimate: whole cells of the 40k points, 10k in the tree.
    EXPECT_NEAR(median_spacing(grid, 5000, 10000), 0.02, 1e-4);
    grid.push_back(grid.front());  // duplicates are skipped
    EXPECT_NEAR(median_spacing(grid), 0.02, 1e-4);
    EXPECT_EQ(median_spacing(std::vector<Vec3f>{Vec3f::Zero()}), 0.0);
}

TEST(Spacing, SurfaceSpacingHoldsForIrregularSamples) {
    // 40 k random samples of a 10 x 10 m wall (density 400 per m^2, 5 cm apart): their nearest
    // neighbours lie about half of that apart, the surface each covers is 5 cm square.
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> u(0.0f, 10.0f);
    std::vector<Vec3f> wall;
    for (int i = 0; i < 40000; ++i) wall.emplace_back(u(rng), 0.0f, u(rng));
    EXPECT_NEAR(median_spacing(wall), 0.47 * 0.05, 0.003);
    EXPECT_NEAR(surface_spacing(wall), 0.05, 0.004);
    // A square grid: 0.89 of its pitch.
    std::vector<Vec3f> grid;
    for (int i = 0; i < 100; ++i) {
        for (int j = 0; j < 100; ++j) grid.emplace_back(0.08f * i, 0.08f * j, 0.0f);
    }
    EXPECT_NEAR(surface_spacing(grid), 0.886 * 0.08, 0.004);
    EXPECT_EQ(surface_spacing(std::vector<Vec3f>(5, Vec3f::Zero())), 0.0);
}

}  // namespace
}  // namespace floorscan::cloud
