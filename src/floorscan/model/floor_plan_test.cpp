#include "floorscan/model/floor_plan.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "floorscan/core/error.h"
#include "support/test_support.h"

namespace floorscan::model {
namespace {

using nlohmann::json;

TEST(Frame, OriginInInputIsSubtractedFirstAndRoundTripsExactly) {
    Frame f;
    f.rotation = Eigen::AngleAxisd(0.01, Eigen::Vector3d::UnitX()).toRotationMatrix();
    f.scale_to_m = 0.001;
    f.origin_in_input = {500'000'000.0, 5'000'000'000.0, 200'000.0};  // mm
    const Eigen::Vector3d p_in(500'001'234.5, 5'000'002'345.5, 201'500.0);
    const Eigen::Vector3d p_plan = f.plan_from_input(p_in);
    EXPECT_LT(p_plan.norm(), 10.0);  // small numbers, float-safe
    EXPECT_NEAR((f.input_from_plan(p_plan) - p_in).norm(), 0.0, 1e-6);
}

TEST(Frame, SiteOffsetPutsTheInputOffsetBackAlongThePlanAxes) {
    Frame f;
    f.origin_in_input = {500'000.0, 5'000'000.0, 200.0};
    EXPECT_EQ(site_offset_m(f), Eigen::Vector3d(500'000.0, 5'000'000.0, 200.0));
    // A tiny levelling tilt does not tilt the offset (it would move z by 870 m at 5000 km).
    f.rotation = Eigen::AngleAxisd(1e-4, Eigen::Vector3d::UnitX()).toRotationMatrix();
    EXPECT_EQ(site_offset_m(f), Eigen::Vector3d(500'000.0, 5'000'000.0, 200.0));
    // A +y-up input in cm: plan z is input y, plan y is -input z.
    Eigen::Matrix3d y_up;
    y_up << 1, 0, 0, 0, 0, -1, 0, 1, 0;
    f.rotation = y_up;
    f.scale_to_m = 0.01;
    f.origin_in_input = {1000.0, 20000.0, 300000.0};
    EXPECT_TRUE(site_offset_m(f).isApprox(Eigen::Vector3d(10.0, -3000.0, 200.0)));
    EXPECT_EQ(nearest_axes(y_up), y_up);
    // No offset: no site shift, whatever the rotation.
    EXPECT_EQ(site_offset_m(Frame{}), Eigen::Vector3d::Zero());
}

TEST(PlanJson, FrameWithOriginRoundTrips) {
    FloorPlan plan;
    plan.frame.origin_in_input = {500'000.0, 5'000'000.0, 201.0};
    plan.frame.translation = {0.5, -0.25, 0.0};
    const FloorPlan back = plan_from_json(to_json(plan), "x.json");
    EXPECT_EQ(back.frame.origin_in_input, plan.frame.origin_in_input);
    EXPECT_EQ(back.frame.translation, plan.frame.translation);
    EXPECT_EQ(to_json(plan)["frame"]["site_offset_m"][2].get<double>(), 201.0);
}

// The definition: for every hull edge, the box of all points along and across it.
std::pair<double, double> rect_by_every_edge(const std::vector<Vec2>& points) {
    double best = std::numeric_limits<double>::infinity();
    std::pair<double, double> out{0, 0};
    for (std::size_t i = 0; i < points.size(); ++i) {
        for (std::size_t j = 0; j < points.size(); ++j) {
            Vec2 u = points[j] - points[i];
            if (i == j || u.norm() == 0) continue;
            u.normalize();
            const Vec2 v(-u.y(), u.x());
            double a0 = 1e300, a1 = -1e300, b0 = 1e300, b1 = -1e300;
            for (const auto& p : points) {
                a0 = std::min(a0, p.dot(u)), a1 = std::max(a1, p.dot(u));
                b0 = std::min(b0, p.dot(v)), b1 = std::max(b1, p.dot(v));
            }
            if ((a1 - a0) * (b1 - b0) < best) {
                best = (a1 - a0) * (b1 - b0);
                out = {std::min(a1 - a0, b1 - b0), std::max(a1 - a0, b1 - b0)};
            }
        }
    }
    return out;
}

TEST(MinAreaRect, RotatingCalipersMatchTheDefinition) {
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-3, 3);
    for (int trial = 0; trial < 200; ++trial) {
        std::vector<Vec2> points(3 + rng() % 12);
        for (auto& p : points) p = Vec2(u(rng), 0.5 * u(rng));
        const auto fast = min_area_rect_size(points);
        const auto slow = rect_by_every_edge(points);
        // Equal areas (a triangle's box has the same area along each of its edges) may come
        // with other sides: the area is what is minimal.
        EXPECT_NEAR(fast.first * fast.second, slow.first * slow.second, 1e-9) << trial;
        EXPECT_LE(fast.first, fast.second);
    }
    // A rectangle turned by 30 degrees, with points on its sides; and a fine circle.
    const Eigen::Rotation2Dd turn(M_PI / 6);
    std::vector<Vec2> box;
    for (int k = 0; k <= 10; ++k) {
        box.push_back(turn * Vec2(0.4 * k, 0));
        box.push_back(turn * Vec2(0.4 * k, 2.5));
    }
    const auto r = min_area_rect_size(box);
    EXPECT_NEAR(r.first, 2.5, 1e-9);
    EXPECT_NEAR(r.second, 4.0, 1e-9);
    std::vector<Vec2> circle;
    for (int k = 0; k < 200000; ++k)
        circle.emplace_back(5 * std::cos(2 * M_PI * k / 200000),
                            5 * std::sin(2 * M_PI * k / 200000));
    EXPECT_NEAR(min_area_rect_size(circle).first, 10.0, 1e-6);
}

std::string error_of(const std::string& text) {
    try {
        plan_from_json(json::parse(text), "plan.json");
    } catch (const FormatError& e) {
        return e.what();
    }
    return "no error";
}

TEST(PlanJson, SchemaErrorsNameTheFileAndTheKey) {
    EXPECT_EQ(error_of(R"({"levels": ["a", "b"]})"),
              "model: plan.json: levels[0]: expected an object");
    EXPECT_EQ(error_of(R"({"levels": [{"rooms": "x"}]})"),
              "model: plan.json: levels[0].rooms: expected an array");
    EXPECT_EQ(error_of(R"({"levels": [{"walls": [{"start": [0, 0], "end": [1, "y"]}]}]})"),
              "model: plan.json: levels[0].walls[0].end: expected a point [x, y]");
    EXPECT_EQ(error_of(R"({"levels": [{"rooms": [{"polygon": [[0,0],[1,0],[1,1]],
              "ceiling_height_m": "tall"}]}]})"),
              "model: plan.json: levels[0].rooms[0].ceiling_height_m: expected a number");
    EXPECT_EQ(error_of(R"({"levels": [], "frame": {"rotation": [[1,0,0],[0,1,0],[0,0,"z"]]}})"),
              "model: plan.json: frame.rotation[2]: expected [x, y, z] numbers");
    EXPECT_EQ(error_of(R"({"levels": [], "frame": {"scale_to_m": -1}})"),
              "model: plan.json: frame.scale_to_m: expected a positive scale");
    EXPECT_EQ(error_of(R"({"levels": {}})"), "model: plan.json: levels: expected an array");
    EXPECT_EQ(error_of(R"({"levels": [{"rooms": null, "name": 3}]})"), "no error");
}

TEST(PlanJson, NumbersBeyondDoubleAreAFormatErrorNamingTheFile) {
    const std::string dir = testing::temp_dir("huge");
    const std::string path = dir + "/plan.json";
    testing::write_text(path, R"({"levels": [{"floor_z": 1e400}]})");
    try {
        load_plan(path);
        FAIL() << "accepted 1e400";
    } catch (const FormatError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find(path), std::string::npos) << what;
        EXPECT_NE(what.find("1e400"), std::string::npos) << what;
        EXPECT_EQ(what.find("json.exception"), std::string::npos) << what;
    }
    EXPECT_THROW(load_plan(dir), InputError);  // a folder
    EXPECT_THROW(load_plan(dir + "/missing.json"), InputError);
}

}  // namespace
}  // namespace floorscan::model
