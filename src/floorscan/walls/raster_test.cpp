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

}  // namespace
}  // namespace floorscan::walls
