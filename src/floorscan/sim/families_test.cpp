#include "floorscan/sim/families.h"

#include <gtest/gtest.h>

#include <cmath>

#include "floorscan/core/error.h"
#include "floorscan/core/geometry.h"
#include "floorscan/sim/capture.h"
#include "floorscan/sim/scene.h"
#include "floorscan/sim/scene_mesh.h"

namespace floorscan::sim {
namespace {

double triangles_area(const std::vector<Tri2>& tris) {
    double a = 0;
    for (const auto& t : tris) a += model::polygon_area({t[0], t[1], t[2]});
    return a;
}

// No point of a 10 cm grid lies in two GT rooms of one level.
void expect_rooms_disjoint(const model::Level& level) {
    Eigen::AlignedBox2d box;
    for (const auto& r : level.rooms) {
        for (const auto& p : r.polygon) box.extend(p);
    }
    for (double x = box.min().x() + 0.05; x < box.max().x(); x += 0.1) {
        for (double y = box.min().y() + 0.05; y < box.max().y(); y += 0.1) {
            int inside = 0;
            for (const auto& r : level.rooms) inside += model::point_in_polygon({x, y}, r.polygon);
            ASSERT_LE(inside, 1) << "at " << x << ", " << y;
        }
    }
}

// From a point inside each room, rays toward points along every edge meet a surface no farther
// than the edge (except through doorways): rooms are closed.
void expect_rooms_closed(const Scene& scene, const model::FloorPlan& gt) {
    for (std::size_t li = 0; li < gt.levels.size(); ++li) {
        for (const auto& room : gt.levels[li].rooms) {
            auto t = geometry::triangulate_polygon(room.polygon).front();
            Vec2 inside = (room.polygon[t[0]] + room.polygon[t[1]] + room.polygon[t[2]]) / 3;
            Vec3 o(inside.x(), inside.y(), gt.levels[li].floor_z + 0.3);
            for (std::size_t k = 0; k < room.polygon.size(); ++k) {
                const Vec2& a = room.polygon[k];
                const Vec2& b = room.polygon[(k + 1) % room.polygon.size()];
                for (int s = 1; s <= 9; ++s) {
                    Vec2 m = a + 0.1 * s * (b - a);
                    bool doorway = false;
                    for (const auto& op : gt.levels[li].openings)
                        doorway |= (op.center - m).norm() < op.width_m / 2 + 0.3;
                    if (doorway) continue;
                    RayHit hit;
                    EXPECT_TRUE(scene.bvh.intersect(o, Vec3(m.x() - o.x(), m.y() - o.y(), 0), 1e-6,
                                                    1.001, hit))
                        << room.id << " edge " << k << " at " << 0.1 * s;
                }
            }
        }
    }
}

TEST(Families, EveryFamilyBuildsClosedDisjointRoomsForManySeeds) {
    for (const auto& info : family_list()) {
        for (std::uint64_t seed = 1; seed <= 6; ++seed) {
            SCOPED_TRACE(info.name + " seed " + std::to_string(seed));
            FamilyOptions o;
            o.seed = seed;
            Layout layout = family_layout(info.name, o);
            Scene scene = build_scene(layout);
            model::FloorPlan gt = ground_truth(layout, scene);
            ASSERT_FALSE(gt.levels.empty());
            std::size_t rooms = 0;
            for (const auto& level : gt.levels) {
                rooms += level.rooms.size();
                expect_rooms_disjoint(level);
                for (const auto& r : level.rooms) EXPECT_GT(r.area_m2, 1.5) << r.id;
            }
            EXPECT_GE(rooms, 1u);
            expect_rooms_closed(scene, gt);
            EXPECT_EQ(to_json(family_layout(info.name, o)).dump(), to_json(layout).dump());
        }
    }
    EXPECT_THROW(family_layout("castle", FamilyOptions()), UsageError);
}

TEST(Families, HallsAreLongAndOfficeCorridorsHaveTenRoomsOrMore) {
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
        FamilyOptions o;
        o.seed = seed;
        Layout hall = family_layout("hall", o);
        Scene scene = build_scene(hall);
        model::FloorPlan gt = ground_truth(hall, scene);
        EXPECT_GE(gt.levels[0].rooms[0].length_m, 19.5);
        Layout offices = family_layout("offices", o);
        model::FloorPlan og = ground_truth(offices, build_scene(offices));
        EXPECT_GE(og.levels[0].rooms.size(), 11u);  // ten offices or more and the corridor
    }
}

TEST(Families, AtticCeilingsRiseFromTheKneeWallsToTheRidge) {
    FamilyOptions o;
    o.seed = 3;
    Layout attic = family_layout("attic", o);
    Scene scene = build_scene(attic);
    model::FloorPlan gt = ground_truth(attic, scene);
    const LayoutCeiling& c = *attic.levels[0].rooms[0].ceiling;
    ASSERT_TRUE(c.gable);
    for (const auto& r : gt.levels[0].rooms) {
        EXPECT_NEAR(r.ceiling_min_m, c.low, 1e-9);
        EXPECT_NEAR(r.ceiling_max_m, c.top(), 1e-9);
        EXPECT_GT(r.ceiling_height_m, c.low);
        EXPECT_LT(r.ceiling_height_m, c.top());
    }
    // The ceiling mesh follows the gable: a ray straight up from the ridge line meets it at the
    // top, one near the knee wall low down.
    const SceneRoom& room = scene.rooms[0];
    Eigen::AlignedBox2d box;
    for (const auto& p : room.polygon) box.extend(p);
    Vec2 centre = 0.5 * (room.polygon[0] + room.polygon[2]);
    RayHit hit;
    ASSERT_TRUE(
        scene.bvh.intersect(Vec3(centre.x(), centre.y(), 0.5), Vec3::UnitZ(), 1e-6, 10, hit));
    EXPECT_NEAR(0.5 + hit.t, room.ceiling_height_at(centre), 1e-6);
    // The walk never stands under the eaves.
    for (const auto& stop : plan_walk(scene, "kinect_v1", 1)) {
        Vec2 p = stop.position.head<2>();
        EXPECT_LT(stop.position.z(), room.ceiling_height_at(p) - 0.2);
    }
}

TEST(Families, StairsAreMarkedAndTheFloorAboveHasAHole) {
    FamilyOptions o;
    o.seed = 2;
    Layout layout = family_layout("stairs", o);
    ASSERT_EQ(layout.levels.size(), 2u);
    ASSERT_EQ(layout.levels[0].stairs.size(), 1u);
    Scene scene = build_scene(layout);
    model::FloorPlan gt = ground_truth(layout, scene);
    ASSERT_TRUE(gt.extra.contains("stairs"));
    const auto& stair = gt.extra["stairs"][0];
    EXPECT_EQ(stair["level"], 0);
    EXPECT_EQ(stair["to_level"], 1);
    EXPECT_NEAR(stair["rise_m"].get<double>(), layout.levels[1].floor_z, 1e-9);
    ASSERT_TRUE(gt.extra.contains("floor_voids"));
    EXPECT_EQ(gt.extra["floor_voids"][0]["level"], 1);
    // Looking down through the hole from the upper storey one sees the top steps, not the slab.
    std::vector<Vec2> foot = layout.levels[0].stairs[0].footprint();
    Vec2 top_step = foot[1] + 0.1 * (foot[0] - foot[1]) + 0.5 * (foot[3] - foot[0]);
    RayHit hit;
    Vec3 o3(top_step.x(), top_step.y(), layout.levels[1].floor_z + 1.0);
    ASSERT_TRUE(scene.bvh.intersect(o3, -Vec3::UnitZ(), 1e-6, 10, hit));
    EXPECT_EQ(scene.triangles[hit.triangle].kind, SurfaceKind::kStair);
    EXPECT_LT(hit.t, 1.25);
}

TEST(Families, UnscannedRoomsAreBuiltButNeitherWalkedNorInTheGroundTruth) {
    for (std::uint64_t seed = 1; seed <= 12; ++seed) {
        FamilyOptions o;
        o.seed = seed;
        Layout layout = family_layout("single-room", o);
        if (layout.levels[0].rooms.size() < 2) continue;
        Scene scene = build_scene(layout);
        model::FloorPlan gt = ground_truth(layout, scene);
        EXPECT_EQ(gt.levels[0].rooms.size(), 1u);
        ASSERT_TRUE(gt.extra.contains("unscanned_rooms"));
        const SceneRoom& beyond = scene.rooms[1];
        EXPECT_FALSE(beyond.scanned);
        for (const auto& stop : plan_walk(scene, "kinect_v1", seed))
            EXPECT_FALSE(geometry::point_in_polygon(stop.position.head<2>(), beyond.polygon));
        return;
    }
    FAIL() << "no seed drew an unscanned corridor";
}

TEST(Families, DoubleHeightRoomsReachTheStoreyAbove) {
    FamilyOptions o;
    o.seed = 5;
    Layout layout = family_layout("double-height", o);
    Scene scene = build_scene(layout);
    model::FloorPlan gt = ground_truth(layout, scene);
    ASSERT_EQ(gt.levels.size(), 2u);
    EXPECT_GT(gt.levels[0].rooms[0].ceiling_height_m, gt.levels[1].floor_z + 2.0);
}

TEST(SceneMesh, RegionsWithCutsAndHolesKeepTheirArea) {
    std::vector<Vec2> l_shape = {{0, 0}, {4, 0}, {4, 2}, {2, 2}, {2, 4}, {0, 4}};
    std::vector<Vec2> hole = {{0.5, 0.5}, {1.5, 0.5}, {1.5, 1.5}, {0.5, 1.5}};
    auto plain = region_triangles(l_shape, {}, Vec2::UnitX(), {});
    EXPECT_NEAR(triangles_area(plain), 12, 1e-12);
    auto cut = region_triangles(l_shape, {hole}, Vec2(1, 1).normalized(), {1.0, 2.5});
    EXPECT_NEAR(triangles_area(cut), 11, 1e-9);
    for (const auto& t : cut) {
        Vec2 c = (t[0] + t[1] + t[2]) / 3;
        EXPECT_FALSE(geometry::point_in_polygon(c, hole));
        // No triangle straddles a cut line.
        for (double line : {1.0, 2.5}) {
            double lo = 1e9, hi = -1e9;
            for (const auto& v : t) {
                double s = v.dot(Vec2(1, 1).normalized()) - line;
                lo = std::min(lo, s);
                hi = std::max(hi, s);
            }
            EXPECT_FALSE(lo < -1e-9 && hi > 1e-9);
        }
    }
}

}  // namespace
}  // namespace floorscan::sim
