#include "floorscan/model/floor_plan.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "floorscan/core/atomic_file.h"
#include "floorscan/core/error.h"

namespace floorscan::model {

using nlohmann::json;

const char* opening_type_name(OpeningType type) {
    switch (type) {
        case OpeningType::kDoor:
            return "door";
        case OpeningType::kWindow:
            return "window";
        case OpeningType::kOpening:
            return "opening";
    }
    return "opening";
}

OpeningType opening_type_from_name(const std::string& name) {
    if (name == "door") return OpeningType::kDoor;
    if (name == "window") return OpeningType::kWindow;
    return OpeningType::kOpening;
}

void finish_room_geometry(Room& room) {
    if (polygon_area(room.polygon) < 0) std::reverse(room.polygon.begin(), room.polygon.end());
    room.area_m2 = polygon_area(room.polygon);
    room.perimeter_m = polygon_perimeter(room.polygon);
    std::tie(room.width_m, room.length_m) = min_area_rect_size(room.polygon);
}

Mat3 nearest_axes(const Mat3& rotation) {
    Mat3 axes = Mat3::Zero();
    bool used[3] = {false, false, false};
    for (int row = 0; row < 3; ++row) {
        int col = 0;
        rotation.row(row).cwiseAbs().maxCoeff(&col);
        // cos 45 degrees: beyond it the row is as close to another axis as to this one.
        if (used[col] || std::abs(rotation(row, col)) <= std::sqrt(0.5)) return rotation;
        used[col] = true;
        axes(row, col) = rotation(row, col) > 0 ? 1.0 : -1.0;
    }
    return axes;
}

Eigen::Vector3d site_offset_m(const Frame& frame) {
    if (frame.origin_in_input.isZero()) return Eigen::Vector3d::Zero();
    return nearest_axes(frame.rotation) * (frame.scale_to_m * frame.origin_in_input) +
           Eigen::Vector3d::Zero();  // no -0
}

namespace {
json point(const Vec2& p) { return json::array({p.x(), p.y()}); }
json vec3(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

json matrix(const Mat3& m) {
    json rows = json::array();
    for (int r = 0; r < 3; ++r) rows.push_back({m(r, 0), m(r, 1), m(r, 2)});
    return rows;
}

[[noreturn]] void missing(const std::string& source, const std::string& where,
                          const std::string& what) {
    throw FormatError("model", source, where, what);
}

std::string key_path(const std::string& where, const char* key) {
    return where.empty() ? std::string(key) : where + "." + key;
}

const json& field(const json& j, const char* key, const std::string& source,
                  const std::string& where) {
    if (!j.is_object()) missing(source, where, "expected an object");
    if (!j.contains(key)) missing(source, where, std::string("missing field \"") + key + "\"");
    return j.at(key);
}

double number(const json& j, const char* key, const std::string& source, const std::string& where) {
    const json& v = field(j, key, source, where);
    if (!v.is_number()) missing(source, key_path(where, key), "expected a number");
    return v.get<double>();
}

// An optional number: `fallback` when absent or null.
double number_or(const json& j, const char* key, double fallback, const std::string& source,
                 const std::string& where) {
    if (!j.contains(key) || j.at(key).is_null()) return fallback;
    return number(j, key, source, where);
}

// An optional array: empty when absent or null.
const json& array_or_empty(const json& j, const char* key, const std::string& source,
                           const std::string& where) {
    static const json empty = json::array();
    if (!j.contains(key) || j.at(key).is_null()) return empty;
    const json& v = j.at(key);
    if (!v.is_array()) missing(source, key_path(where, key), "expected an array");
    return v;
}

Vec2 read_point(const json& v, const std::string& source, const std::string& where) {
    if (!v.is_array() || v.size() < 2 || !v[0].is_number() || !v[1].is_number()) {
        missing(source, where, "expected a point [x, y]");
    }
    return {v[0].get<double>(), v[1].get<double>()};
}

Eigen::Vector3d read_vec3(const json& v, const std::string& source, const std::string& where) {
    if (!v.is_array() || v.size() != 3) missing(source, where, "expected [x, y, z]");
    Eigen::Vector3d out;
    for (int i = 0; i < 3; ++i) {
        if (!v[i].is_number()) missing(source, where, "expected [x, y, z] numbers");
        out[i] = v[i].get<double>();
    }
    return out;
}

std::string text(const json& j, const char* key, const std::string& fallback = "") {
    return j.contains(key) && j.at(key).is_string() ? j.at(key).get<std::string>() : fallback;
}

Frame read_frame(const json& f, const std::string& source) {
    Frame frame;
    if (!f.is_object()) missing(source, "frame", "expected an object");
    if (f.contains("rotation")) {
        const json& r = f.at("rotation");
        if (!r.is_array() || r.size() != 3)
            missing(source, "frame.rotation", "expected a 3x3 matrix");
        for (int row = 0; row < 3; ++row) {
            frame.rotation.row(row) =
                read_vec3(r[row], source, "frame.rotation[" + std::to_string(row) + "]");
        }
    }
    frame.scale_to_m = number_or(f, "scale_to_m", 1.0, source, "frame");
    if (!(frame.scale_to_m > 0)) missing(source, "frame.scale_to_m", "expected a positive scale");
    if (f.contains("translation"))
        frame.translation = read_vec3(f.at("translation"), source, "frame.translation");
    if (f.contains("origin_in_input"))
        frame.origin_in_input = read_vec3(f.at("origin_in_input"), source, "frame.origin_in_input");
    return frame;
}

Room read_room(const json& rj, std::size_t ri, const std::string& source, const std::string& rw) {
    Room room;
    if (!rj.is_object()) missing(source, rw, "expected an object");
    room.id = text(rj, "id", "r" + std::to_string(ri));
    room.name = text(rj, "name", room.id);
    const json& poly = field(rj, "polygon", source, rw);
    if (!poly.is_array()) missing(source, rw + ".polygon", "expected an array of points");
    room.polygon.reserve(poly.size());
    for (std::size_t k = 0; k < poly.size(); ++k) {
        room.polygon.push_back(
            read_point(poly[k], source, rw + ".polygon[" + std::to_string(k) + "]"));
    }
    if (room.polygon.size() < 3) missing(source, rw, "a room polygon needs at least 3 points");
    finish_room_geometry(room);
    room.ceiling_height_m = number_or(rj, "ceiling_height_m", 0.0, source, rw);
    room.ceiling_min_m = number_or(rj, "ceiling_min_m", room.ceiling_height_m, source, rw);
    room.ceiling_max_m = number_or(rj, "ceiling_max_m", room.ceiling_height_m, source, rw);
    return room;
}

Wall read_wall(const json& wj, std::size_t wi, const std::string& source, const std::string& ww) {
    Wall wall;
    if (!wj.is_object()) missing(source, ww, "expected an object");
    wall.id = text(wj, "id", "w" + std::to_string(wi));
    wall.start = read_point(field(wj, "start", source, ww), source, ww + ".start");
    wall.end = read_point(field(wj, "end", source, ww), source, ww + ".end");
    if (wj.contains("thickness_m") && !wj.at("thickness_m").is_null())
        wall.thickness_m = number(wj, "thickness_m", source, ww);
    wall.height_m = number_or(wj, "height_m", 0.0, source, ww);
    wall.observed_fraction = number_or(wj, "observed_fraction", 1.0, source, ww);
    return wall;
}

Opening read_opening(const json& oj, std::size_t oi, const std::string& source,
                     const std::string& ow) {
    Opening o;
    if (!oj.is_object()) missing(source, ow, "expected an object");
    o.id = text(oj, "id", "o" + std::to_string(oi));
    o.type = opening_type_from_name(text(oj, "type", "opening"));
    o.wall = text(oj, "wall");
    o.center = read_point(field(oj, "center", source, ow), source, ow + ".center");
    o.width_m = number(oj, "width_m", source, ow);
    o.bottom_m = number_or(oj, "bottom_m", 0.0, source, ow);
    o.top_m = number_or(oj, "top_m", 0.0, source, ow);
    return o;
}

Level read_level(const json& lj, std::size_t li, const std::string& source) {
    const std::string where = "levels[" + std::to_string(li) + "]";
    if (!lj.is_object()) missing(source, where, "expected an object");
    Level level;
    level.name = text(lj, "name", "Level " + std::to_string(li));
    level.floor_z = number_or(lj, "floor_z", 0.0, source, where);
    level.ceiling_z = number_or(lj, "ceiling_z", 0.0, source, where);
    level.drawing_rotation_deg = number_or(lj, "drawing_rotation_deg", 0.0, source, where);
    const json& rooms = array_or_empty(lj, "rooms", source, where);
    for (std::size_t i = 0; i < rooms.size(); ++i) {
        level.rooms.push_back(
            read_room(rooms[i], i, source, where + ".rooms[" + std::to_string(i) + "]"));
    }
    const json& walls = array_or_empty(lj, "walls", source, where);
    for (std::size_t i = 0; i < walls.size(); ++i) {
        level.walls.push_back(
            read_wall(walls[i], i, source, where + ".walls[" + std::to_string(i) + "]"));
    }
    const json& openings = array_or_empty(lj, "openings", source, where);
    for (std::size_t i = 0; i < openings.size(); ++i) {
        level.openings.push_back(
            read_opening(openings[i], i, source, where + ".openings[" + std::to_string(i) + "]"));
    }
    return level;
}
}  // namespace

json to_json(const FloorPlan& plan) {
    json levels = json::array();
    for (const auto& level : plan.levels) {
        json rooms = json::array();
        for (const auto& r : level.rooms) {
            json poly = json::array();
            for (const auto& p : r.polygon) poly.push_back(point(p));
            rooms.push_back({{"id", r.id},
                             {"name", r.name},
                             {"polygon", poly},
                             {"area_m2", r.area_m2},
                             {"perimeter_m", r.perimeter_m},
                             {"width_m", r.width_m},
                             {"length_m", r.length_m},
                             {"ceiling_height_m", r.ceiling_height_m},
                             {"ceiling_min_m", r.ceiling_min_m},
                             {"ceiling_max_m", r.ceiling_max_m}});
        }
        json walls = json::array();
        for (const auto& w : level.walls) {
            walls.push_back({{"id", w.id},
                             {"start", point(w.start)},
                             {"end", point(w.end)},
                             {"length_m", w.length_m()},
                             {"thickness_m", w.thickness_m ? json(*w.thickness_m) : json(nullptr)},
                             {"height_m", w.height_m},
                             {"observed_fraction", w.observed_fraction}});
        }
        json openings = json::array();
        for (const auto& o : level.openings) {
            openings.push_back({{"id", o.id},
                                {"type", opening_type_name(o.type)},
                                {"wall", o.wall},
                                {"center", point(o.center)},
                                {"width_m", o.width_m},
                                {"bottom_m", o.bottom_m},
                                {"top_m", o.top_m}});
        }
        levels.push_back({{"name", level.name},
                          {"floor_z", level.floor_z},
                          {"ceiling_z", level.ceiling_z},
                          {"drawing_rotation_deg", level.drawing_rotation_deg},
                          {"rooms", rooms},
                          {"walls", walls},
                          {"openings", openings}});
    }
    json seconds = json::object();
    for (const auto& [name, s] : plan.seconds) seconds[name] = s;
    json out = {
        {"schema", plan.schema},
        {"units", "m"},
        {"input", plan.input},
        {"frame",
         {{"rotation", matrix(plan.frame.rotation)},
          {"scale_to_m", plan.frame.scale_to_m},
          {"translation", vec3(plan.frame.translation)},
          {"origin_in_input", vec3(plan.frame.origin_in_input)},
          {"site_offset_m", vec3(site_offset_m(plan.frame))}}},
        {"levels", levels},
        {"stats",
         {{"points_in", plan.points_in}, {"points_used", plan.points_used}, {"seconds", seconds}}}};
    for (const auto& [key, value] : plan.extra.items()) out[key] = value;
    return out;
}

FloorPlan plan_from_json(const json& j, const std::string& source) {
    FloorPlan plan;
    if (!j.is_object()) missing(source, "", "expected a JSON object");
    plan.schema = text(j, "schema", "floorscan.plan/1");
    if (j.contains("input")) plan.input = j.at("input");
    if (j.contains("frame")) plan.frame = read_frame(j.at("frame"), source);
    const json& levels = field(j, "levels", source, "");
    if (!levels.is_array()) missing(source, "levels", "expected an array");
    for (std::size_t li = 0; li < levels.size(); ++li)
        plan.levels.push_back(read_level(levels[li], li, source));
    if (j.contains("stats") && j.at("stats").is_object()) {
        const json& s = j.at("stats");
        auto count = [&](const char* key) {
            return s.contains(key) && s.at(key).is_number_unsigned()
                       ? s.at(key).get<std::uint64_t>()
                       : std::uint64_t{0};
        };
        plan.points_in = count("points_in");
        plan.points_used = count("points_used");
        if (s.contains("seconds") && s.at("seconds").is_object()) {
            for (const auto& [k, v] : s.at("seconds").items()) {
                if (v.is_number()) plan.seconds.emplace_back(k, v.get<double>());
            }
        }
    }
    static constexpr const char* kKnown[] = {"schema", "units",  "input",
                                             "frame",  "levels", "stats"};
    for (const auto& [key, value] : j.items()) {
        if (std::find(std::begin(kKnown), std::end(kKnown), key) == std::end(kKnown))
            plan.extra[key] = value;
    }
    return plan;
}

FloorPlan load_plan(const std::string& path) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec))
        throw InputError("model", path, "", "is a folder, expected a JSON file");
    // A plan of a building is a few MB; parsing JSON takes about ten times its size in memory.
    constexpr std::uintmax_t kMaxBytes = 256u << 20;
    const std::uintmax_t bytes = std::filesystem::file_size(path, ec);
    if (!ec && bytes > kMaxBytes) {
        throw InputError("model", path, "",
                         std::to_string(bytes >> 20) + " MB: larger than any plan (limit " +
                             std::to_string(kMaxBytes >> 20) + " MB)");
    }
    std::ifstream in(path);
    if (!in) throw InputError("model", path, "", "cannot open file");
    json j;
    try {
        j = json::parse(in);
    } catch (const json::parse_error& e) {
        throw FormatError("model", path, at_byte(e.byte), "invalid JSON");
    } catch (const json::exception& e) {
        // A number beyond double (1e400) and the like: the library's message without its tag.
        std::string what = e.what();
        const auto tag = what.find("] ");
        if (what.rfind("[json.exception.", 0) == 0 && tag != std::string::npos)
            what = what.substr(tag + 2);
        throw FormatError("model", path, "", "invalid JSON: " + what);
    }
    if (in.bad()) throw InputError("model", path, "", "cannot read file");
    try {
        return plan_from_json(j, path);
    } catch (const json::exception& e) {
        throw FormatError("model", path, "", std::string("unexpected JSON content: ") + e.what());
    }
}

void save_plan(const FloorPlan& plan, const std::string& path) {
    write_file_atomic(path, to_json(plan).dump(2) + "\n");
}

}  // namespace floorscan::model
