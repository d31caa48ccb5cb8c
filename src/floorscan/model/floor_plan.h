#pragma once

#include <Eigen/Core>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "floorscan/core/geometry.h"

namespace floorscan::model {

using Vec2 = Eigen::Vector2d;
using Mat3 = Eigen::Matrix3d;

// The measured floor plan: the result of `floorscan plan` (plan.json) and the ground truth of
// `floorscan simulate` (gt.json) share this model. All lengths in metres, in the plan frame
// (x, y horizontal, z up); see Frame for how it relates to the input file.

struct Room {
    std::string id;
    std::string name;
    std::vector<Vec2> polygon;  // interior boundary, counter-clockwise, not closed (last != first)
    double area_m2 = 0;
    double perimeter_m = 0;
    double width_m = 0;           // shorter side of the minimum-area enclosing rectangle
    double length_m = 0;          // longer side
    double ceiling_height_m = 0;  // median floor-to-ceiling height
    double ceiling_min_m = 0;
    double ceiling_max_m = 0;
};

struct Wall {
    std::string id;
    Vec2 start = Vec2::Zero();  // centre line
    Vec2 end = Vec2::Zero();
    std::optional<double> thickness_m;  // only when both faces were seen (or known, in GT)
    double height_m = 0;
    double observed_fraction = 1.0;  // share of the length supported by points
    double length_m() const { return (end - start).norm(); }
};

enum class OpeningType { kDoor, kWindow, kOpening };
const char* opening_type_name(OpeningType type);
OpeningType opening_type_from_name(const std::string& name);

struct Opening {
    std::string id;
    OpeningType type = OpeningType::kDoor;
    std::string wall;  // id of the wall it is in
    Vec2 center = Vec2::Zero();
    double width_m = 0;
    double bottom_m = 0;  // above the level's floor
    double top_m = 0;
};

struct Level {
    std::string name;
    double floor_z = 0;
    double ceiling_z = 0;
    std::vector<Room> rooms;
    std::vector<Wall> walls;
    std::vector<Opening> openings;
    // Drawings of the level are turned by this angle (counter-clockwise, degrees) about the plan
    // origin, so that its dominant wall direction runs along the page. Coordinates here stay in
    // the plan frame; only the drawings (and plan.dxf) are in the turned frame.
    double drawing_rotation_deg = 0;
};

// point_in_plan = rotation * (scale_to_m * (point_in_input - origin_in_input)) + translation
// point_in_input = origin_in_input + rotation^T * (point_in_plan - translation) / scale_to_m
// origin_in_input (input units) holds the large offset of a georeferenced scan (UTM, a national
// grid) exactly: it is subtracted in double before anything becomes float, so plan coordinates
// stay small and precise, and site_offset_m() puts it back for drawings and exchange files.
struct Frame {
    Mat3 rotation = Mat3::Identity();
    double scale_to_m = 1.0;
    Eigen::Vector3d translation = Eigen::Vector3d::Zero();
    Eigen::Vector3d origin_in_input = Eigen::Vector3d::Zero();
    Eigen::Vector3d plan_from_input(const Eigen::Vector3d& point_in_input) const {
        return rotation * (scale_to_m * (point_in_input - origin_in_input)) + translation;
    }
    Eigen::Vector3d input_from_plan(const Eigen::Vector3d& point_in_plan) const {
        return origin_in_input + rotation.transpose() * (point_in_plan - translation) / scale_to_m;
    }
};

// The signed axis permutation nearest to `rotation` (the up-axis and handedness part of a plan
// frame, without the levelling tilt); `rotation` itself when no permutation is within 45 degrees.
Mat3 nearest_axes(const Mat3& rotation);

// Site coordinates are plan coordinates with the input's offset put back, along the plan's axes:
// point_in_site = point_in_plan + site_offset_m(frame), where
// site_offset_m = nearest_axes(rotation) * scale_to_m * origin_in_input. For a scan whose up
// axis is z (a survey scan), site x, y, z are the input's own coordinates in metres; the local
// levelling of the plan is not applied to the offset, so a 0.01 degree tilt estimate does not move
// a point 5000 km away by a kilometre. Zero when the input has no offset (and for gt.json).
Eigen::Vector3d site_offset_m(const Frame& frame);

struct FloorPlan {
    std::string schema = "floorscan.plan/1";
    nlohmann::json input = nlohmann::json::object();  // path, format, points, units, up axis...
    Frame frame;
    std::vector<Level> levels;
    std::uint64_t points_in = 0;
    std::uint64_t points_used = 0;
    std::vector<std::pair<std::string, double>> seconds;  // per pipeline step, in order
    nlohmann::json extra = nlohmann::json::object();      // free-form additions (e.g. GT metadata)
};

// The plane geometry of core/geometry.h, by the names the model's users call it.
using geometry::distance_to_boundary;
using geometry::distance_to_segment;
using geometry::min_area_rect_size;
using geometry::point_in_polygon;
using geometry::polygon_area;
using geometry::polygon_perimeter;
using geometry::segments_cross;
// Fills area, perimeter, width, length and makes the polygon counter-clockwise.
void finish_room_geometry(Room& room);

nlohmann::json to_json(const FloorPlan& plan);
// Throws FormatError naming `source` and the JSON path when a required field is missing.
FloorPlan plan_from_json(const nlohmann::json& j, const std::string& source);
FloorPlan load_plan(const std::string& path);
void save_plan(const FloorPlan& plan, const std::string& path);  // atomic

}  // namespace floorscan::model
