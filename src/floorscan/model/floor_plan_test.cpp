#include "floorscan/model/floor_plan.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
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
