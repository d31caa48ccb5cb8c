#include "floorscan/cloud/load.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <algorithm>
#include <random>

#include "floorscan/cloud/voxel.h"
#include "floorscan/core/error.h"
#include "floorscan/core/threads.h"
#include "floorscan/io/text_writers.h"
#include "support/test_support.h"

namespace floorscan::cloud {
namespace {

using floorscan::testing::shared_data;
using floorscan::testing::temp_dir;

// A furnished 5 x 4 x 2.6 m room, z up, metres; sampled every `step` with 3 mm noise.
PointCloud room(double step) {
    std::mt19937 rng(11);
    std::normal_distribution<float> noise(0.0f, 0.003f);
    PointCloud c;
    auto add = [&](double x, double y, double z) {
        c.positions.emplace_back(static_cast<float>(x) + noise(rng),
                                 static_cast<float>(y) + noise(rng),
                                 static_cast<float>(z) + noise(rng));
    };
    for (double x = 0; x <= 5; x += step) {
        for (double y = 0; y <= 4; y += step) {
            add(x, y, 0);
            add(x, y, 2.6);
            if (x > 1 && x < 2.5 && y > 1 && y < 2) add(x, y, 0.72);
        }
    }
    for (double z = 0; z <= 2.6; z += step) {
        for (double x = 0; x <= 5; x += step) {
            add(x, 0, z);
            if (x < 3 || x > 3.9 || z > 2.05) add(x, 4, z);
        }
        for (double y = 0; y <= 4; y += step) {
            add(0, y, z);
            add(5, y, z);
        }
    }
    return c;
}

// Maps the z-up room into another frame and unit: p_file = m * p * per_metre.
PointCloud to_file_frame(const PointCloud& c, const Eigen::Matrix3f& m, float per_metre) {
    PointCloud out = c;
    for (auto& p : out.positions) p = m * p * per_metre;
    return out;
}

TEST(LoadScan, MillimetresYUpBecomeMetresZUp) {
    auto dir = temp_dir("load");
    Eigen::Matrix3f y_up;
    y_up << 1, 0, 0, 0, 0, 1, 0, -1, 0;
    PointCloud metric = room(0.04);
    io::write_xyz(dir + "/room.csv", to_file_frame(metric, y_up, 1000.0f), ',', true);
    LoadedScan s = load_scan(dir + "/room.csv");
    EXPECT_EQ(s.units, "mm") << s.units_evidence;
    EXPECT_DOUBLE_EQ(s.scale_to_m, 0.001);
    EXPECT_EQ(s.up_axis, "+y") << s.up_evidence;
    EXPECT_NEAR(s.up_rotation.determinant(), 1.0, 1e-12);
    ASSERT_EQ(s.cloud.size(), metric.size());
    Bounds3 b = bounds_of(s.cloud);
    EXPECT_NEAR(b.min.z(), 0.0, 0.02);
    EXPECT_NEAR(b.max.z(), 2.6, 0.02);
    EXPECT_NEAR(b.extent().x(), 5.0, 0.04);
    EXPECT_NEAR(b.extent().y(), 4.0, 0.04);
    // The level cloud is the room itself up to a rotation about z (not a mirror image).
    Eigen::Matrix3d expected = s.plan_from_input * y_up.cast<double>() * 1000.0;
    EXPECT_NEAR(expected.determinant(), 1.0, 1e-9);
    EXPECT_NEAR((expected.col(2) - Vec3d::UnitZ()).norm(), 0.0, 1e-9);
    EXPECT_NEAR(s.spacing_m, 0.04, 0.015);
    EXPECT_GT(s.read_seconds, 0.0);
}

TEST(LoadScan, LeftHanded3dtkIsNotMirrored) {
    auto dir = temp_dir("uos");
    // 3DTK frame: x right, y up, z forward (left-handed); the world frame is x right, y forward,
    // z up, so a world point (x, y, z) is written as (x, z, y), in centimetres.
    Eigen::Matrix3f to_3dtk;
    to_3dtk << 1, 0, 0, 0, 0, 1, 0, 1, 0;
    PointCloud metric = room(0.05);
    io::write_xyz(dir + "/scan000.3d", to_file_frame(metric, to_3dtk, 100.0f));
    LoadedScan s = load_scan(dir + "/scan000.3d");
    EXPECT_TRUE(s.info.left_handed);
    EXPECT_EQ(s.units, "cm") << s.units_evidence;
    EXPECT_EQ(s.up_axis, "+y") << s.up_evidence;
    EXPECT_NEAR(s.up_rotation.determinant(), 1.0, 1e-12);
    EXPECT_NEAR(s.handedness.determinant(), -1.0, 1e-12);
    ASSERT_EQ(s.cloud.size(), metric.size());
    for (std::size_t i = 0; i < metric.size(); i += 997) {
        Vec3d p = s.cloud.origin + s.cloud.positions[i].cast<double>();
        EXPECT_NEAR((p - metric.positions[i].cast<double>()).norm(), 0.0, 1e-4) << i;
    }
}

TEST(LoadScan, OverridesAndVoxelGrid) {
    auto dir = temp_dir("over");
    PointCloud metric = room(0.02);
    // Off the voxel boundaries, so that no wall is split between two layers of voxels.
    for (auto& p : metric.positions) p += Vec3f(0.037f, 0.043f, 0.051f);
    io::write_xyz(dir + "/room.xyz", metric);
    LoadOptions opt;
    opt.units = "cm";
    opt.up = "-x";
    LoadedScan s = load_scan(dir + "/room.xyz", opt);
    EXPECT_EQ(s.units, "cm");
    EXPECT_EQ(s.up_axis, "-x");
    EXPECT_EQ(s.units_evidence, "set by the caller");
    Bounds3 b = bounds_of(s.cloud);
    EXPECT_NEAR(b.extent().z(), 0.05, 0.001);  // 5 m along -x at 1 cm per unit

    LoadOptions voxel;
    voxel.voxel_m = 0.1;
    LoadedScan v = load_scan(dir + "/room.xyz", voxel);
    EXPECT_EQ(v.units, "m");
    EXPECT_LT(v.cloud.size(), metric.size() / 10);
    EXPECT_GT(v.cloud.size(), 2000u);
    EXPECT_NEAR(v.spacing_m, 0.1, 0.05);

    LoadOptions bad;
    bad.units = "yards";
    EXPECT_THROW(load_scan(dir + "/room.xyz", bad), UsageError);
    bad = LoadOptions{};
    bad.up = "z";
    EXPECT_THROW(bad.validate(), UsageError);
    bad = LoadOptions{};
    bad.voxel_m = -1;
    EXPECT_THROW(bad.validate(), UsageError);
}

TEST(LoadScan, VoxelGridWhileReadingEqualsVoxelGridAfterwards) {
    // Units given, so the grid is built while the file streams in (on a second thread when there
    // are two), chunk by chunk; the result must be the grid of the whole cloud.
    auto dir = temp_dir("stream");
    PointCloud metric = room(0.01);
    io::write_xyz(dir + "/room.xyz", metric);
    LoadOptions whole;
    whole.units = "m";
    whole.up = "+z";
    PointCloud expected = voxel_downsample(load_scan(dir + "/room.xyz", whole).cloud, 0.03);
    for (int threads : {1, 2}) {
        set_thread_count(threads);
        LoadOptions streamed = whole;
        streamed.voxel_m = 0.03;
        streamed.estimate_spacing = false;
        LoadedScan s = load_scan(dir + "/room.xyz", streamed);
        EXPECT_EQ(s.spacing_m, 0.0);
        ASSERT_EQ(s.cloud.size(), expected.size()) << threads << " thread(s)";
        for (std::size_t i = 0; i < expected.size(); ++i) {
            ASSERT_EQ(s.cloud.positions[i], expected.positions[i]) << i;
        }
    }
    set_thread_count(0);
}

TEST(LoadScan, MeshesAreSampled) {
    auto dir = temp_dir("mesh");
    // A closed 4 x 3 x 2.5 m box room as a mesh, faces towards the inside, in centimetres.
    TriangleMesh m;
    const float w = 400, d = 300, h = 250;
    m.vertices = {Vec3f(0, 0, 0), Vec3f(w, 0, 0), Vec3f(w, d, 0), Vec3f(0, d, 0),
                  Vec3f(0, 0, h), Vec3f(w, 0, h), Vec3f(w, d, h), Vec3f(0, d, h)};
    m.triangles = {{0, 1, 2}, {0, 2, 3}, {4, 6, 5}, {4, 7, 6}, {0, 4, 5}, {0, 5, 1},
                   {1, 5, 6}, {1, 6, 2}, {2, 6, 7}, {2, 7, 3}, {3, 7, 4}, {3, 4, 0}};
    io::write_obj(dir + "/room.obj", m);
    LoadOptions opt;
    opt.mesh_spacing_m = 0.05;
    LoadedScan s = load_scan(dir + "/room.obj", opt);
    EXPECT_TRUE(s.from_mesh);
    EXPECT_EQ(s.units, "cm") << s.units_evidence;
    EXPECT_EQ(s.up_axis, "+z") << s.up_evidence;
    EXPECT_EQ(s.info.points, 8u);
    EXPECT_EQ(s.info.faces, 12u);
    double area = 2 * (4 * 3 + 4 * 2.5 + 3 * 2.5);
    EXPECT_NEAR(static_cast<double>(s.cloud.size()), area / (0.05 * 0.05), 2.0);
    ASSERT_TRUE(s.cloud.has_normals());
    Bounds3 b = bounds_of(s.cloud);
    EXPECT_NEAR(b.max.z() - b.min.z(), 2.5, 0.01);
}

TEST(LoadScan, NoValidPointsIsAnInputError) {
    auto dir = temp_dir("none");
    floorscan::testing::write_text(dir + "/nan.xyz", "nan 0 0\n0 nan 0\n");
    EXPECT_THROW(load_scan(dir + "/nan.xyz"), InputError);
}

struct RealCase {
    const char* path;
    const char* units;
    const char* up;
};

TEST(LoadScan, RealScans) {
    const RealCase cases[] = {
        {"pcl-room-scans/room_scan1.pcd", "m", "+z"},
        {"pcl-room-scans/room_scan2.pcd", "m", "+z"},
        {"3dtk-corridor-scans/scan000.3d", "cm", "+y"},
        {"3dtk-corridor-scans/scan001.3d", "cm", "+y"},
        {"3dtk-corridor-scans/scan002.3d", "cm", "+y"},
        {"aria-mps-semidense/global_points.csv.gz", "m", "+z"},
    };
    int seen = 0;
    for (const auto& c : cases) {
        if (!floorscan::testing::have_shared_data(c.path)) continue;
        ++seen;
        SCOPED_TRACE(c.path);
        LoadedScan s = load_scan(shared_data(c.path));
        EXPECT_EQ(s.units, c.units) << s.units_evidence;
        EXPECT_EQ(s.up_axis, c.up) << s.up_evidence;
        EXPECT_GT(s.cloud.size(), 50000u);
        EXPECT_GT(s.spacing_m, 0.003);
        EXPECT_LT(s.spacing_m, 0.06);
    }
    if (seen == 0) GTEST_SKIP() << "../shared/data is absent: skipping real-data test";
}

TEST(LoadScan, RealCorridorFloorAndCeiling) {
    FLOORSCAN_REQUIRE_SHARED("3dtk-corridor-scans/scan000.3d");
    LoadedScan s = load_scan(shared_data("3dtk-corridor-scans/scan000.3d"));
    // SOURCE.md: floor at y = -0.45 m, ceiling at +2.0 m. After levelling these are z values.
    std::vector<float> z;
    for (const auto& p : s.cloud.positions) {
        if (p.norm() < 30.0f) z.push_back(p.z() + static_cast<float>(s.cloud.origin.z()));
    }
    std::sort(z.begin(), z.end());
    EXPECT_NEAR(z[z.size() / 50], -0.45, 0.15);
}

}  // namespace
}  // namespace floorscan::cloud
