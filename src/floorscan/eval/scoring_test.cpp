// The sparse scoring kernels against the dense definitions, and plans far larger than any
// building (which must be scored, or refused, without a distance matrix of every pair).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "floorscan/core/error.h"
#include "floorscan/eval/evaluate.h"
#include "floorscan/eval/hungarian.h"
#include "floorscan/eval/point_index.h"
#include "floorscan/eval/polygon_overlap.h"

namespace floorscan::eval {
namespace {

using model::Vec2;

double total_cost(const Eigen::MatrixXd& cost, const std::vector<int>& assignment,
                  double unassigned) {
    double sum = 0;
    for (std::size_t i = 0; i < assignment.size(); ++i)
        sum += assignment[i] >= 0 ? cost(static_cast<int>(i), assignment[i]) : unassigned;
    return sum;
}

TEST(AssignSparse, SameOptimumAsTheDenseHungarian) {
    std::mt19937 rng(7);
    for (int trial = 0; trial < 300; ++trial) {
        const int rows = 1 + static_cast<int>(rng() % 9), cols = 1 + static_cast<int>(rng() % 9);
        const double unassigned = 1.0;
        Eigen::MatrixXd dense = Eigen::MatrixXd::Constant(rows, cols, unassigned);
        std::vector<std::vector<SparseEdge>> sparse(static_cast<std::size_t>(rows));
        std::uniform_real_distribution<double> cost(0.0, 1.0);
        for (int i = 0; i < rows; ++i) {
            for (int j = 0; j < cols; ++j) {
                if (rng() % 3 == 0) continue;  // not a candidate pair
                dense(i, j) = cost(rng);
                sparse[static_cast<std::size_t>(i)].push_back({j, dense(i, j)});
            }
        }
        // Dense rows beyond the columns cost `unassigned` each (they cannot be assigned).
        const auto a = assign_min_cost(dense);
        const auto b = assign_sparse(cols, sparse, unassigned);
        EXPECT_NEAR(total_cost(dense, a, unassigned), total_cost(dense, b, unassigned), 1e-9)
            << "trial " << trial;
        std::vector<int> used(static_cast<std::size_t>(cols), 0);
        for (int c : b) {
            if (c >= 0) {
                EXPECT_EQ(++used[static_cast<std::size_t>(c)], 1);
            }
        }
    }
}

TEST(MatchPointsWithin, SameCountAndTotalAsTheDenseMatching) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> coord(0.0, 1.0);
    for (int trial = 0; trial < 200; ++trial) {
        std::vector<Vec2> a(rng() % 30), b(rng() % 30);
        for (auto& p : a) p = Vec2(coord(rng), coord(rng));
        for (auto& p : b) p = Vec2(coord(rng), coord(rng));
        const double tolerance = 0.05 + 0.2 * coord(rng);
        Eigen::MatrixXd d(a.size(), b.size());
        for (std::size_t i = 0; i < a.size(); ++i) {
            for (std::size_t j = 0; j < b.size(); ++j) d(i, j) = (a[i] - b[j]).norm();
        }
        const auto dense = match_within(d, tolerance);
        const auto sparse = match_points_within(a, b, tolerance);
        ASSERT_EQ(dense.size(), sparse.size()) << "trial " << trial;
        double sum_dense = 0, sum_sparse = 0;
        for (const auto& [i, j] : dense) sum_dense += d(i, j);
        for (const auto& [i, j] : sparse) {
            EXPECT_LE(d(i, j), tolerance);
            sum_sparse += d(i, j);
        }
        EXPECT_NEAR(sum_dense, sum_sparse, 1e-9) << "trial " << trial;
    }
}

TEST(PointIndex, NearestFirstWithinTheRadius) {
    std::vector<Vec2> points = {{0, 0}, {1, 0}, {0.3, 0.1}, {5, 5}, {-0.2, 0}};
    const PointIndex grid(points);
    const auto near = grid.within(Vec2(0, 0), 0.5);
    ASSERT_EQ(near.size(), 3u);
    EXPECT_EQ(near[0].first, 0);
    EXPECT_EQ(near[1].first, 4);
    EXPECT_EQ(near[2].first, 2);
    const auto one = grid.within(Vec2(4, 4), 100.0, 1);
    ASSERT_EQ(one.size(), 1u);
    EXPECT_EQ(one[0].first, 3);
    EXPECT_TRUE(grid.within(Vec2(4, 4), 100.0, 1, 7).empty());  // no points in group 7
    const std::vector<int> groups = {0, 1, 0, 1, 0};
    const PointIndex by_group(points, &groups);
    const auto in_one = by_group.within(Vec2(0, 0), 10.0, 0, 1);
    ASSERT_EQ(in_one.size(), 2u);
    EXPECT_EQ(in_one[0].first, 1);
    EXPECT_EQ(in_one[1].first, 3);
}

// The definition of room_corners: rescan from the start after every removal.
std::vector<Vec2> corners_by_rescanning(std::vector<Vec2> corners, double tolerance) {
    bool changed = true;
    while (changed && corners.size() > 3) {
        changed = false;
        for (std::size_t i = 0; i < corners.size() && corners.size() > 3; ++i) {
            const std::size_t n = corners.size();
            const Vec2& prev = corners[(i + n - 1) % n];
            const Vec2 chord = corners[(i + 1) % n] - prev;
            const Vec2 offset = corners[i] - prev;
            const double length = chord.norm();
            const double dev =
                length > 0 ? std::abs(chord.x() * offset.y() - chord.y() * offset.x()) / length
                           : offset.norm();
            if (dev <= tolerance) {
                corners.erase(corners.begin() + static_cast<std::ptrdiff_t>(i));
                changed = true;
                break;
            }
        }
    }
    return corners;
}

TEST(RoomCorners, SameAsRescanningAfterEveryRemoval) {
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> jitter(-0.004, 0.004);
    for (int trial = 0; trial < 100; ++trial) {
        std::vector<Vec2> polygon;
        const int sides = 3 + static_cast<int>(rng() % 6);
        for (int s = 0; s < sides; ++s) {
            const double a0 = 2 * M_PI * s / sides, a1 = 2 * M_PI * (s + 1) / sides;
            const int steps = 1 + static_cast<int>(rng() % 5);
            for (int k = 0; k < steps; ++k) {
                const double t = static_cast<double>(k) / steps;
                Vec2 p = (1 - t) * Vec2(std::cos(a0), std::sin(a0)) +
                         t * Vec2(std::cos(a1), std::sin(a1));
                polygon.push_back(p + Vec2(jitter(rng), jitter(rng)));
                if (rng() % 4 == 0) polygon.push_back(polygon.back());  // a duplicate
            }
        }
        EXPECT_EQ(room_corners(polygon, 0.005), corners_by_rescanning(polygon, 0.005))
            << "trial " << trial;
    }
}

TEST(PolygonOverlap, ManyVerticesStayExact) {
    // A circle of 200 000 vertices against a square through its centre.
    std::vector<Vec2> circle;
    const int n = 200'000;
    for (int k = 0; k < n; ++k) {
        const double a = 2 * M_PI * k / n;
        circle.emplace_back(5 * std::cos(a), 5 * std::sin(a));
    }
    const std::vector<Vec2> square = {{0, 0}, {10, 0}, {10, 10}, {0, 10}};
    const double quarter = 0.25 * 0.5 * n * 25 * std::sin(2 * M_PI / n);
    EXPECT_NEAR(polygon_intersection_area(circle, square), quarter, 1e-6);
    EXPECT_NEAR(polygon_region_area(circle), 4 * quarter, 1e-5);
}

model::FloorPlan grid_of_rooms(int side, double offset) {
    model::FloorPlan plan;
    model::Level level;
    for (int i = 0; i < side; ++i) {
        for (int j = 0; j < side; ++j) {
            model::Room room;
            room.id = "r" + std::to_string(i * side + j);
            const double x = 4.1 * i + offset, y = 4.1 * j;
            room.polygon = {{x, y}, {x + 4, y}, {x + 4, y + 4}, {x, y + 4}};
            model::finish_room_geometry(room);
            level.rooms.push_back(room);
            model::Wall wall;
            wall.id = "w" + room.id;
            wall.start = {x, y - 0.05};
            wall.end = {x + 4, y - 0.05};
            level.walls.push_back(wall);
        }
    }
    plan.levels.push_back(level);
    return plan;
}

TEST(Evaluate, FiveThousandRoomsAgainstThemselves) {
    const model::FloorPlan plan = grid_of_rooms(71, 0.0);  // 5041 rooms
    EvalOptions options;
    options.align = AlignMode::kNone;
    const EvalResult r = evaluate(plan, plan, options);
    EXPECT_EQ(r.overall.rooms.tp, 5041);
    EXPECT_DOUBLE_EQ(r.overall.rooms.f1(), 1.0);
    EXPECT_DOUBLE_EQ(r.overall.corners[0].prf.f1(), 1.0);
    // The fit finds the same rooms from a shifted copy.
    options.align = AlignMode::kFit;
    const EvalResult fit = evaluate(grid_of_rooms(71, 0.3), plan, options);
    EXPECT_EQ(fit.overall.rooms.tp, 5041);
    EXPECT_NEAR(fit.gt_from_plan.translation.x(), -0.3, 1e-6);
}

TEST(Evaluate, PlansBeyondTheLimitsAreRefusedNamingTheFile) {
    EvalOptions options;
    options.max_rooms = 100;
    try {
        check_sizes(grid_of_rooms(11, 0), "big.json", options);
        FAIL();
    } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()),
                  "eval: big.json: levels: 121 rooms; eval scores up to 100");
    }
    options = EvalOptions{};
    options.max_polygon_vertices = 3;
    try {
        check_sizes(grid_of_rooms(1, 0), "v.json", options);
        FAIL();
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("v.json: levels[0].rooms[0]"), std::string::npos);
    }
}

}  // namespace
}  // namespace floorscan::eval
