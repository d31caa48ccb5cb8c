#include "floorscan/render/layout.h"

#include <gtest/gtest.h>

#include <cmath>

#include "support/sample_plans.h"

namespace floorscan::render {
namespace {

const TextMeasure& measure() {
    static const TextMeasure m = cairo_text_measure();
    return m;
}

LevelLayout layout(const model::FloorPlan& plan, std::size_t level = 0,
                   const RenderOptions& options = {}) {
    return layout_level(plan.levels.at(level), options, measure());
}

std::string joined(const TextBlock& block) {
    std::string out;
    for (const auto& line : block.lines) out += line.text + "|";
    return out;
}

// Labels (room labels and dimension values) are disjoint from each other and from the walls.
void expect_no_collisions(const LevelLayout& l) {
    std::vector<Polygon> labels;
    for (const auto& label : l.room_labels) labels.push_back(label.box());
    for (const auto& d : l.dimensions) labels.push_back(d.text.box());
    for (std::size_t i = 0; i < labels.size(); ++i) {
        for (std::size_t j = i + 1; j < labels.size(); ++j) {
            EXPECT_FALSE(convex_overlap(labels[i], labels[j])) << "labels " << i << " and " << j;
        }
        for (std::size_t w = 0; w < l.walls.size(); ++w) {
            EXPECT_FALSE(convex_overlap(labels[i], l.walls[w].outline))
                << "label " << i << " on wall piece " << w;
        }
    }
}

// Each wall's length is shown once, to the displayed precision.
void expect_wall_dimensions(const model::Level& level, const LevelLayout& l,
                            const std::string& units = "m") {
    std::vector<bool> used(l.dimensions.size(), false);
    for (const auto& wall : level.walls) {
        bool found = false;
        for (std::size_t i = 0; i < l.dimensions.size() && !found; ++i) {
            const auto& d = l.dimensions[i];
            if (used[i] || d.overall || std::abs(d.value_m - wall.length_m()) > 1e-9) continue;
            ASSERT_EQ(d.text.lines.size(), 1u);
            EXPECT_EQ(d.text.lines[0].text, format_length(wall.length_m(), units));
            // The drawn dimension line has the wall's length at the drawing scale.
            EXPECT_NEAR((d.line_to - d.line_from).norm(), wall.length_m() * l.points_per_metre,
                        1e-6);
            used[i] = found = true;
        }
        EXPECT_TRUE(found) << "no dimension for wall " << wall.id;
    }
}

TEST(Layout, RectangularRoom) {
    auto plan = test_plans::rectangular_room();
    LevelLayout l = layout(plan);
    EXPECT_TRUE(l.dropped.empty());
    EXPECT_DOUBLE_EQ(l.scale_denominator, 50);
    EXPECT_NEAR(l.points_per_metre, 72 / 0.0254 / 50, 1e-9);
    // The door splits the south wall and the window the north wall: 4 walls, 6 solid pieces.
    EXPECT_EQ(l.walls.size(), 6u);
    ASSERT_EQ(l.openings.size(), 2u);
    EXPECT_EQ(l.openings[0].type, model::OpeningType::kDoor);
    // The door leaf is as long as the door is wide and swings into the room.
    EXPECT_NEAR((l.openings[0].leaf_end - l.openings[0].hinge).norm(), 0.9 * l.points_per_metre,
                1e-6);
    EXPECT_LT(l.openings[0].leaf_end.y(), l.openings[0].hinge.y());
    ASSERT_EQ(l.room_labels.size(), 1u);
    EXPECT_EQ(joined(l.room_labels[0]), "Living room|12.80 m\u00b2|3.20 \u00d7 4.00 m|h 2.60 m|");
    EXPECT_TRUE(convex_inside(l.room_labels[0].box(), l.rooms[0].polygon));
    // Near the middle of the room, not wherever the clearance first peaks.
    Box room = bounds(l.rooms[0].polygon);
    Vec2 middle = 0.5 * (room.min + room.max);
    EXPECT_LT((l.room_labels[0].center - middle).norm(), 0.3 * l.points_per_metre);
    expect_wall_dimensions(plan.levels[0], l);
    int overall = 0;
    for (const auto& d : l.dimensions) overall += d.overall;
    EXPECT_EQ(overall, 2);
    expect_no_collisions(l);
}

TEST(Layout, LShapedLabelSitsInTheWidePart) {
    auto plan = test_plans::l_shaped_room();
    LevelLayout l = layout(plan);
    ASSERT_EQ(l.room_labels.size(), 1u);
    const Polygon& room = l.rooms[0].polygon;
    EXPECT_TRUE(convex_inside(l.room_labels[0].box(), room));
    // The L's centroid lies close to the inner corner; the visual centre keeps well clear of
    // every wall (the arms are 2.35 and 2.85 m wide inside).
    EXPECT_GT(distance_to_boundary(l.room_labels[0].center, room), 1.0 * l.points_per_metre);
    expect_wall_dimensions(plan.levels[0], l);
    expect_no_collisions(l);
}

TEST(Layout, RotatedApartment) {
    for (double degrees : {0.0, 30.0, 45.0, 117.0}) {
        SCOPED_TRACE(degrees);
        auto plan = test_plans::apartment(degrees, degrees != 0);
        LevelLayout l = layout(plan);
        ASSERT_EQ(l.room_labels.size(), 3u);
        for (std::size_t i = 0; i < 3; ++i) {
            EXPECT_TRUE(convex_inside(l.room_labels[i].box(), l.rooms[i].polygon));
        }
        expect_no_collisions(l);
        // Dimensions that found no place are reported, never drawn over something.
        std::size_t walls = plan.levels[0].walls.size(), shown = 0;
        for (const auto& d : l.dimensions) shown += !d.overall;
        EXPECT_EQ(shown + l.dropped.size(), walls);
        EXPECT_LE(l.dropped.size(), 1u);
        for (const auto& d : l.dimensions) {
            EXPECT_GT(std::cos(d.text.angle), -1e-9) << "text upside down";
        }
    }
}

TEST(Layout, AssumedThicknessIsFlagged) {
    auto plan = test_plans::apartment(0, false);
    LevelLayout l = layout(plan);
    int assumed = 0;
    for (const auto& w : l.walls) assumed += w.assumed_thickness;
    EXPECT_GT(assumed, 0);
    EXPECT_LT(assumed, static_cast<int>(l.walls.size()));
    bool noted = false;
    for (const auto& line : l.title_lines) noted |= line.text.find("assumed") != std::string::npos;
    EXPECT_TRUE(noted);
}

TEST(Layout, LabelThatDoesNotFitIsDroppedAndReported) {
    auto plan = test_plans::rectangular_room();
    plan.levels[0].rooms.push_back(
        test_plans::room("c", "Closet", {{3.0, 2.5}, {3.3, 2.5}, {3.3, 2.8}, {3.0, 2.8}}));
    LevelLayout l = layout(plan);
    EXPECT_EQ(l.room_labels.size(), 1u);
    ASSERT_EQ(l.dropped.size(), 1u);
    EXPECT_EQ(l.dropped[0], "room Closet");
    expect_no_collisions(l);
}

TEST(Layout, NarrowRoomGetsAShorterLabel) {
    model::FloorPlan plan;
    model::Level level;
    level.name = "Corridor";
    test_plans::walls_around(level, {{0, 0}, {6, 0}, {6, 0.8}, {0, 0.8}}, 0.1);
    level.rooms.push_back(
        test_plans::room("r", "Corridor", test_plans::inset_rect({0, 0}, {6, 0.8}, 0.05)));
    plan.levels.push_back(level);
    LevelLayout l = layout(plan);
    ASSERT_EQ(l.room_labels.size(), 1u);
    EXPECT_LT(l.room_labels[0].lines.size(), 4u);
    EXPECT_EQ(l.room_labels[0].lines[0].text, "Corridor");
    for (const auto& line : l.room_labels[0].lines) EXPECT_GE(line.size_pt, 9);
    expect_no_collisions(l);
}

TEST(Layout, CentimetresAndScale) {
    auto plan = test_plans::l_shaped_room();
    RenderOptions options;
    options.units = "cm";
    options.scale_denominator = 100;
    LevelLayout l = layout(plan, 0, options);
    EXPECT_NEAR(l.points_per_metre, 72 / 0.0254 / 100, 1e-9);
    expect_wall_dimensions(plan.levels[0], l, "cm");
}

TEST(Layout, LargePlanPicksACoarserScale) {
    model::FloorPlan plan;
    model::Level level;
    test_plans::walls_around(level, {{0, 0}, {60, 0}, {60, 30}, {0, 30}}, 0.3);
    plan.levels.push_back(level);
    LevelLayout l = layout(plan);
    EXPECT_DOUBLE_EQ(l.scale_denominator, 100);
    EXPECT_LE(60 * 1000 / l.scale_denominator, 800);
}

// A 6 × 6 grid of 3 × 2.5 m rooms, turned 20°: many labels competing, still no collisions.
TEST(Layout, ManyRoomsStayClear) {
    model::FloorPlan plan;
    model::Level level;
    level.name = "Grid";
    const int n = 6;
    const double w = 3.0, h = 2.5, t = 0.1;
    auto r = [](Vec2 p) { return test_plans::rotate(p, 20); };
    for (int i = 0; i <= n; ++i) {
        level.walls.push_back(
            test_plans::wall("v" + std::to_string(i), r({i * w, 0}), r({i * w, n * h}), t));
        level.walls.push_back(
            test_plans::wall("h" + std::to_string(i), r({0, i * h}), r({n * w, i * h}), t));
    }
    for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
            std::vector<Vec2> poly =
                test_plans::inset_rect({i * w, j * h}, {(i + 1) * w, (j + 1) * h}, t / 2);
            for (auto& p : poly) p = r(p);
            level.rooms.push_back(test_plans::room("r" + std::to_string(i * n + j),
                                                   "Room " + std::to_string(i * n + j), poly));
        }
        level.openings.push_back(test_plans::opening(
            "d" + std::to_string(i), model::OpeningType::kDoor, "h1", r({i * w + 1.0, h}), 0.8));
    }
    plan.levels.push_back(level);
    LevelLayout l = layout(plan);
    EXPECT_EQ(l.room_labels.size(), static_cast<std::size_t>(n * n));
    expect_no_collisions(l);
    expect_wall_dimensions(plan.levels[0], l);
}

TEST(Layout, RoomsWithoutWallsStillGetTheirExtent) {
    auto plan = test_plans::l_shaped_room();
    plan.levels[0].walls.clear();
    plan.levels[0].openings.clear();
    LevelLayout l = layout(plan);
    ASSERT_EQ(l.room_labels.size(), 1u);
    std::vector<double> overall;
    for (const auto& d : l.dimensions) {
        if (d.overall) overall.push_back(d.value_m);
    }
    ASSERT_EQ(overall.size(), 2u);
    EXPECT_NEAR(overall[0], 6 - 0.15, 1e-9);  // the interior polygon, inset by half a wall
    EXPECT_NEAR(overall[1], 5 - 0.15, 1e-9);
    expect_no_collisions(l);
}

TEST(Layout, FiniteLevelDropsNonFinite) {
    auto plan = test_plans::rectangular_room();
    double nan = std::nan("");
    plan.levels[0].walls.push_back(test_plans::wall("x", {0, nan}, {1, 1}));
    plan.levels[0].walls[1].thickness_m = std::numeric_limits<double>::infinity();
    model::Level level = finite_level(plan.levels[0]);
    EXPECT_EQ(level.walls.size(), 4u);
    EXPECT_FALSE(level.walls[1].thickness_m.has_value());
}

TEST(Format, LengthsAndAreas) {
    EXPECT_EQ(format_length(3.456, "m"), "3.46");
    EXPECT_EQ(format_length(3.456, "cm"), "346");
    EXPECT_EQ(format_length(-0.001, "m"), "0.00");
    EXPECT_EQ(format_length(std::nan(""), "m"), "?");
    EXPECT_EQ(format_area(12.345), "12.35 m\u00b2");
}

TEST(Geometry, OverlapAndContainment) {
    Polygon a = oriented_rect({0, 0}, {1, 0}, 2, 2);
    Polygon b = oriented_rect({1.5, 0}, {1, 0}, 2, 2);
    Polygon c = oriented_rect({3.0, 0}, {1, 0}, 2, 2);  // touches b, clear of a
    Polygon turned = oriented_rect({2.3, 2.3}, Vec2(1, 1).normalized(), 2, 0.5);
    EXPECT_TRUE(convex_overlap(a, b));
    EXPECT_FALSE(convex_overlap(a, c));
    EXPECT_FALSE(convex_overlap(b, oriented_rect({3.5, 0}, {1, 0}, 1, 1)));
    EXPECT_FALSE(convex_overlap(a, turned));  // bounding boxes overlap, the shapes do not
    Polygon l{{0, 0}, {6, 0}, {6, 2}, {2, 2}, {2, 6}, {0, 6}};
    EXPECT_TRUE(point_in_polygon({1, 5}, l));
    EXPECT_FALSE(point_in_polygon({4, 4}, l));
    EXPECT_TRUE(convex_inside(oriented_rect({1, 1}, {1, 0}, 1.5, 1.5), l));
    // All four corners inside the L, the inner corner cutting the middle.
    EXPECT_FALSE(convex_inside({{1, 1}, {5, 1}, {1.9, 5}, {1, 5}}, l));
    EXPECT_FALSE(convex_inside({{1, 1}, {5.5, 1.5}, {1.5, 5.5}}, l));
    EXPECT_NEAR(distance_to_boundary({1, 1}, l), 1, 1e-12);
}

}  // namespace
}  // namespace floorscan::render
