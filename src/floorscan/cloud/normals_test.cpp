#include "floorscan/cloud/normals.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <random>

#include "floorscan/cloud/grid_index.h"
#include "floorscan/cloud/knn.h"

namespace floorscan::cloud {
namespace {

// Two walls 4 cm apart, a floor, and scattered points, with coordinates on a 1 cm lattice for
// half of them so that many neighbours lie exactly at the search radius.
PointCloud test_cloud(unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    std::normal_distribution<float> noise(0.0f, 0.002f);
    PointCloud c;
    auto lattice = [](float v) { return std::round(v * 100.0f) / 100.0f; };
    for (int i = 0; i < 6000; ++i) {
        float a = u(rng), b = u(rng);
        bool snap = i % 2 == 0;
        float y = snap ? lattice(a) : a, z = snap ? lattice(b) : b;
        c.positions.emplace_back(noise(rng), y, z);
        c.positions.emplace_back(0.04f + noise(rng), y, z);
        c.positions.emplace_back(y, z, snap ? 0.0f : noise(rng));
    }
    for (int i = 0; i < 300; ++i) c.positions.emplace_back(3 * u(rng), 3 * u(rng), 3 * u(rng));
    return c;
}

Vec3f fit(const Eigen::Vector3d& sum, const Eigen::Matrix3d& outer, int count) {
    Eigen::Vector3d mean = sum / count;
    Eigen::Matrix3d cov = outer / count - mean * mean.transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
    solver.computeDirect(cov);
    return solver.eigenvectors().col(0).cast<float>().normalized();
}

// The estimate point by point, with the grid's own radius search, full outer products, and a
// KD-tree's k nearest for the sparse points.
std::vector<Vec3f> reference_normals(const PointCloud& cloud, const NormalOptions& options,
                                     std::vector<bool>& sparse) {
    const float radius = static_cast<float>(options.radius);
    GridIndex index(cloud.positions, radius);
    std::vector<Vec3f> out(cloud.size(), Vec3f::Zero());
    sparse.assign(cloud.size(), false);
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        const Vec3f& p = cloud.positions[i];
        Eigen::Vector3d sum = Eigen::Vector3d::Zero();
        Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
        int count = 0;
        index.for_each_within(p, radius, [&](std::uint32_t j) {
            Eigen::Vector3d q = (cloud.positions[j] - p).cast<double>();
            sum += q;
            outer += q * q.transpose();
            ++count;
        });
        if (count < options.min_neighbors) {
            sparse[i] = true;
            continue;
        }
        out[i] = fit(sum, outer, count);
    }
    KdTree tree(cloud.positions);
    const auto max_d2 = static_cast<float>(options.sparse_radius * options.sparse_radius);
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        if (!sparse[i]) continue;
        Eigen::Vector3d sum = Eigen::Vector3d::Zero();
        Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
        int count = 0;
        for (const auto& nb :
             tree.knn(cloud.positions[i], static_cast<std::size_t>(options.sparse_k))) {
            if (nb.distance_sq > max_d2) continue;
            Eigen::Vector3d q = (cloud.positions[nb.index] - cloud.positions[i]).cast<double>();
            sum += q;
            outer += q * q.transpose();
            ++count;
        }
        if (count >= options.min_neighbors) out[i] = fit(sum, outer, count);
    }
    return out;
}

TEST(Normals, CellBatchesAndMaskedSumsGiveThePointQueriesNormals) {
    PointCloud cloud = test_cloud(3);
    NormalOptions options;
    options.share_cube = 0;  // one fit per point, like the reference
    std::vector<bool> sparse;
    std::vector<Vec3f> expected = reference_normals(cloud, options, sparse);
    estimate_normals(cloud, options);
    ASSERT_EQ(cloud.normals.size(), expected.size());
    std::size_t dense = 0, sparse_with_normal = 0;
    for (std::size_t i = 0; i < expected.size(); ++i) {
        // The same neighbours; the masked float sums round differently from the reference's
        // double sums of the hits alone, by far less than 0.01 deg.
        if (expected[i] == Vec3f::Zero()) {
            ASSERT_EQ(cloud.normals[i], Vec3f::Zero()) << "point " << i;
        } else {
            ASSERT_LT(cloud.normals[i].cross(expected[i]).norm(), 1.7e-4f) << "point " << i;
        }
        if (!sparse[i]) ++dense;
        if (sparse[i] && expected[i] != Vec3f::Zero()) ++sparse_with_normal;
    }
    EXPECT_GT(dense, cloud.size() * 9 / 10);
    EXPECT_GT(sparse_with_normal, 20u);  // the scattered points near the planes
}

TEST(Normals, PlanesGetTheirNormalsAndIsolatedPointsNone) {
    PointCloud cloud = test_cloud(4);
    estimate_normals(cloud);
    // The floor (z = 0 plane) and the first wall (x = 0 plane), away from their edges.
    int floor_ok = 0, floor_total = 0, wall_ok = 0, wall_total = 0;
    for (std::size_t i = 0; i + 2 < 18000; i += 3) {
        const Vec3f& w = cloud.positions[i];
        if (w.y() > 0.1f && w.y() < 0.9f && w.z() > 0.1f && w.z() < 0.9f) {
            ++wall_total;
            if (std::abs(cloud.normals[i].x()) > 0.95f) ++wall_ok;
        }
        const Vec3f& f = cloud.positions[i + 2];
        if (f.x() > 0.1f && f.x() < 0.9f && f.y() > 0.1f && f.y() < 0.9f) {
            ++floor_total;
            if (std::abs(cloud.normals[i + 2].z()) > 0.95f) ++floor_ok;
        }
    }
    EXPECT_GT(wall_ok, wall_total * 95 / 100);
    EXPECT_GT(floor_ok, floor_total * 95 / 100);
    // A point far from all others has no neighbours even for the sparse fallback.
    PointCloud lone = test_cloud(5);
    lone.positions.emplace_back(50.0f, 50.0f, 50.0f);
    estimate_normals(lone);
    EXPECT_EQ(lone.normals.back(), Vec3f::Zero());
}

TEST(GridIndex, CellsPartitionThePointsAndFindTheirCells) {
    PointCloud cloud = test_cloud(6);
    GridIndex index(cloud.positions, 0.06f);
    std::vector<int> seen(cloud.size(), 0);
    for (std::uint32_t c = 0; c < index.cells(); ++c) {
        int x, y, z;
        index.cell_coords(c, x, y, z);
        EXPECT_EQ(index.find(x, y, z), c);
        std::uint32_t previous = 0;
        for (const std::uint32_t* it = index.cell_begin(c); it != index.cell_end(c); ++it) {
            if (it != index.cell_begin(c)) {
                EXPECT_GT(*it, previous);
            }
            previous = *it;
            ++seen[*it];
            const Vec3f& p = cloud.positions[*it];
            EXPECT_EQ(static_cast<int>(std::floor(p.x() / 0.06f)), x);
            EXPECT_EQ(static_cast<int>(std::floor(p.z() / 0.06f)), z);
        }
    }
    for (int s : seen) ASSERT_EQ(s, 1);
    EXPECT_EQ(index.find(100000, 0, 0), GridIndex::kNoCell);
}

}  // namespace
}  // namespace floorscan::cloud
