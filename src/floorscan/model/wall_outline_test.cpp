#include "floorscan/model/wall_outline.h"

#include <gtest/gtest.h>

#include <limits>

namespace floorscan::model {
namespace {

Wall wall(const std::string& id, Vec2 a, Vec2 b, std::optional<double> thickness = 0.2) {
    Wall w;
    w.id = id;
    w.start = a;
    w.end = b;
    w.thickness_m = thickness;
    return w;
}

Opening door(const std::string& on_wall, Vec2 center, double width) {
    Opening o;
    o.id = "d" + on_wall;
    o.wall = on_wall;
    o.center = center;
    o.width_m = width;
    return o;
}

// An L corner, a wall continued straight on, and a tee.
Level sample_level() {
    Level level;
    level.walls = {wall("w1", {0, 0}, {4, 0}), wall("w2", {4, 0}, {4, 3}, std::nullopt),
                   wall("w3", {4, 3}, {7, 3}, 0.1), wall("w4", {2, 0}, {2, -2})};
    return level;
}

TEST(WallOutlines, EndsReachTheFarFaceAtCornersAndTees) {
    auto out = wall_outlines(sample_level(), 0.12);
    ASSERT_EQ(out.walls.size(), 4u);
    const auto& w1 = out.walls[0];
    EXPECT_NEAR(w1.extend_a, 0, 1e-12);     // free end
    EXPECT_NEAR(w1.extend_b, 0.06, 1e-12);  // meets w2, whose thickness is assumed
    EXPECT_TRUE(out.walls[1].assumed);
    EXPECT_NEAR(out.walls[1].thickness, 0.12, 1e-12);
    EXPECT_NEAR(out.walls[1].extend_a, 0.1, 1e-12);   // meets w1 (0.2 thick)
    EXPECT_NEAR(out.walls[1].extend_b, 0.05, 1e-12);  // meets w3 (0.1 thick)
    EXPECT_NEAR(out.walls[3].extend_a, 0.1, 1e-12);   // the tee into w1's middle
    EXPECT_NEAR(w1.u.x(), 1, 1e-12);
    EXPECT_NEAR(w1.n.y(), 1, 1e-12);
}

TEST(WallOutlines, CollinearContinuationIsNotLengthened) {
    Level level;
    level.walls = {wall("a", {0, 0}, {2, 0}), wall("b", {2, 0}, {5, 0}), wall("c", {2, 0}, {2, 2})};
    auto out = wall_outlines(level, 0.12);
    EXPECT_NEAR(out.walls[0].extend_b, 0, 1e-12);
    EXPECT_NEAR(out.walls[1].extend_a, 0, 1e-12);
    EXPECT_NEAR(out.walls[2].extend_a, 0.1, 1e-12);
}

TEST(WallOutlines, OpeningsGoOnTheirWallClampedAndSorted) {
    Level level = sample_level();
    level.openings = {door("w1", {3, 0}, 0.8),    door("w1", {1, 0}, 0.9),
                      door("", {4.02, 1.5}, 1.0),  // no id: the nearest wall
                      door("w3", {6.9, 3}, 0.6),   // reaches past the end: clamped
                      door("", {20, 20}, 0.8),     // on no wall
                      door("w1", {2, 0}, 0)};      // no width
    level.walls.push_back(wall("bad", {std::numeric_limits<double>::quiet_NaN(), 0}, {1, 1}));
    auto out = wall_outlines(level, 0.12);
    EXPECT_EQ(out.dropped_walls, 1u);
    EXPECT_EQ(out.dropped_openings, 1u);
    ASSERT_EQ(out.unplaced_openings.size(), 1u);
    EXPECT_EQ(out.unplaced_openings[0], 4u);
    ASSERT_EQ(out.openings.size(), 4u);
    ASSERT_EQ(out.walls[0].gaps.size(), 2u);
    EXPECT_NEAR(out.walls[0].gaps[0].first, 0.55, 1e-12);
    EXPECT_NEAR(out.walls[0].gaps[1].second, 3.4, 1e-12);
    EXPECT_EQ(out.openings[2].outline, 1u);
    EXPECT_NEAR(out.openings[2].s0, 1.0, 1e-9);
    EXPECT_NEAR(out.openings[3].s1, 3.0, 1e-12);
    EXPECT_FALSE(drawable(Vec2(2e7, 0)));
}

TEST(WallOutlines, SideFacingNeedsMostProbes) {
    auto out = wall_outlines(sample_level(), 0.12);
    const auto& w1 = out.walls[0];  // along +x; its left side is +y
    auto above = [](const Vec2& p) { return p.y() > 0; };
    EXPECT_TRUE(wall_side_faces(w1, 1, above));
    EXPECT_FALSE(wall_side_faces(w1, -1, above));
    // Inside only around the middle probe (a cross wall's room): not facing.
    auto middle = [](const Vec2& p) { return p.y() > 0 && std::abs(p.x() - 2) < 0.3; };
    EXPECT_FALSE(wall_side_faces(w1, 1, middle));
}

// Pieces: gaps at openings, mitres at the L corner, flush ends at the tee; the pieces of an L
// corner meet on the mitre line and do not overlap.
TEST(WallPieces, MitredAtCornersSplitAtOpenings) {
    Level level;
    level.walls = {wall("w1", {0, 0}, {4, 0}), wall("w2", {4, 0}, {4, 3}),
                   wall("w3", {2, 0}, {2, 2}, 0.1)};
    level.openings = {door("w1", {1, 0}, 0.8)};
    auto outlines = wall_outlines(level, 0.12);
    ASSERT_TRUE(outlines.walls[0].mitre_b.has_value());
    EXPECT_FALSE(outlines.walls[0].mitre_a.has_value());  // a free end
    EXPECT_FALSE(outlines.walls[2].mitre_a.has_value());  // a tee
    auto pieces = wall_pieces(outlines);
    ASSERT_EQ(pieces.size(), 4u);  // w1 in two, w2, w3
    EXPECT_EQ(pieces[0].outline, 0u);
    EXPECT_NEAR(pieces[0].polygon[1].x(), 0.6, 1e-12);  // up to the door's jamb
    EXPECT_NEAR(pieces[1].polygon[0].x(), 1.4, 1e-12);
    // w1's outer (-n) face ends at the corner's outer point, its inner face at the inner one.
    EXPECT_NEAR(pieces[1].polygon[1].x(), 4.1, 1e-12);
    EXPECT_NEAR(pieces[1].polygon[1].y(), -0.1, 1e-12);
    EXPECT_NEAR(pieces[1].polygon[2].x(), 3.9, 1e-12);
    EXPECT_NEAR(pieces[1].polygon[2].y(), 0.1, 1e-12);
    double area = 0;
    for (const auto& p : pieces) area += std::abs(polygon_area(p.polygon));
    // w1 4.0 less the door, w2 3.0 (from the corner), w3 2.0 and on to w1's far face.
    EXPECT_NEAR(area, 0.2 * (4.0 - 0.8) + 0.2 * 3.0 + 0.1 * 2.1, 1e-9);
}

}  // namespace
}  // namespace floorscan::model
