#include "floorscan/eval/polygon_overlap.h"

#include <gtest/gtest.h>

#include <cmath>

namespace floorscan::eval {
namespace {

using model::Vec2;

std::vector<Vec2> rect(double x0, double y0, double x1, double y1) {
    return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
}

// An L: the 4 x 3 rectangle without its top-right 2 x 1.5 corner; area 12 - 3 = 9.
std::vector<Vec2> l_shape() { return {{0, 0}, {4, 0}, {4, 1.5}, {2, 1.5}, {2, 3}, {0, 3}}; }

TEST(PolygonOverlap, Rectangles) {
    EXPECT_NEAR(polygon_intersection_area(rect(0, 0, 2, 2), rect(1, 1, 3, 3)), 1.0, 1e-12);
    EXPECT_NEAR(polygon_iou(rect(0, 0, 2, 2), rect(1, 1, 3, 3)), 1.0 / 7.0, 1e-12);
    EXPECT_NEAR(polygon_iou(rect(0, 0, 2, 2), rect(0, 0, 2, 2)), 1.0, 1e-12);
    EXPECT_EQ(polygon_intersection_area(rect(0, 0, 1, 1), rect(2, 2, 3, 3)), 0.0);
    // Touching along an edge: no area in common.
    EXPECT_NEAR(polygon_intersection_area(rect(0, 0, 1, 1), rect(1, 0, 2, 1)), 0.0, 1e-12);
}

TEST(PolygonOverlap, OrientationDoesNotMatter) {
    auto cw = rect(0, 0, 2, 2);
    std::reverse(cw.begin(), cw.end());
    EXPECT_NEAR(polygon_intersection_area(cw, rect(1, 0, 3, 2)), 2.0, 1e-12);
}

TEST(PolygonOverlap, LShapeAgainstKnownValues) {
    EXPECT_NEAR(polygon_region_area(l_shape()), 9.0, 1e-12);
    // The square [1,3]x[1,3] covers 2 x 0.5 of the lower arm plus 1 x 1.5 of the upright: 2.5.
    const auto square = rect(1, 1, 3, 3);
    EXPECT_NEAR(polygon_intersection_area(l_shape(), square), 2.5, 1e-12);
    EXPECT_NEAR(polygon_iou(l_shape(), square), 2.5 / (9.0 + 4.0 - 2.5), 1e-12);
    // The L against its own bounding box: 9 / 12.
    EXPECT_NEAR(polygon_iou(l_shape(), rect(0, 0, 4, 3)), 0.75, 1e-12);
}

TEST(PolygonOverlap, RotatedSquareAgainstAnalyticArea) {
    // A unit square turned 45 degrees about the centre of another unit square: their intersection
    // is a regular octagon with side sqrt(2) - 1, area 2 (sqrt(2) - 1).
    std::vector<Vec2> diamond;
    const double r = std::sqrt(0.5);
    for (int k = 0; k < 4; ++k) {
        const double a = M_PI / 2 + k * M_PI / 2;
        diamond.push_back({r * std::cos(a), r * std::sin(a)});
    }
    EXPECT_NEAR(polygon_intersection_area(rect(-0.5, -0.5, 0.5, 0.5), diamond),
                2 * (std::sqrt(2.0) - 1), 1e-12);
}

TEST(PolygonOverlap, NonConvexBothSides) {
    // Two Ls, the second mirrored left-right: they share the lower arm only. Also checked against
    // a point-in-polygon raster estimate.
    const auto a = l_shape();
    std::vector<Vec2> b;
    for (const auto& p : a) b.push_back({4 - p.x(), p.y()});
    double raster = 0;
    const double step = 0.001;
    auto inside = [](const std::vector<Vec2>& poly, const Vec2& q) {
        bool in = false;
        for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
            if ((poly[i].y() > q.y()) != (poly[j].y() > q.y()) &&
                q.x() < (poly[j].x() - poly[i].x()) * (q.y() - poly[i].y()) /
                                (poly[j].y() - poly[i].y()) +
                            poly[i].x()) {
                in = !in;
            }
        }
        return in;
    };
    for (double x = step / 2; x < 4; x += step) {
        for (double y = step / 2; y < 3; y += step * 10) {
            if (inside(a, {x, y}) && inside(b, {x, y})) raster += step * step * 10;
        }
    }
    // The lower arm 4 x 1.5 is shared (6); the uprights over [0,2] and [2,4] only touch.
    EXPECT_NEAR(polygon_intersection_area(a, b), 6.0, 1e-12);
    EXPECT_NEAR(polygon_intersection_area(a, b), raster, 0.01);
}

}  // namespace
}  // namespace floorscan::eval
