#include "floorscan/sim/roomplan.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <fstream>
#include <random>

#include "floorscan/core/error.h"
#include "floorscan/sim/scene.h"
#include "support/test_support.h"

namespace floorscan::sim {
namespace {

using nlohmann::json;
constexpr double kPi = 3.14159265358979323846;

// Writes CapturedRoom surfaces the way RoomPlan does (ARKit: y up, plan (x, y) = (X, -Z);
// column-major pose, dimensions [width, height, 0]), from plan coordinates turned by `yaw`.
class Capture {
public:
    Capture(double yaw_deg, Vec2 shift, double floor_y)
        : rotation_(Eigen::Rotation2Dd(yaw_deg * kPi / 180).toRotationMatrix()),
          shift_(shift),
          floor_y_(floor_y) {}

    Vec2 plan(const Vec2& p) const { return rotation_ * p + shift_; }

    json surface(const char* kind, Vec2 a, Vec2 b, double bottom, double height,
                 const std::string& id, const std::string& parent = "") const {
        a = plan(a);
        b = plan(b);
        const Vec2 c = (a + b) / 2, u = (b - a).normalized();
        const Eigen::Vector3d x(u.x(), 0, -u.y()), y(0, 1, 0), z = x.cross(y);
        const double cy = floor_y_ + bottom + height / 2;
        json t = json::array(
            {x[0], x[1], x[2], 0, y[0], y[1], y[2], 0, z[0], z[1], z[2], 0, c.x(), cy, -c.y(), 1});
        json category = {{kind, json::object()}};
        if (std::string(kind) == "door") category = {{"door", {{"isOpen", true}}}};
        return {{"category", category},
                {"identifier", id},
                {"parentIdentifier", parent.empty() ? json(nullptr) : json(parent)},
                {"dimensions", {(b - a).norm(), height, 0}},
                {"transform", t},
                {"story", 0},
                {"polygonCorners", json::array()},
                {"confidence", {{"high", json::object()}}}};
    }
    json section(const char* label, Vec2 p) const {
        p = plan(p);
        return {{"label", label}, {"center", {p.x(), floor_y_ + 1, -p.y()}}, {"story", 0}};
    }

private:
    Eigen::Matrix2d rotation_;
    Vec2 shift_;
    double floor_y_;
};

// Two rooms, 3.5 + 2.5 m by 4 m, parted by a wall at x = 3.5 that tees into the long walls; a
// door in it, a window in the west wall and a 1.2 m gap in the north wall of the east room.
json two_rooms(const Capture& c) {
    json walls = json::array(), doors = json::array(), windows = json::array();
    const double h = 2.5;
    walls.push_back(c.surface("wall", {0, 0}, {6, 0}, 0, h, "S"));
    walls.push_back(c.surface("wall", {6, 0}, {6, 4}, 0, h, "E"));
    walls.push_back(c.surface("wall", {6, 4}, {5.0, 4}, 0, h, "N1"));
    walls.push_back(c.surface("wall", {3.8, 4}, {0, 4}, 0, h, "N2"));
    walls.push_back(c.surface("wall", {0, 4}, {0, 0}, 0, h, "W"));
    walls.push_back(c.surface("wall", {3.5, 0}, {3.5, 4}, 0, h, "M"));
    doors.push_back(c.surface("door", {3.5, 1.0}, {3.5, 1.9}, 0, 2.05, "D", "M"));
    windows.push_back(c.surface("window", {0, 3.0}, {0, 1.8}, 0.9, 1.2, "G", "W"));
    return {{"version", 2},
            {"walls", walls},
            {"doors", doors},
            {"windows", windows},
            {"openings", json::array()},
            {"floors", json::array()},
            {"objects", json::array()},
            {"sections", {c.section("bedroom", {1.5, 2}), c.section("livingRoom", {4.7, 1})}}};
}

TEST(RoomPlan, TwoRoomsFromAnyPose) {
    std::mt19937 rng(4);
    std::uniform_real_distribution<double> u(0, 1);
    for (int trial = 0; trial < 6; ++trial) {
        SCOPED_TRACE(trial);
        const Capture c(360 * u(rng), Vec2(20 * u(rng) - 10, 20 * u(rng) - 10), -1.5 + u(rng));
        const json j = two_rooms(c);
        ASSERT_TRUE(is_roomplan(j));
        const Layout layout = roomplan_layout(j, "two.json");
        ASSERT_EQ(layout.levels.size(), 1u);
        const LayoutLevel& level = layout.levels[0];
        const model::FloorPlan gt = ground_truth(layout, build_scene(layout));
        const auto& rooms = gt.levels[0].rooms;
        ASSERT_EQ(rooms.size(), 2u);
        // Exterior planes are the rooms' faces; the parting wall is centred on its plane.
        const double t = RoomPlanOptions().wall_thickness_m;
        std::map<std::string, double> area;
        for (const auto& r : rooms) area[r.name] = r.area_m2;
        EXPECT_NEAR(area["Bedroom"], (3.5 - t / 2) * 4, 1e-6);
        EXPECT_NEAR(area["Living room"], (2.5 - t / 2) * 4, 1e-6);
        // The gap in the north wall is closed by a wall holding an opening; door and window keep
        // their place and size.
        int gaps = 0;
        for (const auto& o : level.openings) {
            const LayoutWall& w =
                *std::find_if(level.walls.begin(), level.walls.end(),
                              [&](const LayoutWall& x) { return x.id == o.wall; });
            const Vec2 centre = w.start + (w.end - w.start).normalized() * o.at;
            if (o.kind == OpeningKind::kOpening) {
                ++gaps;
                EXPECT_NEAR(o.width, 1.2 - 2 * (t + 0.005), 1e-6);
                EXPECT_LT((centre - c.plan({4.4, 4 + t / 2})).norm(), 1e-6);
            } else if (o.kind == OpeningKind::kDoor) {
                EXPECT_NEAR(o.width, 0.9, 1e-6);
                EXPECT_NEAR(o.top, 2.05, 1e-6);
                EXPECT_LT((centre - c.plan({3.5, 1.45})).norm(), 1e-6);
                EXPECT_TRUE(o.open);
            } else {
                EXPECT_NEAR(o.width, 1.2, 1e-6);
                EXPECT_NEAR(o.bottom, 0.9, 1e-6);
                EXPECT_NEAR(o.top, 2.1, 1e-6);
                EXPECT_LT((centre - c.plan({-t / 2, 2.4})).norm(), 1e-6);
            }
        }
        EXPECT_EQ(gaps, 1);
        EXPECT_EQ(level.openings.size(), 3u);
        EXPECT_NEAR(level.ceiling_z - level.floor_z, 2.5, 1e-9);
    }
}

TEST(RoomPlan, WallGraphClosesOnlyStraightGapsThatMakeARoom) {
    using roomplan::Segment;
    const roomplan::GraphOptions options;
    // A U of walls open at the top: the top's two stubs continue straight on into the gap.
    std::vector<Segment> u_shape = {
        {{0, 0}, {4, 0}}, {{4, 0}, {4, 3}}, {{4, 3}, {3, 3}}, {{1, 3}, {0, 3}}, {{0, 3}, {0, 0}}};
    roomplan::WallGraph graph(u_shape, options);
    EXPECT_TRUE(graph.faces().empty());
    EXPECT_EQ(graph.close_gaps().size(), 1u);
    ASSERT_EQ(graph.faces().size(), 1u);
    EXPECT_NEAR(graph.faces()[0].area, 12, 1e-9);
    // Open without stubs: the walls meeting the gap turn by 90 degrees, nothing continues.
    std::vector<Segment> open = {{{0, 0}, {4, 0}}, {{4, 0}, {4, 3}}, {{0, 3}, {0, 0}}};
    roomplan::WallGraph open_graph(open, options);
    EXPECT_TRUE(open_graph.close_gaps().empty());
    // Too wide.
    std::vector<Segment> wide = {
        {{0, 0}, {8, 0}}, {{8, 0}, {8, 3}}, {{8, 3}, {7, 3}}, {{1, 3}, {0, 3}}, {{0, 3}, {0, 0}}};
    roomplan::WallGraph wide_graph(wide, options);
    EXPECT_TRUE(wide_graph.close_gaps().empty());
    // Ends 6 cm apart join; a wall ending on another's middle splits it (a tee): two rooms.
    std::vector<Segment> tee = {{{0, 0}, {6, 0}},
                                {{6.03, 0.04}, {6, 3}},
                                {{6, 3}, {0, 3}},
                                {{0, 3}, {0, 0.05}},
                                {{3, 0.04}, {3, 3}}};
    roomplan::WallGraph tee_graph(tee, options);
    EXPECT_EQ(tee_graph.faces().size(), 2u);
}

json load(const std::string& relative) {
    std::ifstream in(testing::shared_data(relative));
    return json::parse(in);
}

TEST(RoomPlan, LivingRoomCaptureIsItsFloorPolygon) {
    FLOORSCAN_REQUIRE_SHARED("roomplan-captures/static_test-roomplan.json");
    const json j = load("roomplan-captures/static_test-roomplan.json");
    const Layout layout = roomplan_layout(j, "static_test-roomplan.json");
    const model::FloorPlan gt = ground_truth(layout, build_scene(layout));
    ASSERT_EQ(gt.levels.size(), 1u);
    const auto& level = gt.levels[0];
    ASSERT_EQ(level.rooms.size(), 1u);
    EXPECT_EQ(level.rooms[0].name, "Living room");
    // RoomPlan's floor polygon, in the plan: every corner of the room is one of it (2 mm: the
    // floor and the walls are fitted apart by RoomPlan).
    const json& floor = j["floors"][0];
    Eigen::Matrix4d pose;
    for (int k = 0; k < 16; ++k) pose(k % 4, k / 4) = floor["transform"][k].get<double>();
    std::vector<Vec2> corners;
    for (const auto& c : floor["polygonCorners"]) {
        const Eigen::Vector4d p = pose * Eigen::Vector4d(c[0], c[1], c[2], 1);
        corners.emplace_back(p.x(), -p.z());
    }
    ASSERT_EQ(level.rooms[0].polygon.size(), 4u);
    for (const auto& p : level.rooms[0].polygon) {
        double nearest = 1e9;
        for (const auto& c : corners) nearest = std::min(nearest, (p - c).norm());
        EXPECT_LT(nearest, 0.002) << p.transpose();
    }
    EXPECT_NEAR(level.rooms[0].area_m2, std::abs(model::polygon_area(corners)), 0.01);
    EXPECT_NEAR(level.rooms[0].ceiling_height_m, 2.3925, 1e-4);
    int doors = 0, windows = 0;
    for (const auto& o : level.openings) {
        doors += o.type == model::OpeningType::kDoor;
        windows += o.type == model::OpeningType::kWindow;
    }
    EXPECT_EQ(doors, 2);
    EXPECT_EQ(windows, 2);
    EXPECT_NEAR(level.floor_z, -1.0231137, 1e-6);
}

TEST(RoomPlan, FlatCaptureHasItsFourSections) {
    FLOORSCAN_REQUIRE_SHARED("roomplan-captures/test-roomplan.json");
    const json j = load("roomplan-captures/test-roomplan.json");
    const Layout layout = roomplan_layout(j, "test-roomplan.json");
    const model::FloorPlan gt = ground_truth(layout, build_scene(layout));
    const auto& level = gt.levels.at(0);
    std::multiset<std::string> names;
    for (const auto& r : level.rooms) names.insert(r.name);
    EXPECT_EQ(names, (std::multiset<std::string>{"Bathroom", "Bedroom", "Bedroom 2", "Room 1"}));
    // Every corner of every room lies on a RoomPlan wall plane, or half a wall thickness from it
    // where the wall parts two rooms.
    std::vector<std::pair<Vec2, Vec2>> planes;
    for (const auto& w : j["walls"]) {
        const auto& t = w["transform"];
        const Vec2 c(t[12].get<double>(), -t[14].get<double>());
        const Vec2 u = Vec2(t[0].get<double>(), -t[2].get<double>()).normalized();
        const double half = w["dimensions"][0].get<double>() / 2;
        planes.push_back({c - half * u, c + half * u});
    }
    for (const auto& r : level.rooms) {
        for (const auto& p : r.polygon) {
            double nearest = 1e9;
            for (const auto& [a, b] : planes)
                nearest = std::min(nearest, model::distance_to_segment(p, a, b));
            EXPECT_LT(nearest, 0.05 + 0.03) << r.name << " " << p.transpose();
        }
    }
    // Each section's centre lies in the room named after it.
    for (const auto& s : j["sections"]) {
        const Vec2 centre(s["center"][0].get<double>(), -s["center"][2].get<double>());
        const std::string label = s["label"];
        int inside = 0;
        for (const auto& r : level.rooms) inside += model::point_in_polygon(centre, r.polygon);
        EXPECT_EQ(inside, 1) << label;
    }
    int doors = 0, windows = 0, openings = 0;
    for (const auto& o : level.openings) {
        doors += o.type == model::OpeningType::kDoor;
        windows += o.type == model::OpeningType::kWindow;
        openings += o.type == model::OpeningType::kOpening;
    }
    EXPECT_EQ(doors, 4);
    EXPECT_EQ(windows, 4);
    EXPECT_EQ(openings, 1);  // the corridor's open end
}

TEST(RoomPlan, BrokenCapturesNameThePath) {
    const Capture c(0, Vec2::Zero(), 0);
    json j = two_rooms(c);
    j["walls"][2]["transform"][13] = "high";
    try {
        roomplan_layout(j, "broken.json");
        FAIL() << "expected FormatError";
    } catch (const FormatError& e) {
        EXPECT_NE(std::string(e.what()).find("walls[2].transform[13]"), std::string::npos)
            << e.what();
    }
    j = two_rooms(c);
    j["walls"][0].erase("dimensions");
    EXPECT_THROW(roomplan_layout(j, "broken.json"), FormatError);
    j = two_rooms(c);
    j["walls"] = json::array({j["walls"][0]});  // one wall closes no room
    EXPECT_THROW(roomplan_layout(j, "broken.json"), FormatError);
    EXPECT_FALSE(is_roomplan(json{{"levels", json::array()}}));
    EXPECT_FALSE(is_roomplan(json::array()));
}

}  // namespace
}  // namespace floorscan::sim
