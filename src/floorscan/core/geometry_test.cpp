#include "floorscan/core/geometry.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace floorscan::geometry {
namespace {

constexpr double kPi = 3.14159265358979323846;

const std::vector<Vec2> kLShape = {{0, 0}, {4, 0}, {4, 2}, {2, 2}, {2, 4}, {0, 4}};

// A star-shaped polygon around the origin: `n` corners at random radii in angle order (simple,
// counter-clockwise, concave in general).
std::vector<Vec2> random_star(std::mt19937& rng, int n) {
    std::uniform_real_distribution<double> radius(0.5, 3.0), jitter(-0.3, 0.3);
    std::vector<Vec2> poly;
    for (int i = 0; i < n; ++i) {
        double a = 2 * kPi * (i + 0.5 + jitter(rng)) / n;
        double r = radius(rng);
        poly.emplace_back(r * std::cos(a), r * std::sin(a));
    }
    return poly;
}

// The winding number of `polygon` about `p`: an independent inside test for simple polygons.
int winding(const Vec2& p, const std::vector<Vec2>& polygon) {
    double turn = 0;
    for (std::size_t i = 0, n = polygon.size(); i < n; ++i) {
        Vec2 a = polygon[i] - p, b = polygon[(i + 1) % n] - p;
        turn += std::atan2(cross(a, b), a.dot(b));
    }
    return static_cast<int>(std::lround(turn / (2 * kPi)));
}

TEST(Geometry, AreaAndPerimeter) {
    EXPECT_DOUBLE_EQ(polygon_area(kLShape), 12.0);
    EXPECT_DOUBLE_EQ(polygon_perimeter(kLShape), 16.0);
    std::vector<Vec2> clockwise(kLShape.rbegin(), kLShape.rend());
    EXPECT_DOUBLE_EQ(polygon_area(clockwise), -12.0);
    EXPECT_DOUBLE_EQ(polygon_area({}), 0.0);
    EXPECT_GT(cross({1, 0}, {0, 1}), 0);  // a left turn
}

TEST(Geometry, PointInPolygonTakesThePointFirst) {
    EXPECT_TRUE(point_in_polygon({1, 3}, kLShape));
    EXPECT_TRUE(point_in_polygon({3, 1}, kLShape));
    EXPECT_FALSE(point_in_polygon({3, 3}, kLShape));  // the cut-away corner
    EXPECT_FALSE(point_in_polygon({-1, 1}, kLShape));
    EXPECT_FALSE(point_in_polygon({1, 1}, {}));
}

TEST(Geometry, PointInPolygonAgreesWithTheWindingNumberOnRandomPolygons) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> coord(-3.5, 3.5);
    int inside = 0;
    for (int trial = 0; trial < 200; ++trial) {
        auto poly = random_star(rng, 3 + trial % 12);
        if (trial % 2) std::reverse(poly.begin(), poly.end());  // either orientation
        for (int k = 0; k < 50; ++k) {
            Vec2 p(coord(rng), coord(rng));
            if (distance_to_boundary(p, poly) < 1e-9) continue;  // on an edge: either way
            bool in = point_in_polygon(p, poly);
            EXPECT_EQ(in, winding(p, poly) != 0) << "trial " << trial << " point " << p.transpose();
            inside += in;
        }
    }
    EXPECT_GT(inside, 1000);  // the sample is not all outside
}

TEST(Geometry, TriangulationCoversTheAreaOfRandomPolygons) {
    EXPECT_EQ(triangulate_polygon(kLShape).size(), 4u);
    std::mt19937 rng(11);
    for (int trial = 0; trial < 200; ++trial) {
        auto poly = random_star(rng, 3 + trial % 14);
        if (trial % 2) std::reverse(poly.begin(), poly.end());
        auto tris = triangulate_polygon(poly);
        EXPECT_EQ(tris.size(), poly.size() - 2) << "trial " << trial;
        double sum = 0;
        for (const auto& t : tris) {
            double a = polygon_area({poly[t[0]], poly[t[1]], poly[t[2]]});
            EXPECT_GT(a, 0) << "trial " << trial;  // counter-clockwise
            sum += a;
        }
        EXPECT_NEAR(sum, std::abs(polygon_area(poly)), 1e-9) << "trial " << trial;
    }
}

TEST(Geometry, ConvexHullAndMinimumRectangleOfRotatedRectangles) {
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> unit(0, 1);
    for (int trial = 0; trial < 50; ++trial) {
        double angle = unit(rng) * kPi, w = 1 + 3 * unit(rng), l = w + 4 * unit(rng);
        Vec2 u(std::cos(angle), std::sin(angle)), v(-u.y(), u.x());
        std::vector<Vec2> points;
        for (int k = 0; k < 100; ++k) points.push_back(l * unit(rng) * u + w * unit(rng) * v);
        for (double a : {0.0, 1.0})
            for (double b : {0.0, 1.0}) points.push_back(l * a * u + w * b * v);
        auto hull = convex_hull(points);
        EXPECT_EQ(hull.size(), 4u) << "trial " << trial;
        EXPECT_NEAR(polygon_area(hull), w * l, 1e-9);  // counter-clockwise
        auto [width, length] = min_area_rect_size(points);
        EXPECT_NEAR(width, w, 1e-9);
        EXPECT_NEAR(length, l, 1e-9);
    }
    EXPECT_EQ(min_area_rect_size({{0, 0}, {1, 1}}), std::make_pair(0.0, 0.0));
}

TEST(Geometry, Distances) {
    EXPECT_DOUBLE_EQ(distance_to_segment({1, 1}, {0, 0}, {2, 0}), 1.0);
    EXPECT_DOUBLE_EQ(distance_to_segment({3, 0}, {0, 0}, {2, 0}), 1.0);  // past the end
    EXPECT_DOUBLE_EQ(distance_to_segment({0, 2}, {0, 0}, {0, 0}), 2.0);  // a point segment
    EXPECT_DOUBLE_EQ(distance_to_boundary({3, 3}, kLShape), 1.0);
    EXPECT_TRUE(std::isinf(distance_to_boundary({0, 0}, {})));
    EXPECT_TRUE(point_on_segment({1, 1e-7}, {0, 0}, {2, 0}, 1e-6));
    EXPECT_FALSE(point_on_segment({1, 1e-5}, {0, 0}, {2, 0}, 1e-6));
    EXPECT_FALSE(point_on_segment({3, 0}, {0, 0}, {2, 0}, 1e-6));  // beyond the end
}

TEST(Geometry, SegmentCrossing) {
    EXPECT_TRUE(segments_cross({0, 0}, {2, 2}, {0, 2}, {2, 0}));
    EXPECT_FALSE(segments_cross({0, 0}, {2, 2}, {3, 0}, {3, 5}));
    EXPECT_FALSE(segments_cross({0, 0}, {2, 0}, {2, 0}, {3, 1}));  // end to end
    EXPECT_FALSE(segments_cross({0, 0}, {2, 0}, {1, 0}, {1, 1}));  // a T touching
    EXPECT_FALSE(segments_cross({0, 0}, {2, 0}, {1, 0}, {3, 0}));  // collinear overlap
    // An end 1e-10 m off the other's line: a crossing without tolerance, none with 1e-9 m^2.
    EXPECT_TRUE(segments_cross({0, 0}, {2, 0}, {1, -1e-10}, {1, 1}));
    EXPECT_FALSE(segments_cross({0, 0}, {2, 0}, {1, -1e-10}, {1, 1}, 1e-9));
    // Against the crossing point solved from the two lines, on random segments.
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> coord(0, 1);
    for (int k = 0; k < 2000; ++k) {
        Vec2 a(coord(rng), coord(rng)), b(coord(rng), coord(rng));
        Vec2 c(coord(rng), coord(rng)), d(coord(rng), coord(rng));
        const double den = cross(b - a, d - c);
        const double s = cross(c - a, d - c) / den, t = cross(c - a, b - a) / den;
        const bool inside = s > 1e-9 && s < 1 - 1e-9 && t > 1e-9 && t < 1 - 1e-9;
        const bool outside = s < -1e-9 || s > 1 + 1e-9 || t < -1e-9 || t > 1 + 1e-9;
        if (inside) {
            EXPECT_TRUE(segments_cross(a, b, c, d)) << k;
        }
        if (outside) {
            EXPECT_FALSE(segments_cross(a, b, c, d)) << k;
        }
    }
}

TEST(Geometry, ClipHalfPlane) {
    const std::vector<Vec2> square = {{0, 0}, {2, 0}, {2, 2}, {0, 2}};
    auto left = clip_half_plane(square, {1, 0}, 0.5);  // x <= 0.5
    EXPECT_NEAR(polygon_area(left), 1.0, 1e-12);
    for (const auto& p : left) EXPECT_LE(p.x(), 0.5 + 1e-12);
    EXPECT_TRUE(clip_half_plane(square, {1, 0}, -1).empty());
    EXPECT_NEAR(polygon_area(clip_half_plane(square, {1, 1}, 10)), 4.0, 1e-12);
}

}  // namespace
}  // namespace floorscan::geometry
