#include "floorscan/io/mesh_sampling.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace floorscan::io {
namespace {

// A w x h rectangle at height z as two triangles, winding facing +z or -z.
void add_rect(TriangleMesh& m, float w, float h, float z, bool up) {
    auto base = static_cast<std::uint32_t>(m.vertices.size());
    m.vertices.insert(m.vertices.end(),
                      {Vec3f(0, 0, z), Vec3f(w, 0, z), Vec3f(w, h, z), Vec3f(0, h, z)});
    if (up) {
        m.triangles.push_back({base, base + 1, base + 2});
        m.triangles.push_back({base, base + 2, base + 3});
    } else {
        m.triangles.push_back({base, base + 2, base + 1});
        m.triangles.push_back({base, base + 3, base + 2});
    }
}

TEST(MeshSampling, CountFollowsAreaOverSpacingSquared) {
    TriangleMesh m;
    add_rect(m, 4.0f, 3.0f, 0.0f, true);
    add_rect(m, 4.0f, 3.0f, 2.5f, false);
    EXPECT_NEAR(mesh_area(m), 24.0, 1e-9);
    MeshSamplingOptions opt;
    opt.spacing = 0.05;
    PointCloud c = sample_mesh(m, opt);
    EXPECT_NEAR(static_cast<double>(c.size()), 24.0 / (0.05 * 0.05), 1.0);
    ASSERT_EQ(c.normals.size(), c.size());
    std::size_t floor = 0;
    for (std::size_t i = 0; i < c.size(); ++i) {
        const auto& p = c.positions[i];
        ASSERT_GE(p.x(), -1e-5f);
        ASSERT_LE(p.x(), 4.0f + 1e-5f);
        ASSERT_GE(p.y(), -1e-5f);
        ASSERT_LE(p.y(), 3.0f + 1e-5f);
        if (p.z() < 1.0f) {
            ++floor;
            EXPECT_NEAR(c.normals[i].z(), 1.0f, 1e-6f);
        } else {
            EXPECT_NEAR(c.normals[i].z(), -1.0f, 1e-6f);
        }
    }
    EXPECT_NEAR(static_cast<double>(floor), c.size() / 2.0, 2.0);
}

TEST(MeshSampling, SamplesAreSpreadUniformly) {
    TriangleMesh m;
    add_rect(m, 2.0f, 2.0f, 0.0f, true);
    // A sliver triangle and a large one must get density in proportion to area, too.
    m.vertices.insert(m.vertices.end(), {Vec3f(3, 0, 0), Vec3f(5, 0, 0), Vec3f(3, 0.01f, 0)});
    m.triangles.push_back({4, 5, 6});
    MeshSamplingOptions opt;
    opt.spacing = 0.02;
    PointCloud c = sample_mesh(m, opt);
    // 10 x 10 cells of 0.2 m over the square: each expects 100 samples.
    std::vector<int> cells(100, 0);
    std::size_t sliver = 0;
    for (const auto& p : c.positions) {
        if (p.x() > 2.5f) {
            ++sliver;
            continue;
        }
        int i = std::min(9, static_cast<int>(p.x() / 0.2f));
        int j = std::min(9, static_cast<int>(p.y() / 0.2f));
        ++cells[static_cast<std::size_t>(i * 10 + j)];
    }
    for (int n : cells) {
        EXPECT_GT(n, 80);
        EXPECT_LT(n, 120);
    }
    EXPECT_NEAR(static_cast<double>(sliver), 0.01 / (0.02 * 0.02), 1.0);
}

TEST(MeshSampling, DeterministicAndRobust) {
    TriangleMesh m;
    add_rect(m, 1.0f, 1.0f, 0.0f, true);
    PointCloud a = sample_mesh(m);
    PointCloud b = sample_mesh(m);
    ASSERT_EQ(a.size(), b.size());
    EXPECT_NEAR(static_cast<double>(a.size()), 10000.0, 1.0);
    EXPECT_EQ(a.positions, b.positions);
    // Degenerate, out-of-range and non-finite triangles are skipped.
    m.vertices.push_back(Vec3f(NAN, 0, 0));
    m.triangles.push_back({0, 0, 1});
    m.triangles.push_back({0, 1, 99});
    m.triangles.push_back({0, 1, 4});
    EXPECT_EQ(sample_mesh(m).size(), a.size());
    MeshSamplingOptions limited;
    limited.max_samples = 1000;
    EXPECT_LE(sample_mesh(m, limited).size(), 1001u);
    MeshSamplingOptions bad;
    bad.spacing = 0;
    EXPECT_ANY_THROW(sample_mesh(m, bad));
}

TEST(MeshSampling, AHugeTriangleStaysWithinThePointBudget) {
    // A 1e6 m triangle (5e15 samples at 1 cm) beside a 1 m square: the spacing is widened so that
    // the total stays within the budget.
    TriangleMesh m;
    add_rect(m, 1.0f, 1.0f, 0.0f, true);
    const auto base = static_cast<std::uint32_t>(m.vertices.size());
    m.vertices.push_back(Vec3f(0, 0, -1));
    m.vertices.push_back(Vec3f(1e6f, 0, -1));
    m.vertices.push_back(Vec3f(0, 1e6f, -1));
    m.triangles.push_back({base, base + 1, base + 2});
    MeshSamplingOptions options;
    options.max_samples = 50000;
    options.max_widening = std::numeric_limits<double>::infinity();  // widened, never refused
    PointCloud c = sample_mesh(m, options);
    EXPECT_LE(c.size(), options.max_samples + 1);
    EXPECT_GE(c.size(), options.max_samples - 1);
    EXPECT_LE(MeshSamplingOptions().max_samples, 20'000'000u);
}

TEST(MeshSampling, ColoursAreInterpolated) {
    TriangleMesh m;
    add_rect(m, 1.0f, 1.0f, 0.0f, true);
    m.vertex_colors.assign(4, Rgb8{100, 50, 200});
    PointCloud c = sample_mesh(m);
    ASSERT_TRUE(c.has_colors());
    EXPECT_EQ(c.colors[c.size() / 2], (Rgb8{100, 50, 200}));
}

}  // namespace
}  // namespace floorscan::io
