#include "floorscan/cloud/grid_index.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <tuple>

namespace floorscan::cloud {
namespace {

TEST(GridIndex, RadiusQueriesMatchBruteForceAndCellsAreOrdered) {
    std::mt19937 rng(9);
    // Negative and positive coordinates, a spread along x far wider than along z (so the packed
    // keys give the axes different widths), and repeated points.
    std::uniform_real_distribution<float> ux(-40.0f, 25.0f), uy(-2.0f, 3.0f), uz(-0.3f, 0.2f);
    std::vector<Vec3f> points;
    for (int i = 0; i < 20000; ++i) points.emplace_back(ux(rng), uy(rng), uz(rng));
    for (int i = 0; i < 500; ++i) points.push_back(points[static_cast<std::size_t>(i) * 7]);
    const float cell = 0.25f;
    GridIndex index(points, cell);

    std::size_t total = 0;
    int px = 0, py = 0, pz = 0;
    for (std::uint32_t c = 0; c < index.cells(); ++c) {
        int x, y, z;
        index.cell_coords(c, x, y, z);
        if (c > 0) {
            EXPECT_TRUE(std::tie(px, py, pz) < std::tie(x, y, z)) << "cell " << c;
        }
        px = x;
        py = y;
        pz = z;
        EXPECT_EQ(index.find(x, y, z), c);
        EXPECT_TRUE(std::is_sorted(index.cell_begin(c), index.cell_end(c)));
        total += static_cast<std::size_t>(index.cell_end(c) - index.cell_begin(c));
    }
    EXPECT_EQ(total, points.size());
    EXPECT_EQ(index.find(1000, 1000, 1000), GridIndex::kNoCell);

    std::uniform_int_distribution<std::size_t> pick(0, points.size() - 1);
    for (int q = 0; q < 300; ++q) {
        const Vec3f query = points[pick(rng)] + Vec3f(0.01f, -0.02f, 0.005f);
        std::vector<std::uint32_t> got;
        index.for_each_within(query, cell, [&](std::uint32_t i) { got.push_back(i); });
        std::sort(got.begin(), got.end());
        std::vector<std::uint32_t> expected;
        for (std::uint32_t i = 0; i < points.size(); ++i) {
            if ((points[i] - query).squaredNorm() <= cell * cell) expected.push_back(i);
        }
        ASSERT_EQ(got, expected) << "query " << q;
    }
}

}  // namespace
}  // namespace floorscan::cloud
