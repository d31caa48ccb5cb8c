#include "floorscan/rooms/openings.h"

#include <gtest/gtest.h>

#include <functional>
#include <random>

#include "floorscan/cloud/level.h"
#include "floorscan/cloud/normals.h"
#include "floorscan/cloud/synthetic.h"
#include "floorscan/cloud/voxel.h"
#include "floorscan/core/error.h"
#include "floorscan/walls/storey_walls.h"

namespace floorscan::rooms {
namespace {

// A closed door's leaf behind a hole in the face of the wall along y = 0 (room at y > 0): a panel
// `recess` behind the face from 1 cm above the floor to 5 mm below the head, as the simulator
// and real doors have it, and the jambs between the face and the leaf.
struct Leaf {
    double x0 = 0, x1 = 0, top = 2.05, recess = 0.02;
};

void add_leaf(PointCloud& cloud, const Leaf& leaf, const cloud::SyntheticScene& scene) {
    std::mt19937 rng(scene.seed + 99);
    std::uniform_real_distribution<double> unit(0, 1);
    std::normal_distribution<double> noise(0, scene.noise);
    const double density = 1 / (scene.spacing * scene.spacing);
    const double z0 = scene.floor_z + 0.01, z1 = scene.floor_z + leaf.top - 0.005;
    auto add = [&](double x, double y, double z) {
        cloud.positions.emplace_back(x + noise(rng), y + noise(rng), z + noise(rng));
    };
    auto n_leaf = static_cast<std::size_t>((leaf.x1 - leaf.x0) * (z1 - z0) * density);
    for (std::size_t k = 0; k < n_leaf; ++k) {
        add(leaf.x0 + unit(rng) * (leaf.x1 - leaf.x0), -leaf.recess, z0 + unit(rng) * (z1 - z0));
    }
    auto n_jamb = static_cast<std::size_t>(leaf.recess * leaf.top * density);
    for (double x : {leaf.x0, leaf.x1}) {
        for (std::size_t k = 0; k < n_jamb; ++k) {
            add(x, -unit(rng) * leaf.recess, scene.floor_z + unit(rng) * leaf.top);
        }
    }
}

// The plan pipeline's steps up to the openings (voxel grid, normals, levelling, faces, walls).
// The openings options follow the measured point spacing, as in the plan pipeline.
std::vector<model::Opening> openings_of(const PointCloud& scan, const OpeningOptions& options = {},
                                        bool split_paired_walls = false) {
    PointCloud cloud = cloud::voxel_downsample(scan, 0.015);
    cloud::estimate_normals(cloud);
    auto storey = cloud::level_cloud(cloud).storeys.at(0);
    Bounds3 b = bounds_of(cloud);
    walls::StoreyWalls found = walls::detect_storey_walls(
        cloud, storey, {b.min.head<2>(), b.max.head<2>()}, -cloud.origin, {}, 0.05);
    auto& faces = found.faces;
    auto& wall_list = found.walls;
    // Each wall with two faces also as a wall of its second face alone, as the walls step gives
    // one side of a wall that drift set apart from the other.
    const std::size_t n_walls = wall_list.size();
    for (std::size_t i = 0; split_paired_walls && i < n_walls; ++i) {
        if (wall_list[i].face_b < 0) continue;
        walls::WallFaces side = wall_list[i];
        side.wall.id += "b";
        side.face_a = side.face_b;
        side.face_b = -1;
        wall_list.push_back(side);
    }
    return find_openings(wall_list, faces, cloud, storey.floor_z, storey.ceiling_low_z,
                         options.for_spacing(found.spacing));
}

std::vector<model::Opening> of_type(const std::vector<model::Opening>& all,
                                    model::OpeningType type) {
    std::vector<model::Opening> out;
    for (const auto& o : all) {
        if (o.type == type) out.push_back(o);
    }
    return out;
}

cloud::SyntheticScene room(double noise, double spacing = 0.02) {
    cloud::SyntheticScene scene;
    scene.rooms = {cloud::rectangle(0, 0, 4, 3)};
    scene.noise = noise;
    scene.spacing = spacing;
    return scene;
}

cloud::SyntheticOpening door_at(double x, double width) {
    cloud::SyntheticOpening o;
    o.center = Vec2d(x, 0);
    o.width = width;
    o.bottom = 0;
    o.top = 2.05;
    o.depth = 0.1;
    return o;
}

cloud::SyntheticOpening window_at(Vec2d center, double width, double bottom, double top) {
    cloud::SyntheticOpening window;
    window.center = center;
    window.width = width;
    window.bottom = bottom;
    window.top = top;
    window.depth = 0.1;
    return window;
}

TEST(Openings, OpenDoorAndWindowWithTheirSizes) {
    auto scene = room(0.003);
    scene.openings.push_back(door_at(1.5, 0.9));
    scene.openings.push_back(window_at(Vec2d(2.2, 3), 1.2, 0.9, 2.1));
    auto found = openings_of(cloud::make_synthetic_scan(scene));
    auto doors = of_type(found, model::OpeningType::kDoor);
    auto windows = of_type(found, model::OpeningType::kWindow);
    ASSERT_EQ(doors.size(), 1u);
    EXPECT_NEAR(doors[0].center.x(), 1.5, 0.03);
    EXPECT_NEAR(doors[0].width_m, 0.9, 0.03);
    EXPECT_NEAR(doors[0].top_m, 2.05, 0.05);
    ASSERT_EQ(windows.size(), 1u);
    EXPECT_NEAR(windows[0].center.x(), 2.2, 0.03);
    EXPECT_NEAR(windows[0].width_m, 1.2, 0.03);
    EXPECT_NEAR(windows[0].bottom_m, 0.9, 0.03);
    EXPECT_NEAR(windows[0].top_m, 2.1, 0.03);
}

// Two rooms side by side, a 0.8 m door at x 2.6 in the 15 cm wall between them.
cloud::SyntheticScene two_rooms_with_a_door() {
    cloud::SyntheticScene scene = room(0.003);
    scene.rooms.push_back(cloud::rectangle(0, 3.15, 4, 6));
    cloud::SyntheticOpening door = door_at(2.6, 0.8);
    door.center = Vec2d(2.6, 3.075);
    door.depth = 0.15;
    scene.openings.push_back(door);
    return scene;
}

TEST(Openings, DoorBetweenTwoRoomsWithinThreeCentimetres) {
    const cloud::SyntheticScene scene = two_rooms_with_a_door();
    auto doors = of_type(openings_of(cloud::make_synthetic_scan(scene)), model::OpeningType::kDoor);
    ASSERT_EQ(doors.size(), 1u);
    EXPECT_NEAR(doors[0].center.x(), 2.6, 0.03);
    EXPECT_NEAR(doors[0].center.y(), 3.075, 0.03);
    EXPECT_NEAR(doors[0].width_m, 0.8, 0.03);
}

TEST(Openings, ADoorInTwoWallsOfOneSideIsOneDoor) {
    const cloud::SyntheticScene scene = two_rooms_with_a_door();
    auto doors = of_type(openings_of(cloud::make_synthetic_scan(scene), {}, true),
                         model::OpeningType::kDoor);
    ASSERT_EQ(doors.size(), 1u);
    EXPECT_EQ(doors[0].id, "d1");
    EXPECT_NEAR(doors[0].center.x(), 2.6, 0.03);
    EXPECT_NEAR(doors[0].width_m, 0.8, 0.03);
}

TEST(Openings, ClosedDoorIsARecessedLeafUnderALintel) {
    for (double noise : {0.003, 0.012}) {
        SCOPED_TRACE(noise);
        auto scene = room(noise);
        scene.openings.push_back(door_at(1.2, 0.85));
        PointCloud scan = cloud::make_synthetic_scan(scene);
        add_leaf(scan, {0.775, 1.625, 2.05, 0.02}, scene);
        auto found = openings_of(scan);
        auto doors = of_type(found, model::OpeningType::kDoor);
        ASSERT_EQ(doors.size(), 1u);
        EXPECT_NEAR(doors[0].center.x(), 1.2, 0.03);
        EXPECT_NEAR(doors[0].center.y(), 0, 0.1);
        EXPECT_NEAR(doors[0].width_m, 0.85, 0.03);
        EXPECT_NEAR(doors[0].top_m, 2.05, 0.05);
        EXPECT_EQ(of_type(found, model::OpeningType::kWindow).size(), 0u);
    }
}

// A door gap in the wall y = 0 of the room at x = 1.5, 0.9 m wide, its head at `head` (the
// opening cut to 2.45 m and face points added above the head).
PointCloud door_under(const std::function<double(double)>& head, cloud::SyntheticScene& scene) {
    cloud::SyntheticOpening gap = door_at(1.5, 0.9);
    gap.top = 2.45;
    scene.openings.push_back(gap);
    PointCloud scan = cloud::make_synthetic_scan(scene);
    std::mt19937 rng(scene.seed + 7);
    std::uniform_real_distribution<double> unit(0, 1);
    const double x0 = 1.05, area = 0.9 * gap.top;
    const auto n = static_cast<std::size_t>(area / (scene.spacing * scene.spacing));
    for (std::size_t k = 0; k < n; ++k) {
        const double x = x0 + 0.9 * unit(rng), z = gap.top * unit(rng);
        if (z >= head(x)) scan.positions.emplace_back(x, 0.0, scene.floor_z + z);
    }
    return scan;
}

// The cloud without its floor points in front of the wall y = 0 from x0 to x1, up to 0.7 m.
PointCloud without_floor(const PointCloud& scan, double floor_z, double x0, double x1) {
    PointCloud kept;
    for (const Vec3f& p : scan.positions) {
        const bool hidden = std::abs(p.z() - floor_z) < 0.01 && p.x() > x0 && p.x() < x1 &&
                            p.y() > 0 && p.y() < 0.7;
        if (!hidden) kept.positions.push_back(p);
    }
    return kept;
}

TEST(Openings, AGapUnderARisingHeadIsNoDoor) {
    // A stair's flight behind a wall, the floor in front of the gap unseen: the gap's head rises
    // with its pitch (0.7, 35 degrees) from 1.85 m. With a level head at 2.05 m the same gap is
    // a door.
    auto scene = room(0.003);
    auto rising = door_under([](double x) { return 1.85 + 0.7 * (x - 1.05); }, scene);
    rising = without_floor(rising, scene.floor_z, 0.9, 2.1);
    EXPECT_EQ(of_type(openings_of(rising), model::OpeningType::kDoor).size(), 0u);
    scene = room(0.003);
    auto level =
        without_floor(door_under([](double) { return 2.05; }, scene), scene.floor_z, 0.9, 2.1);
    auto doors = of_type(openings_of(level), model::OpeningType::kDoor);
    ASSERT_EQ(doors.size(), 1u);
    EXPECT_NEAR(doors[0].center.x(), 1.5, 0.03);
    EXPECT_NEAR(doors[0].top_m, 2.05, 0.05);
}

TEST(Openings, AGapWithoutFloorInFrontNeedsAClearHead) {
    // A door gap whose head (2.05 m) has stray points under it in most columns (a noisy sensor):
    // a door while the floor in front is seen, even with its left third unseen (a chair's
    // foot); with the floor in front (to 0.7 m) unseen, as under a stair's flight, the head is
    // not clear enough for a door.
    for (double hidden_to_x : {0.0, 1.35, 2.1}) {
        SCOPED_TRACE(hidden_to_x);
        auto scene = room(0.003);
        scene.openings.push_back(door_at(1.5, 0.9));
        PointCloud kept =
            without_floor(cloud::make_synthetic_scan(scene), scene.floor_z, 0.9, hidden_to_x);
        std::mt19937 rng(5);
        std::uniform_real_distribution<double> unit(0, 1);
        for (int k = 0; k < 60; ++k) {
            kept.positions.emplace_back(1.1 + 0.8 * unit(rng), 0.0, 1.82 + 0.15 * unit(rng));
        }
        auto doors = of_type(openings_of(kept), model::OpeningType::kDoor);
        ASSERT_EQ(doors.size(), hidden_to_x < 2 ? 1u : 0u);
        if (!doors.empty()) {
            EXPECT_NEAR(doors[0].center.x(), 1.5, 0.03);
        }
    }
}

TEST(Openings, ALeafDeeperThanTheRecessRangeIsStillADoor) {
    // The leaf at the far side of a thick wall seen from one side only: 9 cm (its noise straddles
    // max_recess_m) and 25 cm (behind the image's depth: seen through the face) behind the face.
    for (double recess : {0.09, 0.25}) {
        SCOPED_TRACE(recess);
        auto scene = room(0.004);
        scene.openings.push_back(door_at(1.2, 0.85));
        PointCloud scan = cloud::make_synthetic_scan(scene);
        add_leaf(scan, {0.775, 1.625, 2.05, recess}, scene);
        auto doors = of_type(openings_of(scan), model::OpeningType::kDoor);
        ASSERT_EQ(doors.size(), 1u);
        EXPECT_NEAR(doors[0].center.x(), 1.2, 0.03);
        EXPECT_NEAR(doors[0].width_m, 0.85, 0.03);
        EXPECT_NEAR(doors[0].top_m, 2.05, 0.05);
    }
}

TEST(Openings, SparseScansKeepTheirDoorsAndWindows) {
    // 3.5 and 5 cm point spacing (about 40 k points over a 50 m2 flat): the image cells follow
    // the spacing, so the faces are searched and their gaps found.
    for (double spacing : {0.035, 0.05}) {
        SCOPED_TRACE(spacing);
        auto scene = room(0.006, spacing);
        scene.openings.push_back(door_at(1.2, 0.85));
        scene.openings.push_back(window_at(Vec2d(2.2, 3), 1.2, 0.9, 2.1));
        auto found = openings_of(cloud::make_synthetic_scan(scene));
        auto doors = of_type(found, model::OpeningType::kDoor);
        auto windows = of_type(found, model::OpeningType::kWindow);
        ASSERT_EQ(doors.size(), 1u);
        EXPECT_NEAR(doors[0].center.x(), 1.2, 0.05);
        EXPECT_NEAR(doors[0].width_m, 0.85, 0.06);
        ASSERT_EQ(windows.size(), 1u);
        EXPECT_NEAR(windows[0].center.x(), 2.2, 0.05);
        EXPECT_NEAR(windows[0].width_m, 1.2, 0.06);
    }
}

TEST(Openings, NothingOnPlainWallsWithFurnitureInFront) {
    for (double noise : {0.003, 0.015}) {
        SCOPED_TRACE(noise);
        auto scene = room(noise);
        // A cupboard against one wall, a low sideboard and a sofa against others.
        scene.boxes.push_back({Vec2d(1.0, 0.02), Vec2d(2.0, 0.6), 1.9});
        scene.boxes.push_back({Vec2d(3.4, 0.5), Vec2d(3.98, 1.7), 0.9});
        scene.boxes.push_back({Vec2d(0.8, 2.1), Vec2d(2.8, 2.98), 0.85});
        auto found = openings_of(cloud::make_synthetic_scan(scene));
        EXPECT_EQ(found.size(), 0u);
    }
}

TEST(Openings, ShallowOrDeepPanelsAreNoDoor) {
    // A panel only 5 mm behind the face (a plaster setback) is no closed door.
    auto scene = room(0.003);
    scene.openings.push_back(door_at(1.2, 0.85));
    PointCloud scan = cloud::make_synthetic_scan(scene);
    add_leaf(scan, {0.775, 1.625, 2.05, 0.005}, scene);
    EXPECT_EQ(of_type(openings_of(scan), model::OpeningType::kDoor).size(), 0u);
}

TEST(Openings, SameOpeningsAtAnyDensity) {
    std::vector<std::vector<model::Opening>> results;
    for (double spacing : {0.02, 0.012, 0.006}) {
        auto scene = room(0.004, spacing);
        scene.openings.push_back(door_at(1.2, 0.85));
        scene.openings.push_back(window_at(Vec2d(4, 1.5), 1.0, 0.8, 2.0));
        PointCloud scan = cloud::make_synthetic_scan(scene);
        // Stray points in the doorway, in a share of the scan (like mixed pixels at depth edges).
        std::mt19937 rng(5);
        std::uniform_real_distribution<double> unit(0, 1);
        for (std::size_t k = 0; k < scan.size() / 20000; ++k) {
            scan.positions.emplace_back(0.8 + 0.8 * unit(rng), 0.03 * unit(rng) - 0.015,
                                        0.1 + 1.8 * unit(rng));
        }
        results.push_back(openings_of(scan));
    }
    for (std::size_t i = 0; i < results.size(); ++i) {
        SCOPED_TRACE(i);
        const auto& found = results[i];
        auto doors = of_type(found, model::OpeningType::kDoor);
        auto windows = of_type(found, model::OpeningType::kWindow);
        ASSERT_EQ(doors.size(), 1u);
        ASSERT_EQ(windows.size(), 1u);
        EXPECT_NEAR(doors[0].width_m, 0.85, 0.03);
        EXPECT_NEAR(windows[0].width_m, 1.0, 0.03);
        EXPECT_NEAR(windows[0].bottom_m, 0.8, 0.03);
        EXPECT_NEAR(windows[0].top_m, 2.0, 0.03);
    }
}

// Moves the points of the face y = 0 (and of what lies in or behind it) with x in [x0, x1) by dy
// along its normal, as SLAM drift moves the part of a wall that one room saw.
void shift_face(PointCloud& scan, double x0, double x1, double dy) {
    for (auto& p : scan.positions) {
        if (p.x() >= x0 && p.x() < x1 && p.y() > -0.1 && p.y() < 0.06) p.y() += dy;
    }
}

TEST(Openings, DoorsAreMeasuredAgainstTheFaceAroundThem) {
    // The part of the face around a closed door lies 12 mm in front of the rest of the wall: the
    // leaf is still 2 cm behind its own face.
    auto scene = room(0.003);
    scene.openings.push_back(door_at(1.2, 0.85));
    PointCloud scan = cloud::make_synthetic_scan(scene);
    add_leaf(scan, {0.775, 1.625, 2.05, 0.02}, scene);
    shift_face(scan, 0, 1.9, 0.012);
    auto doors = of_type(openings_of(scan), model::OpeningType::kDoor);
    ASSERT_EQ(doors.size(), 1u);
    EXPECT_NEAR(doors[0].center.x(), 1.2, 0.03);
    EXPECT_NEAR(doors[0].width_m, 0.85, 0.03);

    // Beside an open door the face of the next room's part lies 15 mm behind: no recess, so the
    // door does not run on into it.
    scene = room(0.003);
    scene.openings.push_back(door_at(1.2, 0.85));
    scan = cloud::make_synthetic_scan(scene);
    shift_face(scan, 1.75, 4.1, -0.015);
    doors = of_type(openings_of(scan), model::OpeningType::kDoor);
    ASSERT_EQ(doors.size(), 1u);
    EXPECT_NEAR(doors[0].center.x(), 1.2, 0.03);
    EXPECT_NEAR(doors[0].width_m, 0.85, 0.03);
}

TEST(Openings, StrayPointsInAWindowDoNotSplitIt) {
    // Stray points in the window's gap (mixed pixels, outliers), as many more as the scan is
    // denser: the window stays one at every density.
    for (double spacing : {0.02, 0.01, 0.006}) {
        SCOPED_TRACE(spacing);
        auto scene = room(0.003, spacing);
        scene.openings.push_back(window_at(Vec2d(2.0, 3), 1.4, 0.9, 2.1));
        PointCloud scan = cloud::make_synthetic_scan(scene);
        std::mt19937 rng(11);
        std::uniform_real_distribution<double> unit(0, 1);
        for (std::size_t k = 0; k < scan.size() / 4000; ++k) {
            scan.positions.emplace_back(1.35 + 1.3 * unit(rng), 3 + 0.02 * unit(rng) - 0.01,
                                        0.95 + 1.1 * unit(rng));
        }
        auto windows = of_type(openings_of(scan), model::OpeningType::kWindow);
        ASSERT_EQ(windows.size(), 1u);
        EXPECT_NEAR(windows[0].center.x(), 2.0, 0.03);
        EXPECT_NEAR(windows[0].width_m, 1.4, 0.03);
        EXPECT_NEAR(windows[0].bottom_m, 0.9, 0.03);
        EXPECT_NEAR(windows[0].top_m, 2.1, 0.03);
    }
}

TEST(Openings, OptionsAreValidated) {
    OpeningOptions options;
    EXPECT_NO_THROW(options.validate());
    options.max_recess_m = options.recess_m / 2;
    EXPECT_THROW(options.validate(), UsageError);
    options = OpeningOptions{};
    options.min_fill = 0;
    EXPECT_THROW(options.validate(), UsageError);
}

}  // namespace
}  // namespace floorscan::rooms
