#include "floorscan/cloud/outliers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <random>

namespace floorscan::cloud {
namespace {

TEST(Outliers, KeepsExactlyThePointsWithEnoughOthersInTheirBlock) {
    // Clusters of a few points and stray single points, so that both verdicts occur often.
    std::mt19937 rng(9);
    std::uniform_real_distribution<float> u(-3.0f, 3.0f);
    std::normal_distribution<float> spread(0.0f, 0.05f);
    PointCloud c;
    for (int k = 0; k < 3000; ++k) {
        Vec3f centre(u(rng), u(rng), u(rng));
        int members = k % 4;
        for (int m = 0; m <= members; ++m) {
            c.positions.push_back(centre + Vec3f(spread(rng), spread(rng), spread(rng)));
        }
    }
    OutlierOptions options;
    auto cell = [&](const Vec3f& p, int axis) {
        return static_cast<long>(std::floor(p[axis] * (1.0 / options.cell)));
    };
    std::vector<std::size_t> expected;
    for (std::size_t i = 0; i < c.size(); ++i) {
        int others = 0;
        for (std::size_t j = 0; j < c.size(); ++j) {
            if (j == i) continue;
            bool near = true;
            for (int a = 0; a < 3; ++a)
                near = near && std::labs(cell(c.positions[j], a) - cell(c.positions[i], a)) <= 1;
            if (near) ++others;
        }
        if (others >= options.min_neighbors) expected.push_back(i);
    }
    auto got = inlier_indices(c, options);
    EXPECT_EQ(got, expected);
    EXPECT_GT(expected.size(), c.size() / 3);
    EXPECT_LT(expected.size(), c.size());
}

}  // namespace
}  // namespace floorscan::cloud
