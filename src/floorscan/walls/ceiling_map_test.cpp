#include "floorscan/walls/ceiling_map.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>

#include "floorscan/cloud/level.h"
#include "floorscan/cloud/normals.h"
#include "floorscan/cloud/voxel.h"
#include "floorscan/walls/storey_walls.h"

namespace floorscan::walls {
namespace {

// Surfaces sampled on a 2 cm grid with 3 mm noise: patches parametrised over [0, 1]^2.
struct Sampler {
    PointCloud cloud;
    std::mt19937 rng{7};
    void patch(const std::function<Vec3d(double, double)>& at, double len_a, double len_b) {
        std::normal_distribution<double> noise(0, 0.003);
        const int na = std::max(1, static_cast<int>(len_a / 0.02));
        const int nb = std::max(1, static_cast<int>(len_b / 0.02));
        for (int i = 0; i <= na; ++i) {
            for (int j = 0; j <= nb; ++j) {
                Vec3d p = at(static_cast<double>(i) / na, static_cast<double>(j) / nb);
                cloud.positions.emplace_back(static_cast<float>(p.x() + noise(rng)),
                                             static_cast<float>(p.y() + noise(rng)),
                                             static_cast<float>(p.z() + noise(rng)));
            }
        }
    }
    // A vertical rectangle x = x0 over y in [y0, y1], z in [z0, z1] (and the same along y).
    void wall_x(double x0, double y0, double y1, double z0, double z1) {
        patch([=](double a, double b) { return Vec3d(x0, y0 + a * (y1 - y0), z0 + b * (z1 - z0)); },
              y1 - y0, z1 - z0);
    }
    void horizontal(double x0, double x1, double y0, double y1, double z) {
        patch([=](double a, double b) { return Vec3d(x0 + a * (x1 - x0), y0 + b * (y1 - y0), z); },
              x1 - x0, y1 - y0);
    }
};

struct Found {
    cloud::Storey storey;
    StoreyWalls walls;
};

Found detect(PointCloud scan) {
    PointCloud cloud = cloud::voxel_downsample(scan, 0.015);
    cloud::estimate_normals(cloud);
    Found out;
    out.storey = cloud::level_cloud(cloud).storeys.at(0);
    Bounds3 b = bounds_of(cloud);
    out.walls = detect_storey_walls(cloud, out.storey, {b.min.head<2>(), b.max.head<2>()},
                                    Vec3d(3, 2.5, 1.5), WallOptions{}, 0.05);
    return out;
}

// The length of the faces whose line is y = `y` within 3 cm (normals along y).
double face_length_at_y(const StoreyWalls& w, double y) {
    double length = 0;
    for (const Face& f : w.faces) {
        if (std::abs(f.normal.y()) < 0.99) continue;
        if (std::abs(f.start().y() - y) < 0.03 && std::abs(f.end().y() - y) < 0.03)
            length += f.length();
    }
    return length;
}

// An attic 6 m along the ridge (x) and 5 m across it (y): knee walls 0.9 m high along y = 0 and
// y = 5, the roof rising at 45 degrees to a flat collar ceiling at 2.9 m, gable ends at x = 0, 6.
PointCloud attic() {
    Sampler s;
    const double knee = 0.9, cap = 2.9, rise = cap - knee;
    s.horizontal(0, 6, 0, 5, 0);
    s.horizontal(0, 6, rise, 5 - rise, cap);
    s.patch([=](double a, double b) { return Vec3d(6 * a, rise * b, knee + rise * b); }, 6,
            rise * std::sqrt(2.0));
    s.patch([=](double a, double b) { return Vec3d(6 * a, 5 - rise * b, knee + rise * b); }, 6,
            rise * std::sqrt(2.0));
    for (double y : {0.0, 5.0}) {
        s.patch([=](double a, double b) { return Vec3d(6 * a, y, knee * b); }, 6, knee);
    }
    for (double x : {0.0, 6.0}) {
        // The gable under the roof line: columns as high as the roof over them.
        for (double y = 0; y <= 5; y += 0.02) {
            const double top = std::min(cap, knee + std::min(y, 5 - y));
            s.wall_x(x, y, y, 0, top);
        }
    }
    return s.cloud;
}

TEST(CeilingMap, KneeWallsUnderASlopedRoofAreFaces) {
    const Found found = detect(attic());
    // Every knee wall along most of its 6 m, though it ends 2 m below the collar ceiling.
    EXPECT_GT(face_length_at_y(found.walls, 0), 5.0);
    EXPECT_GT(face_length_at_y(found.walls, 5), 5.0);
}

TEST(CeilingMap, MapFollowsTheSlope) {
    PointCloud cloud = cloud::voxel_downsample(attic(), 0.015);
    cloud::estimate_normals(cloud);
    const cloud::Storey storey = cloud::level_cloud(cloud).storeys.at(0);
    const FreeSpaceInput input{
        &cloud,      storey.floor_z, storey.ceiling_low_z, storey.ceiling_high_z,
        Vec2d(0, 0), Vec2d(6, 5)};
    const CeilingMap map = ceiling_map(input, 0.3);
    // Under the collar ceiling, and near a knee wall: the knee plus at most the slope over the
    // map's reach.
    EXPECT_NEAR(map.at(Vec2d(3, 2.5), 0), 2.9, 0.05);
    const double at_knee = map.at(Vec2d(3, 0.05), 0);
    EXPECT_GT(at_knee, 0.85);
    EXPECT_LT(at_knee, 0.9 + 0.45);
    // Nothing seen: the fallback.
    EXPECT_EQ(map.at(Vec2d(30, 30), -1), -1);
}

// A kitchen 4 x 3 m, 2.5 m high, its run along the wall x = 0: base cupboards 0.6 m deep and
// 0.9 m high, wall cupboards 0.35 m deep from 1.45 m, a soffit 0.45 m deep from 2.1 m to the
// ceiling. Of the wall itself only the splashback between worktop and wall cupboards is seen.
PointCloud kitchen() {
    Sampler s;
    const double h = 2.5;
    s.horizontal(0.6, 4, 0, 3, 0);
    s.horizontal(0.45, 4, 0, 3, h);
    s.wall_x(4, 0, 3, 0, h);
    for (double y : {0.0, 3.0}) {
        s.patch([=](double a, double b) { return Vec3d(4 * a, y, h * b); }, 4, h);
    }
    s.wall_x(0.6, 0, 3, 0, 0.9);      // base cupboard fronts
    s.horizontal(0, 0.6, 0, 3, 0.9);  // worktop
    s.wall_x(0, 0, 3, 0.9, 1.45);     // splashback
    s.horizontal(0, 0.35, 0, 3, 1.45);
    s.wall_x(0.35, 0, 3, 1.45, 2.1);  // wall cupboard fronts
    s.horizontal(0.35, 0.45, 0, 3, 2.1);
    s.wall_x(0.45, 0, 3, 2.1, h);  // soffit front
    return s.cloud;
}

TEST(FaceBehind, KitchenRunIsMeasuredToTheWallBehindIt) {
    const Found found = detect(kitchen());
    double at_wall = 0, at_front = 0;
    for (const Face& f : found.walls.faces) {
        if (std::abs(f.normal.x()) < 0.99 || f.length() < 1.0) continue;
        const double x = f.start().x();
        if (std::abs(x) < 0.03) at_wall += f.length();
        if (x > 0.2 && x < 0.7) at_front += f.length();
    }
    EXPECT_GT(at_wall, 2.5);
    EXPECT_EQ(at_front, 0);
}

}  // namespace
}  // namespace floorscan::walls
