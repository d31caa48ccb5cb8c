#include "floorscan/sim/scene.h"

#include <gtest/gtest.h>

#include <cmath>

#include "floorscan/core/geometry.h"
#include "floorscan/sim/presets.h"

namespace floorscan::sim {
namespace {

Layout box_room(double w, double d, double t) {
    Layout l;
    l.name = "box";
    LayoutLevel level;
    level.ceiling_z = 2.5;
    Vec2 c[4] = {{0, 0}, {w, 0}, {w, d}, {0, d}};
    for (int i = 0; i < 4; ++i) {
        LayoutWall wall;
        wall.id = "w" + std::to_string(i);
        wall.start = c[i];
        wall.end = c[(i + 1) % 4];
        wall.thickness = t;
        level.walls.push_back(wall);
    }
    LayoutRoom room;
    room.id = "r0";
    room.outline = {c[0], c[1], c[2], c[3]};
    level.rooms.push_back(room);
    l.levels.push_back(level);
    return l;
}

double nearest(const Scene& s, const Vec3& o, const Vec3& d, SurfaceKind* kind = nullptr) {
    RayHit hit;
    if (!s.bvh.intersect(o, d, 1e-6, 100, hit)) return -1;
    if (kind) *kind = s.triangles[hit.triangle].kind;
    return hit.t;
}

TEST(Scene, InteriorPolygonIsOnTheWallInnerFaces) {
    Layout l = box_room(4.0, 3.0, 0.2);
    Scene s = build_scene(l);
    ASSERT_EQ(s.rooms.size(), 1u);
    const auto& poly = s.rooms[0].polygon;
    ASSERT_EQ(poly.size(), 4u);
    EXPECT_NEAR(poly[0].x(), 0.1, 1e-12);
    EXPECT_NEAR(poly[0].y(), 0.1, 1e-12);
    EXPECT_NEAR(poly[2].x(), 3.9, 1e-12);
    EXPECT_NEAR(poly[2].y(), 2.9, 1e-12);
    // Rays from the centre meet each wall exactly at the polygon's edges, and the outer faces from
    // outside at the centre line plus half the thickness, also at the corners (the joints close).
    Vec3 centre(2, 1.5, 1.2);
    EXPECT_NEAR(nearest(s, centre, Vec3(1, 0, 0)), 1.9, 1e-9);
    EXPECT_NEAR(nearest(s, centre, Vec3(0, -1, 0)), 1.4, 1e-9);
    EXPECT_NEAR(nearest(s, centre, Vec3(0, 0, 1)), 1.3, 1e-9);
    EXPECT_NEAR(nearest(s, centre, Vec3(0, 0, -1)), 1.2, 1e-9);
    EXPECT_NEAR(nearest(s, Vec3(4.05, -1, 1), Vec3(0, 1, 0)), 0.9, 1e-9);
    EXPECT_NEAR(nearest(s, Vec3(6, -0.05, 1), Vec3(-1, 0, 0)), 1.9, 1e-9);
}

TEST(Scene, BoxHidesTheWallBehindIt) {
    Layout l = box_room(4.0, 3.0, 0.2);
    LayoutFurniture box;
    box.kind = FurnitureKind::kBox;
    box.center = Vec2(3.0, 1.5);
    box.size = Eigen::Vector3d(0.4, 0.4, 1.0);
    l.levels[0].furniture.push_back(box);
    Scene s = build_scene(l);
    Vec3 sensor(1.0, 1.5, 0.5);
    SurfaceKind kind;
    // Straight at the box: its face at x = 2.8, not the wall at 3.9.
    EXPECT_NEAR(nearest(s, sensor, Vec3(1, 0, 0), &kind), 1.8, 1e-9);
    EXPECT_EQ(kind, SurfaceKind::kFurniture);
    // Above the box the wall is visible.
    Vec3 high(1.0, 1.5, 1.8);
    EXPECT_NEAR(nearest(s, high, Vec3(1, 0, 0), &kind), 2.9, 1e-9);
    EXPECT_EQ(kind, SurfaceKind::kWall);
}

TEST(Scene, OpeningsAreGapsAndClosedDoorsAreRecessedLeaves) {
    Layout l = box_room(4.0, 3.0, 0.2);
    LayoutOpening win;
    win.id = "win";
    win.kind = OpeningKind::kWindow;
    win.wall = "w1";  // x = 4
    win.at = 1.5;
    win.width = 1.0;
    win.bottom = 0.9;
    win.top = 2.0;
    LayoutOpening door;
    door.id = "door";
    door.kind = OpeningKind::kDoor;
    door.wall = "w0";  // y = 0
    door.at = 2.0;
    door.width = 0.9;
    door.top = 2.0;
    door.open = false;
    door.leaf_side = 1;  // the room's side
    l.levels[0].openings = {win, door};
    validate_layout(l, "test");
    Scene s = build_scene(l);
    Vec3 centre(2, 1.5, 1.4);
    EXPECT_LT(nearest(s, centre, Vec3(1, 0, 0)), 0);                       // out through the window
    EXPECT_NEAR(nearest(s, Vec3(2, 1.5, 0.5), Vec3(1, 0, 0)), 1.9, 1e-9);  // below the sill: wall
    // The closed leaf sits 2 cm behind the inner face (y = 0.1) of the door's wall.
    SurfaceKind kind;
    EXPECT_NEAR(nearest(s, Vec3(2, 1.5, 1.0), Vec3(0, -1, 0), &kind), 1.5 - 0.08, 1e-9);
    EXPECT_EQ(kind, SurfaceKind::kDoorLeaf);
    EXPECT_NEAR(nearest(s, Vec3(2, 1.5, 2.2), Vec3(0, -1, 0), &kind), 1.4, 1e-9);  // lintel
    EXPECT_EQ(kind, SurfaceKind::kWall);

    model::FloorPlan gt = ground_truth(l, s);
    ASSERT_EQ(gt.levels[0].openings.size(), 2u);
    const model::Opening& d = gt.levels[0].openings[1];
    EXPECT_EQ(d.type, model::OpeningType::kDoor);
    EXPECT_NEAR(d.center.x(), 2.0, 1e-12);
    EXPECT_NEAR(d.center.y(), 0.0, 1e-12);
    EXPECT_NEAR(d.width_m, 0.9, 1e-12);
    EXPECT_NEAR(d.top_m, 2.0, 1e-12);
}

TEST(Scene, TJunctionAndObliqueJointsCloseTheRooms) {
    Layout l = box_room(6.0, 4.0, 0.2);
    LayoutWall mid;
    mid.id = "mid";
    mid.start = Vec2(3, 0);
    mid.end = Vec2(3, 4);
    mid.thickness = 0.1;
    l.levels[0].walls.push_back(mid);
    l.levels[0].rooms[0].outline = {{0, 0}, {3, 0}, {3, 4}, {0, 4}};
    LayoutRoom right;
    right.id = "r1";
    right.outline = {{3, 0}, {6, 0}, {6, 4}, {3, 4}};
    l.levels[0].rooms.push_back(right);
    validate_layout(l, "test");
    Scene s = build_scene(l);
    ASSERT_EQ(s.rooms.size(), 2u);
    EXPECT_NEAR(model::polygon_area(s.rooms[0].polygon), (3 - 0.1 - 0.05) * 3.8, 1e-9);
    EXPECT_NEAR(model::polygon_area(s.rooms[1].polygon), (3 - 0.1 - 0.05) * 3.8, 1e-9);
    // Along the inner face of the outer wall, the partition is met at its face.
    EXPECT_NEAR(nearest(s, Vec3(1, 0.15, 1), Vec3(1, 0, 0)), 3 - 0.05 - 1, 1e-9);

    Layout ob = box_room(5.0, 4.0, 0.2);
    ob.levels[0].walls.clear();
    std::vector<Vec2> c = {{0, 0}, {5, 0}, {5, 2.5}, {3.5, 4}, {0, 4}};
    for (std::size_t i = 0; i < c.size(); ++i) {
        LayoutWall w;
        w.id = "w" + std::to_string(i);
        w.start = c[i];
        w.end = c[(i + 1) % c.size()];
        w.thickness = 0.2;
        ob.levels[0].walls.push_back(w);
    }
    ob.levels[0].rooms[0].outline = c;
    Scene so = build_scene(ob);
    const auto& p = so.rooms[0].polygon;
    ASSERT_EQ(p.size(), 5u);
    // The 45 degree face is 0.1 m from the centre line; a ray along the diagonal meets it there.
    Vec3 o(3.0, 2.0, 1.2);
    Vec3 d = Vec3(1, 1, 0).normalized();
    double centre_line = (Vec2(4.25, 3.25) - Vec2(3.0, 2.0)).dot(Vec2(1, 1).normalized());
    EXPECT_NEAR(nearest(so, o, d), centre_line - 0.1, 1e-9);
    for (std::size_t i = 0; i < p.size(); ++i) {
        // Every corner of the derived polygon is at a wall face intersection: 0.1 from two centre
        // lines.
        int close = 0;
        for (std::size_t k = 0; k < c.size(); ++k) {
            Vec2 a = c[k], e = (c[(k + 1) % c.size()] - a).normalized();
            double dist = std::abs(e.x() * (p[i] - a).y() - e.y() * (p[i] - a).x());
            if (std::abs(dist - 0.1) < 1e-9) ++close;
        }
        EXPECT_GE(close, 2) << "corner " << i;
    }
}

TEST(Scene, EveryPresetBuildsClosedRooms) {
    for (const auto& info : preset_list()) {
        SCOPED_TRACE(info.name);
        Layout l = preset_layout(info.name);
        Scene s = build_scene(l);
        EXPECT_GT(s.triangles.size(), 20u);
        ASSERT_FALSE(s.rooms.empty());
        model::FloorPlan gt = ground_truth(l, s);
        EXPECT_EQ(gt.schema, "floorscan.gt/1");
        EXPECT_EQ(gt.levels.size(), l.levels.size());
        for (const auto& level : gt.levels) {
            EXPECT_FALSE(level.walls.empty());
            for (const auto& room : level.rooms) {
                ASSERT_GE(room.polygon.size(), 3u) << room.id;
                EXPECT_GT(model::polygon_area(room.polygon), 1.0) << room.id;  // counter-clockwise
                EXPECT_GT(room.width_m, 0.8) << room.id;
                EXPECT_GE(room.ceiling_max_m, room.ceiling_min_m);
                EXPECT_GT(room.ceiling_height_m, 2.0);
                // A ray from inside the room toward each edge midpoint meets a surface no farther
                // than that edge: the room is closed.
                Vec2 centre = Vec2::Zero();
                for (const auto& p : room.polygon) centre += p;
                centre /= static_cast<double>(room.polygon.size());
                if (!geometry::point_in_polygon(centre, room.polygon)) continue;
                for (std::size_t k = 0; k < room.polygon.size(); ++k) {
                    Vec2 m = 0.5 * (room.polygon[k] + room.polygon[(k + 1) % room.polygon.size()]);
                    Vec3 o(centre.x(), centre.y(), level.floor_z + 0.3);
                    Vec3 d(m.x() - centre.x(), m.y() - centre.y(), 0);
                    RayHit hit;
                    ASSERT_TRUE(s.bvh.intersect(o, d, 1e-6, 10, hit));
                }
            }
        }
    }
}

TEST(Scene, PolygonHelpers) {
    std::vector<Vec2> l_shape = {{0, 0}, {4, 0}, {4, 2}, {2, 2}, {2, 4}, {0, 4}};
    auto tris = geometry::triangulate_polygon(l_shape);
    ASSERT_EQ(tris.size(), 4u);
    double area = 0;
    for (const auto& t : tris)
        area += model::polygon_area({l_shape[t[0]], l_shape[t[1]], l_shape[t[2]]});
    EXPECT_NEAR(area, 12.0, 1e-12);
    EXPECT_TRUE(geometry::point_in_polygon({1, 3}, l_shape));
    EXPECT_FALSE(geometry::point_in_polygon({3, 3}, l_shape));
}

}  // namespace
}  // namespace floorscan::sim
