#include "floorscan/walls/faces.h"

#include <gtest/gtest.h>

#include <cmath>

#include "floorscan/cloud/level.h"
#include "floorscan/cloud/normals.h"
#include "floorscan/cloud/synthetic.h"
#include "floorscan/cloud/voxel.h"
#include "floorscan/sim/coarse.h"
#include "floorscan/walls/storey_walls.h"
#include "floorscan/walls/walls_step_test_support.h"

namespace floorscan::walls {
namespace {

struct Detected {
    std::vector<Direction> directions;
    std::vector<Face> faces;
    std::vector<WallFaces> walls;
};

// The pipeline's walls step on a scan.
Detected detect(const PointCloud& scan) {
    StoreyWalls found = testing::walls_step(scan);
    return {found.directions, found.faces, found.walls};
}

Detected detect(const cloud::SyntheticScene& scene) {
    return detect(cloud::make_synthetic_scan(scene));
}

// A wall y = 3 .. 3 + thickness between one long room to the south and two rooms to the north,
// the second of which SLAM drift moved `drift` m south (its points, floor and ceiling too): its
// part of the wall's north face lies that far off the first room's.
PointCloud drifted_rooms(double thickness, double drift) {
    const double north = 3 + thickness;
    cloud::SyntheticScene first;
    first.rooms = {cloud::rectangle(0, 0, 6, 3), cloud::rectangle(0, north, 2.8, 6)};
    cloud::SyntheticScene second;
    second.rooms = {cloud::rectangle(3.2, north, 6, 6)};
    second.offset = Vec3d(0, -drift, 0);
    second.seed = 2;
    PointCloud scan = cloud::make_synthetic_scan(first);
    PointCloud more = cloud::make_synthetic_scan(second);
    for (std::size_t i = 0; i < more.size(); ++i) scan.push_back_from(more, i);
    return scan;
}

// The walls whose centre line runs along x within `reach` of y.
std::vector<const model::Wall*> walls_along_x(const Detected& d, double y, double reach) {
    std::vector<const model::Wall*> out;
    for (const auto& w : d.walls) {
        const Vec2d u = (w.wall.end - w.wall.start).normalized();
        if (std::abs(u.x()) < 0.99) continue;
        if (std::abs(0.5 * (w.wall.start.y() + w.wall.end.y()) - y) < reach) out.push_back(&w.wall);
    }
    return out;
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

TEST(Walls, DriftedPartOfAWallSideJoinsThePairedWall) {
    // The north side's two parts lie 2.5 cm apart: one wall 0 .. 6 m, its centre line and
    // thickness between the south face and the mean of the north parts.
    Detected d = detect(drifted_rooms(0.12, 0.025));
    auto along = walls_along_x(d, 3.06, 0.3);
    ASSERT_EQ(along.size(), 1u);
    const model::Wall& w = *along[0];
    ASSERT_TRUE(w.thickness_m.has_value());
    EXPECT_NEAR(*w.thickness_m, 0.12 - 0.025 / 2, 0.01);
    EXPECT_NEAR(0.5 * (w.start.y() + w.end.y()), 3.06 - 0.025 / 4, 0.01);
    EXPECT_NEAR(std::min(w.start.x(), w.end.x()), 0, 0.1);
    EXPECT_NEAR(std::max(w.start.x(), w.end.x()), 6, 0.1);
}

TEST(Walls, ParallelFaceFartherThanDriftStaysAWallOfItsOwn) {
    // The second room's part of the north side 12 cm off the first's (a thicker stretch of the
    // wall, not drift): it is not joined, and keeps its own line.
    Detected d = detect(drifted_rooms(0.12, -0.12));
    auto along = walls_along_x(d, 3.1, 0.3);
    ASSERT_EQ(along.size(), 2u);
    int paired = 0;
    for (const model::Wall* w : along) {
        if (w->thickness_m) {
            ++paired;
            EXPECT_NEAR(*w->thickness_m, 0.12, 0.01);
            EXPECT_NEAR(std::max(w->start.x(), w->end.x()), 6, 0.1);
        } else {
            // A single face's centre line lies half the default thickness behind it, and ends
            // on the centre line of the partition between the north rooms (x 2.8 .. 3.2).
            EXPECT_NEAR(w->start.y(), 3.24 - 0.05, 0.01);
            EXPECT_NEAR(std::min(w->start.x(), w->end.x()), 3.0, 0.05);
        }
    }
    EXPECT_EQ(paired, 1);
}

TEST(Faces, OptionsFollowOnlyASparseSpacing) {
    const WallOptions given;
    for (double h : {0.0, 0.01, 0.015, 0.03}) {
        const WallOptions o = given.for_spacing(h);
        EXPECT_EQ(o.along_bin, given.along_bin) << h;
        EXPECT_EQ(o.inlier_distance, given.inlier_distance) << h;
        EXPECT_EQ(o.gap_bridge, given.gap_bridge) << h;
        EXPECT_EQ(o.side_cell, given.side_cell) << h;
        EXPECT_EQ(o.side_close_cells, given.side_close_cells) << h;
        EXPECT_EQ(o.free_probe, given.free_probe) << h;
        EXPECT_EQ(o.horizontal_cell_m, given.horizontal_cell_m) << h;
    }
    const WallOptions o = given.for_spacing(0.1);
    EXPECT_DOUBLE_EQ(o.along_bin, 0.15);
    EXPECT_DOUBLE_EQ(o.inlier_distance, 0.06);
    EXPECT_DOUBLE_EQ(o.gap_bridge, 0.4);
    EXPECT_DOUBLE_EQ(o.side_cell, given.side_cell);
    EXPECT_EQ(o.side_close_cells, 0);
    EXPECT_DOUBLE_EQ(o.side_floor_radius_m, 0.05);
    EXPECT_DOUBLE_EQ(o.side_wall_radius_m, 0.05);
    EXPECT_NEAR(o.free_probe, 0.075 + given.side_cell, 1e-12);
    // Random samples: the band's pitch is about half the surface each covers; the inlier
    // distance follows the pitch, the coverage cells the surface, the side image the floor's.
    const WallOptions r = given.for_spacing(SampleSpacing{0.05, 0.1, 0.08});
    EXPECT_DOUBLE_EQ(r.along_bin, 0.15);
    EXPECT_DOUBLE_EQ(r.inlier_distance, given.inlier_distance);
    EXPECT_DOUBLE_EQ(r.side_floor_radius_m, 0.04);
    EXPECT_DOUBLE_EQ(r.side_wall_radius_m, 0.025);
    EXPECT_DOUBLE_EQ(r.horizontal_cell_m, 0.08);
}

TEST(Faces, SparseRotatedRoomsGiveTheirWalls) {
    // Two rooms 4 x 3 and 2.8 x 3 m with a 20 cm partition, rotated 23 degrees, sampled 8 cm
    // apart (a 100 k-point cloud of a large floor samples its surfaces so sparsely): every
    // outer wall within 2 cm and 0.3 degrees along at least 80 % of its length, the partition
    // from at least one side.
    cloud::SyntheticScene scene;
    scene.rooms = {cloud::rectangle(0, 0, 4, 3), cloud::rectangle(4.2, 0, 7, 3)};
    scene.rotation_deg = 23;
    scene.spacing = 0.08;
    scene.noise = 0.01;
    Detected d = detect(scene);
    const double c = std::cos(23 * M_PI / 180), s = std::sin(23 * M_PI / 180);
    const Vec2d ex(c, s), ey(-s, c);
    const double parallel = std::cos(0.3 * M_PI / 180);
    struct Truth {
        Vec2d normal;
        double offset, length;
    } truths[] = {{ex, 0.0, 3}, {-ex, -7.0, 3}, {ey, 0.0, 7}, {-ey, -3.0, 7}};
    // The long walls' inner faces meet the partition, so they may be found as one face or as
    // one per room: what counts is how much of the line the faces along it cover.
    for (const auto& t : truths) {
        double covered = 0;
        for (const auto& f : d.faces) {
            if (f.normal.dot(t.normal) > parallel && std::abs(f.offset - t.offset) < 0.02) {
                covered += f.length();
            }
        }
        EXPECT_GT(covered, 0.8 * t.length) << t.offset;
        EXPECT_LT(covered, 1.05 * t.length) << t.offset;
    }
    bool partition = false;
    for (const auto& f : d.faces) {
        const double x = f.offset * f.normal.dot(ex);
        partition |= std::abs(f.normal.dot(ex)) > parallel &&
                     (std::abs(x - 4.0) < 0.02 || std::abs(x - 4.2) < 0.02);
    }
    EXPECT_TRUE(partition);
}

TEST(Faces, WallThinnerThanTheVoxelsGivesAFaceOnEachSide) {
    // Two rooms 3.99 x 3 and 2.95 x 3 m with a 6 cm partition at x = 4.01 .. 4.07, as 8 cm
    // voxel centres: the partition's two faces fall in one column of voxels (4.0 .. 4.08), with
    // floor on both sides. It is a wall seen from both sides: a face each way, each within 5 cm
    // of its true line.
    cloud::SyntheticScene scene;
    scene.rooms = {cloud::rectangle(0.02, 0.02, 4.01, 3.02),
                   cloud::rectangle(4.07, 0.02, 7.02, 3.02)};
    Detected d = detect(sim::occupancy_voxels(cloud::make_synthetic_scan(scene), 0.08));
    int east = 0, west = 0;
    for (const auto& f : d.faces) {
        if (std::abs(f.normal.x()) < 0.999 || f.length() < 2.0) continue;
        const double x = f.offset * f.normal.x();
        if (f.normal.x() > 0 && std::abs(x - 4.07) < 0.05) ++east;
        if (f.normal.x() < 0 && std::abs(x - 4.01) < 0.05) ++west;
    }
    EXPECT_EQ(east, 1);
    EXPECT_EQ(west, 1);
}

TEST(Faces, TallUnitsAgainstAWallStayOneSided) {
    // A 2.3 m tall run of units 0.6 m deep along the wall x = 0 of a 4 x 3 m room, a low bed in
    // front of it, as 8 cm voxel centres: the ceiling is seen above the units about as much as
    // floor and ceiling in front of them, but the floor is not seen under them, so their front
    // is no wall seen from both sides (no face looks into the units).
    cloud::SyntheticScene scene;
    scene.rooms = {cloud::rectangle(0, 0, 4, 3)};
    scene.boxes = {{Vec2d(0, 0.2), Vec2d(0.6, 2.8), 2.3}, {Vec2d(0.7, 0.3), Vec2d(1.6, 2.7), 0.45}};
    Detected d = detect(sim::occupancy_voxels(cloud::make_synthetic_scan(scene), 0.08));
    for (const auto& f : d.faces) {
        const double x = f.offset * f.normal.x();
        EXPECT_FALSE(f.normal.x() < -0.999 && std::abs(x - 0.6) < 0.1) << x;
    }
}

}  // namespace
}  // namespace floorscan::walls
