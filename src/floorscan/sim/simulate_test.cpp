#include "floorscan/sim/simulate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "floorscan/core/error.h"
#include "floorscan/core/geometry.h"
#include "floorscan/core/threads.h"
#include "floorscan/io/reader.h"
#include "floorscan/sim/presets.h"
#include "floorscan/sim/scene.h"
#include "support/test_support.h"

namespace floorscan::sim {
namespace {

using floorscan::testing::read_text;
using floorscan::testing::temp_dir;

double distance_to_edges(const std::vector<Vec2>& poly, const Vec2& p) {
    double best = 1e300;
    for (std::size_t i = 0, n = poly.size(); i < n; ++i) {
        Vec2 a = poly[i], ab = poly[(i + 1) % n] - a;
        double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
        best = std::min(best, (a + t * ab - p).norm());
    }
    return best;
}

CaptureOptions small_capture(const std::string& sensor, std::size_t points) {
    CaptureOptions c;
    c.sensor = sensor;
    c.points = points;
    c.seed = 3;
    return c;
}

TEST(Capture, SameSeedSameCloudWhateverTheThreads) {
    Scene scene = build_scene(preset_layout("apartment-2"));
    CaptureOptions c = small_capture("kinect_v2", 10000);
    c.drift = 1;
    c.outliers = 0.02;
    set_thread_count(1);
    CaptureResult a = capture_scene(scene, c);
    set_thread_count(2);
    CaptureResult b = capture_scene(scene, c);
    set_thread_count(0);
    ASSERT_EQ(a.cloud.size(), 10000u);
    ASSERT_EQ(a.cloud.size(), b.cloud.size());
    for (std::size_t i = 0; i < a.cloud.size(); ++i) {
        ASSERT_EQ(a.cloud.positions[i], b.cloud.positions[i]) << i;
        ASSERT_EQ(a.cloud.colors[i], b.cloud.colors[i]) << i;
    }
    c.seed = 4;
    CaptureResult other = capture_scene(scene, c);
    EXPECT_NE(other.cloud.positions[100], a.cloud.positions[100]);
}

TEST(Capture, WalksThroughEveryRoomAtHandHeight) {
    Scene scene = build_scene(preset_layout("apartment-4"));
    auto stops = plan_walk(scene, "kinect_v1", 1);
    ASSERT_FALSE(stops.empty());
    for (const auto& room : scene.rooms) {
        bool visited = std::any_of(stops.begin(), stops.end(), [&](const SensorStop& s) {
            return geometry::point_in_polygon(Vec2(s.position.x(), s.position.y()), room.polygon);
        });
        EXPECT_TRUE(visited) << room.name;
    }
    for (const auto& s : stops) {
        EXPECT_GE(s.position.z(), 1.0);
        EXPECT_LE(s.position.z(), 1.6);
    }
    EXPECT_GT(stops.back().segment, scene.rooms.size() - 1);
}

TEST(Capture, OnlyVisibleSurfacesReturnPoints) {
    // A cupboard against a wall: with an ideal sensor the wall face behind it gets no points, the
    // wall above it and the cupboard's front do.
    Layout l = preset_layout("room-medium");
    LayoutFurniture tall;
    tall.kind = FurnitureKind::kCupboard;
    tall.wall = "w1";  // centre line x = 4.275, inner face x = 4.2; runs from y = -0.075
    tall.at = 1.8;
    tall.side = 1;
    tall.size = Eigen::Vector3d(1.6, 0.5, 1.8);
    l.levels[0].furniture.push_back(tall);
    validate_layout(l, "test");
    Scene scene = build_scene(l);
    CaptureOptions c = small_capture("ideal", 30000);
    c.window_returns = 0;
    CaptureResult r = capture_scene(scene, c);
    int hidden = 0, above = 0, front = 0;
    for (const auto& p : r.cloud.positions) {
        bool in_span = p.y() > 1.0 && p.y() < 2.4;
        bool on_wall = std::abs(p.x() - 4.2) < 1e-4;
        if (in_span && on_wall && p.z() < 1.75) ++hidden;
        if (in_span && on_wall && p.z() > 2.15) ++above;
        if (in_span && std::abs(p.x() - (4.2 - 0.505)) < 1e-4 && p.z() < 1.75) ++front;
    }
    EXPECT_EQ(hidden, 0);
    EXPECT_GT(above, 20);
    EXPECT_GT(front, 100);
}

struct Transformed {
    model::FloorPlan gt;
    std::vector<Eigen::Vector3d> points_in_plan;
};

Transformed simulate_and_read_back(const std::string& dir, const std::string& preset,
                                   const std::string& sensor, const OutputOptions& out,
                                   std::size_t points = 20000) {
    SimulateOptions o;
    o.capture = small_capture(sensor, points);
    o.capture.window_returns = 0;
    o.output = out;
    SimulateResult r = simulate_to_folder(preset_layout(preset), o, dir);
    EXPECT_EQ(r.points, points);
    Transformed t;
    t.gt = model::load_plan(dir + "/gt.json");
    io::Scan scan = io::read_scan(r.cloud_path);
    EXPECT_EQ(scan.cloud.size(), points);
    for (const auto& p : scan.cloud.positions) {
        t.points_in_plan.push_back(
            t.gt.frame.plan_from_input(scan.cloud.origin + p.cast<double>()));
    }
    return t;
}

// Points near the walls lie on the room polygon edges (the GT inner faces), within the noise.
void expect_walls_on_gt_faces(const Transformed& t, double tolerance, double median_tolerance,
                              double z0 = 0.2, double z1 = 2.0) {
    const model::Level& level = t.gt.levels.at(0);
    std::vector<double> dists;
    for (const auto& p : t.points_in_plan) {
        if (p.z() < level.floor_z + z0 || p.z() > level.floor_z + z1) continue;
        for (const auto& room : level.rooms) {
            double d = distance_to_edges(room.polygon, p.head<2>());
            if (d < 0.08) dists.push_back(d);
        }
    }
    ASSERT_GT(dists.size(), 500u);
    std::sort(dists.begin(), dists.end());
    EXPECT_LT(dists[dists.size() / 2], median_tolerance);
    EXPECT_LT(dists[static_cast<std::size_t>(0.95 * dists.size())], tolerance);
}

TEST(Simulate, GroundTruthFrameMapsTheFileOntoThePlan) {
    OutputOptions out;
    out.rotate_deg = 33;
    out.offset = Eigen::Vector3d(12.5, -4, 1.5);
    out.units = "mm";
    out.up = "+y";
    out.format = "ply";
    Transformed t = simulate_and_read_back(temp_dir("frame"), "room-medium", "ideal", out);
    EXPECT_EQ(t.gt.schema, "floorscan.gt/1");
    EXPECT_DOUBLE_EQ(t.gt.frame.scale_to_m, 0.001);
    ASSERT_EQ(t.gt.levels[0].rooms.size(), 1u);
    EXPECT_NEAR(t.gt.levels[0].rooms[0].area_m2, 4.2 * 3.6, 1e-9);
    // Ideal sensor: exact up to float storage of millimetres.
    expect_walls_on_gt_faces(t, 2e-4, 1e-4);
    for (const auto& p : t.points_in_plan) {
        ASSERT_GT(p.z(), -1e-3);
        ASSERT_LT(p.z(), 2.6 + 1e-3);
    }
}

TEST(Simulate, KinectNoiseStaysNearTheFaces) {
    OutputOptions out;
    out.rotate_deg = -71;
    out.format = "pcd";
    Transformed t = simulate_and_read_back(temp_dir("kinect"), "room-small", "kinect_v1", out);
    expect_walls_on_gt_faces(t, 0.03, 0.008);
}

TEST(Simulate, ApartmentWallsMeetTheRoomPolygonsAtEveryJoint) {
    // T junctions, L corridors, lintels: with an ideal sensor the wall points of every room lie on
    // its GT polygon. The band above the door heads and below the ceiling holds nothing but walls.
    OutputOptions out;
    out.rotate_deg = 12;
    out.format = "ply";
    Transformed t =
        simulate_and_read_back(temp_dir("apartment"), "apartment-4", "ideal", out, 40000);
    expect_walls_on_gt_faces(t, 2e-4, 1e-4, 2.15, 2.5);
}

TEST(Simulate, WritesEveryFormatTheReadersAccept) {
    std::string dir = temp_dir("formats");
    for (const auto& format : output_formats()) {
        SCOPED_TRACE(format);
        SimulateOptions o;
        o.capture = small_capture("realsense_d435", 2000);
        o.output.format = format;
        std::string sub = dir + "/" + format;
        SimulateResult r = simulate_to_folder(preset_layout("room-small"), o, sub);
        EXPECT_EQ(r.cloud_path, sub + "/scan." + format_extension(format));
        ASSERT_GT(std::filesystem::file_size(r.cloud_path), 100u);
        io::Scan scan;
        try {
            scan = io::read_scan(r.cloud_path);
        } catch (const Error& e) {
            // Readers still being written elsewhere say so; everything else is a failure.
            if (std::string(e.what()).find("not built yet") == std::string::npos) throw;
            continue;
        }
        if (is_mesh_format(format)) {
            ASSERT_TRUE(scan.mesh.has_value());
            EXPECT_GT(scan.mesh->triangles.size(), 10u);
        } else if (format == "voxels") {
            EXPECT_GT(scan.cloud.size(), 100u);
            EXPECT_LT(scan.cloud.size(), 2000u);
        } else {
            EXPECT_EQ(scan.cloud.size(), 2000u);
        }
        EXPECT_TRUE(std::filesystem::exists(sub + "/gt.json"));
        Layout again = load_layout(sub + "/layout.json");
        EXPECT_EQ(again.levels[0].walls.size(), 4u);
    }
}

TEST(Simulate, OptionsAreValidated) {
    SimulateOptions o;
    o.output.format = "e58";
    EXPECT_THROW(o.validate(), UsageError);
    o.output.format = "e57";  // metres by the format's definition
    o.output.units = "cm";
    EXPECT_THROW(o.validate(), UsageError);
    o = SimulateOptions();
    o.output.units = "in";
    EXPECT_THROW(o.validate(), UsageError);
    o = SimulateOptions();
    o.capture.sensor = "lidar9000";
    EXPECT_THROW(o.validate(), UsageError);
    o = SimulateOptions();
    o.capture.outliers = 0.9;
    EXPECT_THROW(o.validate(), UsageError);
    o = SimulateOptions();
    for (const char* bad : {"up", "+w", "0,0,0", "1,2", "nan,0,1"}) {
        o.output.up = bad;
        EXPECT_THROW(o.validate(), UsageError) << bad;
    }
    o = SimulateOptions();
    o.output.voxel_m = 0;
    EXPECT_THROW(o.validate(), UsageError);
    o = SimulateOptions();
    EXPECT_NO_THROW(o.validate());
}

TEST(Simulate, AnyUpDirectionMapsBackOntoTheFloor) {
    // Every axis and a tilted vector: gt.json's frame takes the file back to the world, floor at
    // z = 0, and the file's up is the direction asked for.
    for (const char* up : {"+z", "-z", "+x", "-x", "+y", "-y", "0.3,0.9,0.1", "-0.5,0.2,-0.8"}) {
        SCOPED_TRACE(up);
        OutputOptions out;
        out.up = up;
        out.rotate_deg = 21;
        out.units = "cm";
        Transformed t = simulate_and_read_back(temp_dir("up"), "room-medium", "ideal", out);
        expect_walls_on_gt_faces(t, 2e-4, 1e-4);
        double lowest = 1e9;
        for (const auto& p : t.points_in_plan) lowest = std::min(lowest, p.z());
        EXPECT_NEAR(lowest, 0, 1e-3);
        Eigen::Vector3d wanted;
        out.up_spin_deg = t.gt.input.value("up_spin_deg", 0.0);
        Eigen::Vector3d file_up = up_matrix(out) * Eigen::Vector3d::UnitZ();
        Eigen::Vector3d world_up = t.gt.frame.rotation * file_up;
        EXPECT_NEAR(world_up.z(), 1, 1e-9);
        EXPECT_NEAR(t.gt.frame.rotation.determinant(), 1, 1e-9);
        if (std::string(up).size() > 2) {
            std::sscanf(up, "%lf,%lf,%lf", &wanted.x(), &wanted.y(), &wanted.z());
            EXPECT_NEAR(file_up.dot(wanted.normalized()), 1, 1e-9);
            EXPECT_TRUE(t.gt.input.contains("up_spin_deg"));
        }
    }
}

TEST(Simulate, VoxelMapsAndFusedMeshesLieOnTheSurfaces) {
    for (const char* format : {"voxels", "coarse-mesh"}) {
        SCOPED_TRACE(format);
        SimulateOptions o;
        o.capture = small_capture("ideal", 200000);
        o.capture.window_returns = 0;
        o.output.format = format;
        std::string dir = temp_dir(format);
        SimulateResult r = simulate_to_folder(preset_layout("room-small"), o, dir);
        io::Scan scan = io::read_scan(r.cloud_path);
        std::vector<Vec3f> points = scan.mesh ? scan.mesh->vertices : scan.cloud.positions;
        ASSERT_GT(points.size(), 500u);
        // room-small: interior 3.0 x 2.5 m from (0, 0), ceiling 2.6 m. Every voxel centre or mesh
        // vertex is within one voxel of a floor, ceiling or wall face (or beyond the walls, where
        // the rays leave through the door and window).
        std::size_t near = 0;
        for (const auto& q : points) {
            Eigen::Vector3d p = q.cast<double>() + scan.cloud.origin;
            double d = std::min({std::abs(p.z()), std::abs(p.z() - 2.6), std::abs(p.x()),
                                 std::abs(p.x() - 3.0), std::abs(p.y()), std::abs(p.y() - 2.5)});
            near += d < 0.08;
        }
        EXPECT_GT(near, 0.97 * points.size());
        if (scan.mesh) {
            // Fused faces look toward where the rays came from: floor faces up.
            std::size_t up = 0, floor = 0;
            for (const auto& t : scan.mesh->triangles) {
                Vec3f a = scan.mesh->vertices[t[0]], b = scan.mesh->vertices[t[1]],
                      c = scan.mesh->vertices[t[2]];
                if (std::max({a.z(), b.z(), c.z()}) > 0.05) continue;
                ++floor;
                up += (b - a).cross(c - a).z() > 0;
            }
            ASSERT_GT(floor, 100u);
            EXPECT_GT(up, 0.95 * floor);
        }
    }
}

TEST(RandomApartment, PlausibleForManySeeds) {
    for (int rooms : {1, 2, 4, 6}) {
        for (std::uint64_t seed : {1, 2, 3}) {
            SCOPED_TRACE(std::to_string(rooms) + " rooms, seed " + std::to_string(seed));
            RandomApartmentOptions o;
            o.rooms = rooms;
            o.seed = seed;
            Layout l = random_apartment(o);
            Scene s = build_scene(l);
            model::FloorPlan gt = ground_truth(l, s);
            const auto& level = gt.levels.at(0);
            std::size_t expected_rooms = rooms == 1 ? 1 : rooms + 1;
            ASSERT_EQ(level.rooms.size(), expected_rooms);
            bool bathroom = false, corridor = false;
            for (const auto& r : level.rooms) {
                EXPECT_GT(r.area_m2, 2.0);
                bathroom |= r.name == "Bathroom";
                corridor |= r.name == "Corridor";
            }
            EXPECT_EQ(bathroom, rooms > 1);
            EXPECT_EQ(corridor, rooms > 1);
            std::size_t doors = std::count_if(
                level.openings.begin(), level.openings.end(),
                [](const model::Opening& op) { return op.type == model::OpeningType::kDoor; });
            EXPECT_GE(doors, rooms > 1 ? static_cast<std::size_t>(rooms + 1) : 1u);
            // Every room but the corridor reaches the corridor through an open door.
            for (std::size_t r = 0; rooms > 1 && r < s.rooms.size(); ++r) {
                if (s.rooms[r].name == "Corridor") continue;
                bool linked = std::any_of(s.doors.begin(), s.doors.end(), [&](const SceneDoor& d) {
                    return (d.room_left == static_cast<int>(r) ||
                            d.room_right == static_cast<int>(r)) &&
                           d.room_left >= 0 && d.room_right >= 0;
                });
                EXPECT_TRUE(linked) << s.rooms[r].name;
            }
        }
    }
    RandomApartmentOptions a, b;
    a.seed = b.seed = 9;
    EXPECT_EQ(to_json(random_apartment(a)).dump(), to_json(random_apartment(b)).dump());
}

}  // namespace
}  // namespace floorscan::sim
