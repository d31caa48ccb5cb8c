#include "floorscan/walls/faces.h"

#include <gtest/gtest.h>

#include "floorscan/cloud/level.h"
#include "floorscan/cloud/normals.h"
#include "floorscan/cloud/synthetic.h"
#include "floorscan/cloud/voxel.h"
#include "floorscan/walls/walls.h"

namespace floorscan::walls {
namespace {

struct Detected {
    std::vector<Direction> directions;
    std::vector<Face> faces;
    std::vector<WallFaces> walls;
};

Detected detect(const cloud::SyntheticScene& scene) {
    PointCloud cloud = cloud::voxel_downsample(cloud::make_synthetic_scan(scene), 0.015);
    cloud::estimate_normals(cloud);
    auto storey = cloud::level_cloud(cloud).storeys.at(0);
    WallOptions options;
    Detected d;
    auto points = vertical_points(cloud, storey.floor_z + 0.05, storey.ceiling_high_z,
                                  options.vertical_max_nz);
    d.directions = dominant_directions(points, options);
    Bounds3 b = bounds_of(cloud);
    FreeSpaceInput fin{&cloud,          storey.floor_z, storey.ceiling_low_z, storey.ceiling_high_z,
                       b.min.head<2>(), b.max.head<2>()};
    Raster free = free_space(fin, options.side_cell, 1);
    FaceInput input{&points,        &d.directions,       &free, nullptr, nullptr,
                    storey.floor_z, storey.ceiling_low_z};
    // As the pipeline does: the directions come back refined by the faces' least squares.
    d.faces = detect_faces(input, options, &d.directions);
    d.walls = build_walls(d.faces, storey.ceiling_z - storey.floor_z, options);
    return d;
}

TEST(Faces, RotatedRoomGivesFourFacesWithinACentimetre) {
    cloud::SyntheticScene scene;
    scene.rooms = {cloud::rectangle(0, 0, 4, 3)};
    scene.rotation_deg = 23;
    scene.noise = 0.008;
    Detected d = detect(scene);
    ASSERT_GE(d.directions.size(), 2u);
    // The two refined directions are the rotated axes (mod 180 degrees).
    for (int k = 0; k < 2; ++k) {
        double deg = d.directions[k].angle * 180 / M_PI;
        double to_axis = std::fmod(deg - 23 + 360, 90.0);
        EXPECT_LT(std::min(to_axis, 90 - to_axis), 0.2) << deg;
    }
    ASSERT_EQ(d.faces.size(), 4u);
    const double c = std::cos(23 * M_PI / 180), s = std::sin(23 * M_PI / 180);
    const Vec2d ex(c, s), ey(-s, c);
    // Each face is one of the four walls: its normal points inside, and its line is exact.
    int matched = 0;
    for (const auto& f : d.faces) {
        struct Truth {
            Vec2d normal;
            double offset;
        } truths[4] = {{ex, 0.0}, {-ex, -4.0}, {ey, 0.0}, {-ey, -3.0}};
        for (const auto& t : truths) {
            if (f.normal.dot(t.normal) > 0.999) {
                EXPECT_NEAR(f.offset, t.offset, 0.01);
                ++matched;
            }
        }
        EXPECT_GT(f.length(), 2.7);
    }
    EXPECT_EQ(matched, 4);
    EXPECT_EQ(d.walls.size(), 4u);
}

TEST(Faces, ThickWallIsPairedWithItsThickness) {
    cloud::SyntheticScene scene;
    scene.rooms = {cloud::rectangle(0, 0, 3, 3), cloud::rectangle(3.2, 0, 6, 3)};
    Detected d = detect(scene);
    int thick = 0;
    for (const auto& w : d.walls) {
        if (!w.wall.thickness_m) continue;
        ++thick;
        EXPECT_NEAR(*w.wall.thickness_m, 0.2, 0.01);
        EXPECT_NEAR(w.wall.start.x(), 3.1, 0.01);
        EXPECT_NEAR(w.wall.length_m(), 3.0, 0.3);
    }
    EXPECT_EQ(thick, 1);
}

}  // namespace
}  // namespace floorscan::walls
