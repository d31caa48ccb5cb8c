#include "floorscan/sim/raycast.h"

#include <gtest/gtest.h>

#include <random>

namespace floorscan::sim {
namespace {

Triangle unit_triangle(double z) { return Triangle{Vec3(0, 0, z), Vec3(1, 0, z), Vec3(0, 1, z)}; }

TEST(Raycast, TriangleHitMissAndRange) {
    Triangle t = unit_triangle(2.0);
    EXPECT_NEAR(intersect_triangle(t, Vec3(0.2, 0.2, 0), Vec3(0, 0, 1), 0, 10), 2.0, 1e-12);
    // Unnormalised directions give the ray parameter, not the distance.
    EXPECT_NEAR(intersect_triangle(t, Vec3(0.2, 0.2, 0), Vec3(0, 0, 4), 0, 10), 0.5, 1e-12);
    // From behind (two-sided).
    EXPECT_NEAR(intersect_triangle(t, Vec3(0.2, 0.2, 5), Vec3(0, 0, -1), 0, 10), 3.0, 1e-12);
    EXPECT_LT(intersect_triangle(t, Vec3(0.8, 0.8, 0), Vec3(0, 0, 1), 0, 10),
              0);  // beyond the hypotenuse
    EXPECT_LT(intersect_triangle(t, Vec3(0.2, 0.2, 0), Vec3(0, 0, -1), 0, 10), 0);  // pointing away
    EXPECT_LT(intersect_triangle(t, Vec3(0.2, 0.2, 0), Vec3(0, 0, 1), 0, 1.5), 0);  // beyond t_max
    EXPECT_LT(intersect_triangle(t, Vec3(0.2, 0.2, 0), Vec3(1, 0, 0), 0, 10), 0);   // parallel
}

TEST(Raycast, BvhAgreesWithBruteForce) {
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(-5, 5), small(-0.5, 0.5);
    std::vector<Triangle> tris;
    for (int i = 0; i < 400; ++i) {
        Vec3 c(u(rng), u(rng), u(rng));
        tris.push_back(Triangle{c, c + Vec3(small(rng), small(rng), small(rng)),
                                c + Vec3(small(rng), small(rng), small(rng))});
    }
    Bvh bvh(tris);
    EXPECT_GT(bvh.node_count(), 30u);
    int hits = 0;
    for (int r = 0; r < 800; ++r) {
        Vec3 o(u(rng), u(rng), u(rng)), d(u(rng), u(rng), u(rng));
        double best = 1e300;
        std::uint32_t best_i = 0;
        for (std::uint32_t i = 0; i < tris.size(); ++i) {
            double t = intersect_triangle(tris[i], o, d, 1e-9, best);
            if (t > 0) best = t, best_i = i;
        }
        RayHit hit;
        bool found = bvh.intersect(o, d, 1e-9, 1e300, hit);
        ASSERT_EQ(found, best < 1e300) << "ray " << r;
        if (found) {
            ++hits;
            EXPECT_NEAR(hit.t, best, 1e-9);
            EXPECT_EQ(hit.triangle, best_i);
        }
    }
    EXPECT_GT(hits, 40);
}

TEST(Raycast, EmptyHierarchyNeverHits) {
    Bvh bvh(std::vector<Triangle>{});
    RayHit hit;
    EXPECT_FALSE(bvh.intersect(Vec3::Zero(), Vec3::UnitX(), 0, 10, hit));
}

}  // namespace
}  // namespace floorscan::sim
