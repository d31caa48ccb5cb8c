#include "floorscan/walls/raster.h"

#include <gtest/gtest.h>

#include "floorscan/cloud/synthetic.h"

namespace floorscan::walls {
namespace {

bool free_at(const Raster& r, const Vec2d& p) {
    cv::Point px = r.pixel_of(p);
    return r.contains(px.y, px.x) && r.image.at<std::uint8_t>(px.y, px.x) != 0;
}

struct Scan {
    PointCloud cloud;
    FreeSpaceInput input;
};

// An empty 6 x 4 m room, 2.6 m high, with a 1 m doorway in the wall at y = 0 (x 2 to 3): a
// convex room seen from inside is what a single scanner position sees.
Scan room_scan() {
    cloud::SyntheticScene scene;
    scene.rooms = {cloud::rectangle(0, 0, 6, 4)};
    scene.openings = {{Vec2d(2.5, 0), 1.0, 0, 2.05, 0.2}};
    scene.spacing = 0.03;
    Scan s;
    s.cloud = cloud::make_synthetic_scan(scene);
    Bounds3 b = bounds_of(s.cloud);
    s.input = FreeSpaceInput{&s.cloud, 0.0, 2.6, 2.6, b.min.head<2>(), b.max.head<2>()};
    return s;
}

TEST(RayFreeSpace, SinglePositionFillsTheRoomUpToItsWalls) {
    Scan s = room_scan();
    RayFreeSpace rays = ray_free_space(s.input, Vec3d(1.5, 2.5, 1.3), 0.05);
    ASSERT_TRUE(rays.single_viewpoint) << rays.blocked_share;
    EXPECT_LT(rays.blocked_share, 0.1);  // grazing rays at the corners; the threshold is 0.2
    for (Vec2d p : {Vec2d(0.3, 0.3), Vec2d(5.8, 3.8), Vec2d(5.85, 1.0), Vec2d(3.0, 0.1)}) {
        EXPECT_TRUE(free_at(rays.free, p)) << p.transpose();
    }
    // Behind the walls nothing was seen, so nothing is free.
    for (Vec2d p : {Vec2d(6.3, 2.0), Vec2d(1.0, -0.3), Vec2d(-0.3, 2.0), Vec2d(3.0, 4.3)}) {
        EXPECT_FALSE(free_at(rays.free, p)) << p.transpose();
    }
}

TEST(RayFreeSpace, AViewpointOutsideIsNotASinglePositionScan) {
    Scan s = room_scan();
    RayFreeSpace rays = ray_free_space(s.input, Vec3d(-3.0, 2.0, 1.3), 0.05);
    EXPECT_FALSE(rays.single_viewpoint);
    EXPECT_GT(rays.blocked_share, 0.5);
    EXPECT_TRUE(rays.free.image.empty());
}

TEST(SparseFreeSpace, FloorDiscsStopAtTheWallFootprint) {
    // Floor samples on an 8 cm grid (a voxel map) either side of a one-voxel wall at x = 0:
    // each marks a 4 cm disc, and the wall's points clear 4 cm about them, so the floor beside
    // the wall is free and the wall's own cells are not, whatever the grid's phase.
    PointCloud cloud;
    std::vector<Vec2d> wall;
    for (int j = 0; j < 40; ++j) {
        const double y = 0.08 * j;
        wall.emplace_back(0.0, y);
        for (int i = 1; i <= 10; ++i) {
            for (int sign : {-1, 1}) {
                cloud.positions.emplace_back(static_cast<float>(sign * 0.08 * i),
                                             static_cast<float>(y), 0.0f);
                cloud.normals.emplace_back(0.0f, 0.0f, 1.0f);
            }
        }
    }
    const FreeSpaceInput input{&cloud, 0.0, 2.6, 2.6, Vec2d(-1, 0), Vec2d(1, 3.2)};
    const Raster free = sparse_free_space(input, 0.02, 0.04, wall, 0.04);
    for (double y : {0.5, 1.3, 2.1}) {
        EXPECT_FALSE(free_at(free, Vec2d(0.01, y))) << y;
        EXPECT_FALSE(free_at(free, Vec2d(-0.01, y))) << y;
        EXPECT_TRUE(free_at(free, Vec2d(0.07, y))) << y;
        EXPECT_TRUE(free_at(free, Vec2d(-0.07, y))) << y;
        EXPECT_TRUE(free_at(free, Vec2d(0.44, y + 0.04))) << y;  // between samples
    }
    // Closing the floor over its sampling gaps fills the wall too (5 cells: up to 20 cm).
    EXPECT_TRUE(free_at(free_space(input, 0.02, 5), Vec2d(0.01, 1.3)));
}

}  // namespace
}  // namespace floorscan::walls
