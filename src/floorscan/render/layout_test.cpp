#include "floorscan/render/layout.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "floorscan/model/drawing_frame.h"
#include "floorscan/render/drawing_check.h"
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

// The drawing check finds nothing, and no two dimensions measure the same span.
void expect_clean(const LevelLayout& l) {
    DrawingCheck check = check_drawing(l);
    EXPECT_EQ(check.count(), 0u);
    for (const auto& c : check.collisions) ADD_FAILURE() << c;
    for (std::size_t i = 0; i < l.dimensions.size(); ++i) {
        for (std::size_t j = i + 1; j < l.dimensions.size(); ++j) {
            const auto &a = l.dimensions[i], &b = l.dimensions[j];
            Vec2 ua = (a.line_to - a.line_from).normalized();
            Vec2 ub = (b.line_to - b.line_from).normalized();
            if (std::abs(ua.dot(ub)) < 0.99) continue;
            // Ends compared along the shared direction, in metres.
            auto ends = [&](const DimensionShape& d) {
                double s0 = d.measured_from.dot(ua) / l.points_per_metre;
                double s1 = d.measured_to.dot(ua) / l.points_per_metre;
                return std::make_pair(std::min(s0, s1), std::max(s0, s1));
            };
            auto [a0, a1] = ends(a);
            auto [b0, b1] = ends(b);
            EXPECT_FALSE(std::abs(a0 - b0) <= 0.05 && std::abs(a1 - b1) <= 0.05)
                << "two dimensions of " << a.text.lines[0].text << " and " << b.text.lines[0].text;
        }
    }
}

std::vector<const DimensionShape*> of_kind(const LevelLayout& l, DimensionKind kind) {
    std::vector<const DimensionShape*> out;
    for (const auto& d : l.dimensions) {
        if (d.kind == kind) out.push_back(&d);
    }
    return out;
}

// Chains run along the side they measure; their spans add up to the side's overall extent.
void expect_chains_add_up(const LevelLayout& l) {
    std::map<int, double> sums;
    for (const auto* d : of_kind(l, DimensionKind::kChain)) sums[d->chain] += d->value_m;
    std::vector<double> overall;
    for (const auto* d : of_kind(l, DimensionKind::kOverall)) overall.push_back(d->value_m);
    for (const auto& [chain, sum] : sums) {
        bool matches = false;
        for (double o : overall) matches = matches || std::abs(o - sum) < 1e-6;
        EXPECT_TRUE(matches) << "chain " << chain << " adds up to " << sum;
    }
}

TEST(Layout, RectangularRoomIsDimensionedAsDrafted) {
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
    Box room = bounds(l.rooms[0].polygon);
    Vec2 middle = 0.5 * (room.min + room.max);
    EXPECT_LT((l.room_labels[0].center - middle).norm(), 0.3 * l.points_per_metre);
    // Outside: the overall 4.40 (outer faces) once and 3.60 once; the south chain corner, door,
    // corner (0.65 + 0.90 + 2.85) and the north one past the window (1.90 + 1.40 + 1.10). The
    // east and west sides have nothing the overall depth does not say.
    std::vector<std::string> overall, chain;
    for (const auto* d : of_kind(l, DimensionKind::kOverall))
        overall.push_back(d->text.lines[0].text);
    for (const auto* d : of_kind(l, DimensionKind::kChain)) chain.push_back(d->text.lines[0].text);
    std::sort(overall.begin(), overall.end());
    std::sort(chain.begin(), chain.end());
    EXPECT_EQ(overall, (std::vector<std::string>{"3.60", "4.40"}));
    EXPECT_EQ(chain, (std::vector<std::string>{"0.65", "0.90", "1.10", "1.40", "1.90", "2.85"}));
    EXPECT_TRUE(of_kind(l, DimensionKind::kInterior).empty());  // the label gives 3.20 × 4.00
    expect_chains_add_up(l);
    expect_clean(l);
}

TEST(Layout, DimensionsSitOutsideTheWalls) {
    auto plan = test_plans::apartment(0);
    LevelLayout l = layout(plan);
    Box walls;
    for (const auto& w : l.walls) walls.add(w.outline);
    for (const auto& d : l.dimensions) {
        if (d.kind == DimensionKind::kInterior) continue;
        Box line;
        line.add(d.line_from);
        line.add(d.line_to);
        EXPECT_FALSE(line.overlaps(walls)) << d.text.lines[0].text;
    }
    expect_chains_add_up(l);
    expect_clean(l);
}

TEST(Layout, LShapedRoomGetsItsArmsInside) {
    auto plan = test_plans::l_shaped_room();
    LevelLayout l = layout(plan);
    ASSERT_EQ(l.room_labels.size(), 1u);
    const Polygon& room = l.rooms[0].polygon;
    EXPECT_TRUE(convex_inside(l.room_labels[0].box(), room));
    // The L's centroid lies close to the inner corner; the visual centre keeps well clear of
    // every wall (the arms are 2.35 and 2.85 m wide inside).
    EXPECT_GT(distance_to_boundary(l.room_labels[0].center, room), 1.0 * l.points_per_metre);
    // The sides the label's 4.85 × 5.85 does not give are dimensioned inside, where they fit.
    EXPECT_FALSE(of_kind(l, DimensionKind::kInterior).empty());
    for (const auto* d : of_kind(l, DimensionKind::kInterior)) {
        EXPECT_GT(std::abs(d->value_m - 4.85), 0.05);
        EXPECT_GT(std::abs(d->value_m - 5.85), 0.05);
    }
    expect_chains_add_up(l);
    expect_clean(l);
}

TEST(Layout, TurnedSquareToThePage) {
    for (double degrees : {0.0, 30.0, 45.0, 117.0, -20.0}) {
        SCOPED_TRACE(degrees);
        auto plan = test_plans::apartment(degrees, degrees != 0);
        model::set_drawing_rotations(plan, "building");
        LevelLayout l = layout(plan);
        // Every wall piece's faces run along the page's axes (the short edges are its ends,
        // mitred at the corners).
        for (const auto& w : l.walls) {
            for (std::size_t i = 0; i < w.outline.size(); ++i) {
                Vec2 e = w.outline[(i + 1) % w.outline.size()] - w.outline[i];
                if (e.norm() < 0.5 * l.points_per_metre) continue;
                EXPECT_LT(std::min(std::abs(e.x()), std::abs(e.y())), 1e-6 * e.norm());
            }
        }
        ASSERT_EQ(l.room_labels.size(), 3u);
        for (std::size_t i = 0; i < 3; ++i) {
            EXPECT_TRUE(convex_inside(l.room_labels[i].box(), l.rooms[l.label_room[i]].polygon));
        }
        // The same drawing whatever the scan's angle: the 8.20 × 4.20 outside once each.
        std::vector<std::string> overall;
        for (const auto* d : of_kind(l, DimensionKind::kOverall)) {
            overall.push_back(d->text.lines[0].text);
        }
        std::sort(overall.begin(), overall.end());
        EXPECT_EQ(overall, (std::vector<std::string>{"4.20", "8.20"}));
        for (const auto& d : l.dimensions) EXPECT_GT(std::cos(d.text.angle), -1e-9);
        bool noted = false;
        for (const auto& line : l.title_lines) noted |= line.text.rfind("Turned ", 0) == 0;
        EXPECT_EQ(noted, std::abs(std::remainder(degrees, 90.0)) > 0.05);
        expect_clean(l);
        // "scan" keeps the frame: the walls are drawn at the scan's angle.
        RenderOptions scan;
        scan.orientation = "scan";
        LevelLayout raw = layout(plan, 0, scan);
        EXPECT_EQ(raw.drawing_rotation_deg, 0);
        expect_clean(raw);
    }
}

TEST(Layout, DoorSwingsKeepOffEachOtherAndTheWalls) {
    // Two doors side by side in one wall and one in the cross wall beside them.
    model::FloorPlan plan;
    model::Level level;
    test_plans::walls_around(level, {{0, 0}, {4, 0}, {4, 3}, {0, 3}}, 0.1);
    level.walls.push_back(test_plans::wall("x", {2, 0}, {2, 3}, 0.1));
    level.rooms.push_back(test_plans::room("a", "A", test_plans::inset_rect({0, 0}, {2, 3}, 0.05)));
    level.rooms.push_back(test_plans::room("b", "B", test_plans::inset_rect({2, 0}, {4, 3}, 0.05)));
    level.openings.push_back(
        test_plans::opening("d1", model::OpeningType::kDoor, "x", {2, 0.6}, 0.8));
    level.openings.push_back(
        test_plans::opening("d2", model::OpeningType::kDoor, "x", {2, 1.5}, 0.8));
    level.openings.push_back(
        test_plans::opening("d3", model::OpeningType::kDoor, "w1", {1.2, 0}, 0.8));
    plan.levels.push_back(level);
    LevelLayout l = layout(plan);
    ASSERT_EQ(l.openings.size(), 3u);
    expect_clean(l);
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
    expect_clean(l);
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
    expect_clean(l);
}

TEST(Layout, CentimetresAndScale) {
    auto plan = test_plans::l_shaped_room();
    RenderOptions options;
    options.units = "cm";
    options.scale_denominator = 100;
    LevelLayout l = layout(plan, 0, options);
    EXPECT_NEAR(l.points_per_metre, 72 / 0.0254 / 100, 1e-9);
    for (const auto& d : l.dimensions) {
        EXPECT_EQ(d.text.lines[0].text, format_length(d.value_m, "cm"));
        EXPECT_NEAR((d.line_to - d.line_from).norm(), d.value_m * l.points_per_metre, 1e-6);
    }
    expect_clean(l);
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
    model::set_drawing_rotations(plan, "building");
    LevelLayout l = layout(plan);
    EXPECT_EQ(l.room_labels.size(), static_cast<std::size_t>(n * n));
    expect_clean(l);
}

TEST(Layout, RoomsWithoutWallsStillGetTheirExtent) {
    auto plan = test_plans::l_shaped_room();
    plan.levels[0].walls.clear();
    plan.levels[0].openings.clear();
    LevelLayout l = layout(plan);
    ASSERT_EQ(l.room_labels.size(), 1u);
    std::vector<double> overall;
    for (const auto* d : of_kind(l, DimensionKind::kOverall)) overall.push_back(d->value_m);
    std::sort(overall.begin(), overall.end());
    ASSERT_EQ(overall.size(), 2u);
    EXPECT_NEAR(overall[1], 6 - 0.15, 1e-9);  // the interior polygon, inset by half a wall
    EXPECT_NEAR(overall[0], 5 - 0.15, 1e-9);
    expect_clean(l);
}

TEST(Layout, FiniteLevelDropsNonFinite) {
    auto plan = test_plans::rectangular_room();
    double nan = std::nan("");
    plan.levels[0].walls.push_back(test_plans::wall("x", {0, nan}, {1, 1}));
    plan.levels[0].walls[1].thickness_m = std::numeric_limits<double>::infinity();
    plan.levels[0].drawing_rotation_deg = nan;
    model::Level level = finite_level(plan.levels[0]);
    EXPECT_EQ(level.walls.size(), 4u);
    EXPECT_FALSE(level.walls[1].thickness_m.has_value());
    EXPECT_EQ(level.drawing_rotation_deg, 0);
}

TEST(Format, LengthsAndAreas) {
    EXPECT_EQ(format_length(3.456, "m"), "3.46");
    EXPECT_EQ(format_length(3.456, "cm"), "346");
    EXPECT_EQ(format_length(-0.001, "m"), "0.00");
    EXPECT_EQ(format_length(std::nan(""), "m"), "?");
    EXPECT_EQ(format_length(std::numeric_limits<double>::infinity(), "cm"), "?");
    EXPECT_EQ(format_area(12.345), "12.35 m\u00b2");
}

TEST(Geometry, OverlapAndContainment) {
    Polygon a = oriented_rect({0, 0}, {1, 0}, 2, 2);
    Polygon b = oriented_rect({1.5, 0}, {1, 0}, 2, 2);
    Polygon c = oriented_rect({3.0, 0}, {1, 0}, 2, 2);  // touches b, clear of a
    Polygon turned = oriented_rect({2.3, 2.3}, Vec2(1, 1).normalized(), 2, 0.5);
    EXPECT_TRUE(convex_overlap(a, b));
    EXPECT_NEAR(convex_overlap_depth(a, b), 0.5, 1e-12);
    EXPECT_FALSE(convex_overlap(a, c));
    EXPECT_LE(convex_overlap_depth(a, c), 0);
    EXPECT_FALSE(convex_overlap(b, oriented_rect({3.5, 0}, {1, 0}, 1, 1)));
    EXPECT_FALSE(convex_overlap(a, turned));  // bounding boxes overlap, the shapes do not
    EXPECT_LE(convex_overlap_depth(a, turned), 0);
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
