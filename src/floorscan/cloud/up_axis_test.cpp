#include "floorscan/cloud/up_axis.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <cmath>
#include <random>

#include "floorscan/core/error.h"

namespace floorscan::cloud {
namespace {

// A 6 x 4 x 2.6 m room with furniture near the floor, sampled every `step` m, z up. The scanner
// sits at 1.2 m, so it sees the floor more densely than the ceiling.
PointCloud room(double step, bool normals) {
    std::mt19937 rng(7);
    std::normal_distribution<float> noise(0.0f, 0.004f);
    PointCloud c;
    auto add = [&](double x, double y, double z, Vec3f n) {
        c.positions.emplace_back(static_cast<float>(x) + noise(rng),
                                 static_cast<float>(y) + noise(rng),
                                 static_cast<float>(z) + noise(rng));
        if (normals) c.normals.push_back(n);
    };
    const double w = 6, d = 4, h = 2.6;
    for (double x = 0; x <= w; x += step) {
        for (double y = 0; y <= d; y += step) {
            add(x, y, 0, Vec3f::UnitZ());
            add(x, y, h, -Vec3f::UnitZ());
            if (x > 1 && x < 3 && y > 0.5 && y < 1.5) add(x, y, 0.45, Vec3f::UnitZ());  // sofa
            if (x > 4 && x < 5.2 && y > 2 && y < 3) add(x, y, 0.75, Vec3f::UnitZ());    // table
        }
    }
    for (double z = 0; z <= h; z += step) {
        for (double x = 0; x <= w; x += step) {
            add(x, 0, z, Vec3f::UnitY());
            if (x < 2 || x > 2.9 || z > 2.0) add(x, d, z, -Vec3f::UnitY());
        }
        for (double y = 0; y <= d; y += step) {
            add(0, y, z, Vec3f::UnitX());
            if (y < 1 || y > 3 || z < 0.9 || z > 2.1) add(w, y, z, -Vec3f::UnitX());  // window
        }
    }
    return c;
}

// Applies `m` (which maps the z-up room into the test's frame) to points and normals.
PointCloud transformed(PointCloud c, const Eigen::Matrix3f& m) {
    for (auto& p : c.positions) p = m * p;
    for (auto& n : c.normals) n = m * n;
    return c;
}

TEST(UpAxis, RotationsAreProperAndMapTheAxisToZ) {
    const std::pair<const char*, Vec3d> axes[] = {{"+x", Vec3d::UnitX()}, {"-x", -Vec3d::UnitX()},
                                                  {"+y", Vec3d::UnitY()}, {"-y", -Vec3d::UnitY()},
                                                  {"+z", Vec3d::UnitZ()}, {"-z", -Vec3d::UnitZ()}};
    for (const auto& [name, axis] : axes) {
        Eigen::Matrix3d r = up_rotation(name);
        EXPECT_NEAR(r.determinant(), 1.0, 1e-12) << name;
        EXPECT_NEAR((r * r.transpose() - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12);
        EXPECT_NEAR((r * axis - Vec3d::UnitZ()).norm(), 0.0, 1e-12) << name;
    }
    EXPECT_THROW(up_rotation("up"), UsageError);
}

TEST(UpAxis, FindsZUp) {
    UpGuess g = detect_up_axis(room(0.04, false));
    EXPECT_EQ(g.axis, "+z") << g.evidence;
    EXPECT_NEAR(g.floor_at, 0.0, 0.05);
    EXPECT_NEAR(g.ceiling_at, 2.6, 0.05);
}

TEST(UpAxis, FindsYUpAndMinusZUp) {
    Eigen::Matrix3f y_up;  // room z -> +y
    y_up << 1, 0, 0, 0, 0, 1, 0, -1, 0;
    Eigen::Matrix3f z_down;  // room z -> -z (upside down)
    z_down << 1, 0, 0, 0, -1, 0, 0, 0, -1;
    Eigen::Matrix3f x_up;  // room z -> +x
    x_up << 0, 0, 1, 0, 1, 0, -1, 0, 0;
    for (bool normals : {false, true}) {
        SCOPED_TRACE(normals ? "with normals" : "points only");
        PointCloud base = room(0.04, normals);
        UpGuess y = detect_up_axis(transformed(base, y_up));
        EXPECT_EQ(y.axis, "+y") << y.evidence;
        UpGuess z = detect_up_axis(transformed(base, z_down));
        EXPECT_EQ(z.axis, "-z") << z.evidence;
        UpGuess x = detect_up_axis(transformed(base, x_up));
        EXPECT_EQ(x.axis, "+x") << x.evidence;
        // Levelling the -z scene with the detected rotation gives back the z-up room.
        PointCloud level = transformed(transformed(base, z_down), z.rotation.cast<float>());
        EXPECT_NEAR((level.positions[5] - base.positions[5]).norm(), 0.0f, 1e-4f);
    }
}

TEST(UpAxis, FindsATiltedUpDirection) {
    // A headset's start frame: the room turned 50 degrees about a skew axis.
    const Eigen::Matrix3f tilt =
        Eigen::AngleAxisf(50 * M_PI / 180, Eigen::Vector3f(1, 2, 0.5).normalized())
            .toRotationMatrix();
    for (bool normals : {false, true}) {
        SCOPED_TRACE(normals ? "with normals" : "points only");
        UpGuess g = detect_up_axis(transformed(room(0.04, normals), tilt));
        const Vec3d truth = (tilt * Vec3f::UnitZ()).cast<double>();
        EXPECT_GT(g.direction.dot(truth), std::cos(2 * M_PI / 180)) << g.evidence;
        EXPECT_NEAR((g.rotation * truth - Vec3d::UnitZ()).norm(), 0.0, 0.04);
        EXPECT_NEAR(g.rotation.determinant(), 1.0, 1e-9);
    }
}

TEST(UpAxis, OutwardFacingNormalsGiveTheSameSign) {
    // Some meshes wind their faces the other way: every normal points out of the room.
    PointCloud c = room(0.04, true);
    for (auto& n : c.normals) n = -n;
    EXPECT_EQ(detect_up_axis(c).axis, "+z");
    Eigen::Matrix3f z_down;
    z_down << 1, 0, 0, 0, -1, 0, 0, 0, -1;
    EXPECT_EQ(detect_up_axis(transformed(c, z_down)).axis, "-z");
}

// An empty room (a flat before renovation): walls with three doorways whose heads, strips a wall
// deep 2.05 m above the floor, are the only horizontal surfaces between floor and ceiling. The
// heads face down, as the ceiling does; the floor is still found below.
PointCloud empty_room_with_door_heads(double step) {
    PointCloud c;
    auto add = [&](double x, double y, double z, Vec3f n) {
        c.positions.emplace_back(static_cast<float>(x), static_cast<float>(y),
                                 static_cast<float>(z));
        c.normals.push_back(n);
    };
    const double w = 5, d = 4, h = 2.5, head = 2.05, t = 0.15;  // t: the wall's depth
    auto in_door = [](double s) { return (s > 0.6 && s < 1.5) || (s > 2.6 && s < 3.5); };
    for (double x = 0; x <= w; x += step) {
        for (double y = 0; y <= d; y += step) {
            add(x, y, 0, Vec3f::UnitZ());
            add(x, y, h, -Vec3f::UnitZ());
        }
    }
    for (double z = 0; z <= h; z += step) {
        for (double x = 0; x <= w; x += step) {
            if (!in_door(x) || z > head) add(x, 0, z, Vec3f::UnitY());
            add(x, d, z, -Vec3f::UnitY());
        }
        for (double y = 0; y <= d; y += step) {
            add(0, y, z, Vec3f::UnitX());
            if (!(y > 1.5 && y < 2.4) || z > head) add(w, y, z, -Vec3f::UnitX());
        }
    }
    for (double s = 0; s <= w; s += step) {  // heads of the doorways in the walls y = 0, x = w
        for (double e = 0; e <= t; e += step) {
            if (in_door(s)) add(s, -e, head, -Vec3f::UnitZ());
            if (s > 1.5 && s < 2.4) add(w + e, s, head, -Vec3f::UnitZ());
        }
    }
    return c;
}

TEST(UpAxis, DoorHeadsInAnEmptyRoomDoNotTurnItUpsideDown) {
    const PointCloud c = empty_room_with_door_heads(0.03);
    UpGuess up = detect_up_axis(c);
    EXPECT_EQ(up.axis, "+z") << up.evidence;
    Eigen::Matrix3f z_down;
    z_down << 1, 0, 0, 0, -1, 0, 0, 0, -1;
    UpGuess down = detect_up_axis(transformed(c, z_down));
    EXPECT_EQ(down.axis, "-z") << down.evidence;
}

TEST(UpAxis, AnAtticsPitchedRoofKeepsZUp) {
    // A 6 m long attic room 4 m wide: knee walls 1.2 m high, roof pitched at 40 degrees to a 2.9 m
    // ridge along x, gable walls at both ends. Every surface but the gables contains the ridge
    // direction, so x also reads as a tidy axis; the floor is what makes z up.
    PointCloud c;
    const double step = 0.04, len = 6, half = 2, knee = 1.2, pitch = 40 * M_PI / 180;
    const double ridge = knee + half * std::tan(pitch);
    auto add = [&](double x, double y, double z) {
        c.positions.emplace_back(static_cast<float>(x), static_cast<float>(y),
                                 static_cast<float>(z));
    };
    for (double x = 0; x <= len; x += step) {
        for (double y = -half; y <= half; y += step) {
            add(x, y, 0);
            add(x, y, knee + (half - std::abs(y)) * std::tan(pitch));  // the roof's two slopes
        }
        for (double z = 0; z <= knee; z += step) add(x, -half, z), add(x, half, z);
    }
    for (double y = -half; y <= half; y += step) {
        for (double z = 0; z <= knee + (half - std::abs(y)) * std::tan(pitch); z += step)
            add(0, y, z), add(len, y, z);
    }
    UpGuess g = detect_up_axis(c);
    EXPECT_EQ(g.axis, "+z") << g.evidence;
    EXPECT_NEAR(g.ceiling_at - g.floor_at, ridge, 1.0) << g.evidence;
}

// A flat of rooms in a 3 x 3 grid (3.2, 1.3 and 4.0 m along x, 3.0, 1.2 and 3.6 m along y: rooms
// with corridors between them; walls 0.12 m thick, 2.6 m high), seen as a short-range sensor sees
// it: walls sampled every 4 cm, floor and ceiling every 12 cm. Along x and y the two walls of one
// room also read as a floor and a ceiling a storey apart, and face more of the surface; but they
// enclose a part of the flat, where the floor and ceiling enclose all of it. (Rooms of storey
// width in a row with no corridor would stack like storeys: only gravity's evidence tells them.)
PointCloud grid_of_rooms() {
    PointCloud c;
    auto add = [&](double x, double y, double z) {
        c.positions.emplace_back(static_cast<float>(x), static_cast<float>(y),
                                 static_cast<float>(z));
    };
    const double xs[] = {3.2, 1.3, 4.0}, ys[] = {3.0, 1.2, 3.6};
    const double height = 2.6, wall = 0.12, fine = 0.04, coarse = 0.12;
    double x0 = 0;
    for (double w : xs) {
        double y0 = 0;
        for (double d : ys) {
            for (double x = x0; x <= x0 + w; x += coarse) {
                for (double y = y0; y <= y0 + d; y += coarse) add(x, y, 0), add(x, y, height);
            }
            for (double z = 0; z <= height; z += fine) {
                for (double y = y0; y <= y0 + d; y += fine) add(x0, y, z), add(x0 + w, y, z);
                for (double x = x0; x <= x0 + w; x += fine) add(x, y0, z), add(x, y0 + d, z);
            }
            y0 += d + wall;
        }
        x0 += w + wall;
    }
    return c;
}

TEST(UpAxis, AFlatOfRoomsKeepsTheAxisItsFloorAndCeilingEnclose) {
    const PointCloud c = grid_of_rooms();
    EXPECT_EQ(detect_up_axis(c).axis, "+z") << detect_up_axis(c).evidence;
    Eigen::Matrix3f tilt = Eigen::AngleAxisf(0.6f, Vec3f(1, 2, 0.5).normalized()).matrix();
    const UpGuess g = detect_up_axis(transformed(c, tilt));
    EXPECT_GT(std::abs(g.direction.dot((tilt * Vec3f::UnitZ()).cast<double>())), 0.99)
        << g.evidence;
}

TEST(UpAxis, UpVectorsAreAccepted) {
    const Eigen::Matrix3d r = up_rotation("0,2,0");
    EXPECT_NEAR((r * Vec3d::UnitY() - Vec3d::UnitZ()).norm(), 0.0, 1e-12);
    const Vec3d v = Vec3d(0.3, 0.9, 0.1).normalized();
    EXPECT_NEAR((up_rotation("0.3,0.9,0.1") * v - Vec3d::UnitZ()).norm(), 0.0, 1e-12);
    EXPECT_NEAR((up_rotation("0,0,-1") * -Vec3d::UnitZ() - Vec3d::UnitZ()).norm(), 0.0, 1e-12);
    EXPECT_THROW(up_rotation("0,0,0"), UsageError);
    EXPECT_THROW(up_rotation("1,2"), UsageError);
    EXPECT_THROW(up_rotation("1,2,3,4"), UsageError);
}

TEST(UpAxis, TooFewPointsFallsBack) {
    PointCloud c;
    c.positions = {Vec3f(0, 0, 0), Vec3f(1, 1, 1)};
    UpGuess g = detect_up_axis(c);
    EXPECT_EQ(g.axis, "+z");
    EXPECT_FALSE(g.evidence.empty());
}

}  // namespace
}  // namespace floorscan::cloud
