#include "floorscan/sim/layout.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "floorscan/core/error.h"
#include "floorscan/core/geometry.h"
#include "floorscan/sim/layout_reader.h"
#include "floorscan/sim/roomplan.h"

namespace floorscan::sim {

using nlohmann::json;

const char* opening_kind_name(OpeningKind kind) {
    switch (kind) {
        case OpeningKind::kDoor:
            return "door";
        case OpeningKind::kWindow:
            return "window";
        case OpeningKind::kOpening:
            return "opening";
    }
    return "opening";
}

const char* furniture_kind_name(FurnitureKind kind) {
    switch (kind) {
        case FurnitureKind::kBox:
            return "box";
        case FurnitureKind::kTable:
            return "table";
        case FurnitureKind::kShelf:
            return "shelf";
        case FurnitureKind::kCupboard:
            return "cupboard";
        case FurnitureKind::kSofa:
            return "sofa";
        case FurnitureKind::kBed:
            return "bed";
    }
    return "box";
}

using layout_json::index_path;
using layout_json::Reader;

namespace {

// m^2: a cross product this small counts as collinear when checking that an outline is simple.
constexpr double kCrossingTolerance = 1e-12;

constexpr double kPi = 3.14159265358979323846;

std::string metres(double v) {
    std::ostringstream out;
    out << v << " m";
    return out.str();
}

FurnitureKind furniture_kind(const Reader& r) {
    std::string t = r.text("type", "box");
    static constexpr std::pair<const char*, FurnitureKind> kKinds[] = {
        {"box", FurnitureKind::kBox},     {"table", FurnitureKind::kTable},
        {"shelf", FurnitureKind::kShelf}, {"cupboard", FurnitureKind::kCupboard},
        {"sofa", FurnitureKind::kSofa},   {"bed", FurnitureKind::kBed}};
    for (const auto& [name, kind] : kKinds) {
        if (t == name) return kind;
    }
    r.fail("unknown furniture type \"" + t + "\" (known: box, table, shelf, cupboard, sofa, bed)",
           "type");
}

Eigen::Vector3d default_size(FurnitureKind kind) {
    switch (kind) {
        case FurnitureKind::kBox:
            return {0.6, 0.6, 0.6};
        case FurnitureKind::kTable:
            return {1.4, 0.8, 0.75};
        case FurnitureKind::kShelf:
            return {1.0, 0.35, 1.9};
        case FurnitureKind::kCupboard:
            return {1.2, 0.6, 2.0};
        case FurnitureKind::kSofa:
            return {2.0, 0.9, 0.85};
        case FurnitureKind::kBed:
            return {1.6, 2.0, 0.55};
    }
    return {1, 1, 1};
}

double side_value(const Reader& r, const char* key) {
    std::string s = r.text(key, "left");
    if (s == "left") return 1;
    if (s == "right") return -1;
    r.fail("expected \"left\" or \"right\"", key);
}

LayoutWall read_wall(const Reader& w, std::size_t i) {
    w.only({"id", "start", "end", "thickness", "height"});
    LayoutWall wall;
    wall.id = w.text("id", "w" + std::to_string(i));
    wall.start = w.point("start");
    wall.end = w.point("end");
    wall.thickness = w.positive("thickness", 0.12);
    if (w.has("height")) wall.height = w.positive("height", 2.5);
    return wall;
}

LayoutRoom read_room(const Reader& rr, const std::string& source, std::size_t i) {
    rr.only({"id", "name", "outline", "polygon", "ceiling", "scanned"});
    LayoutRoom room;
    room.id = rr.text("id", "r" + std::to_string(i));
    room.name = rr.text("name", "Room " + std::to_string(i + 1));
    if (rr.has("outline") == rr.has("polygon"))
        rr.fail("give exactly one of \"outline\" and \"polygon\"");
    if (rr.has("outline")) room.outline = rr.points("outline");
    if (rr.has("polygon")) room.polygon = rr.points("polygon");
    if (rr.has("ceiling"))
        room.ceiling =
            layout_json::read_ceiling(Reader(rr.at("ceiling"), source, rr.sub("ceiling")));
    room.scanned = rr.flag("scanned", true);
    return room;
}

OpeningKind opening_kind(const Reader& o) {
    std::string type = o.text("type", "door");
    if (type == "door") return OpeningKind::kDoor;
    if (type == "window") return OpeningKind::kWindow;
    if (type == "opening") return OpeningKind::kOpening;
    o.fail("unknown opening type \"" + type + "\" (known: door, window, opening)", "type");
}

LayoutOpening read_opening(const Reader& o, std::size_t i) {
    o.only({"id", "type", "wall", "at", "width", "bottom", "top", "open", "leaf_side"});
    LayoutOpening op;
    op.kind = opening_kind(o);
    const bool window = op.kind == OpeningKind::kWindow;
    op.id = o.text("id", (window ? "win" : "d") + std::to_string(i));
    if (!o.has("wall")) o.fail("missing field \"wall\"");
    op.wall = o.text("wall", "");
    op.at = o.number("at");
    op.width = o.positive("width", window ? 1.2 : 0.9);
    op.bottom = o.number("bottom", window ? 0.9 : 0.0);
    op.top = o.positive("top", window ? 2.1 : 2.05);
    op.open = o.flag("open", true);
    op.leaf_side = side_value(o, "leaf_side");
    if (op.bottom < 0) o.fail("must not be negative", "bottom");
    if (op.top <= op.bottom) o.fail("\"top\" must be above \"bottom\"", "top");
    return op;
}

LayoutFurniture read_furniture(const Reader& f) {
    f.only(
        {"type", "size", "center", "rotation_deg", "wall", "at", "side", "shelves", "elevation"});
    LayoutFurniture item;
    item.kind = furniture_kind(f);
    item.size = default_size(item.kind);
    if (f.has("size")) {
        const json& s = f.at("size");
        if (!s.is_array() || s.size() != 3) f.fail("expected [width, depth, height]", "size");
        for (int k = 0; k < 3; ++k) {
            if (!s[k].is_number() || !(s[k].get<double>() > 0))
                f.fail("sizes must be positive numbers", "size");
            item.size[k] = s[k].get<double>();
        }
    }
    item.rotation_deg = f.number("rotation_deg", 0);
    if (f.has("wall")) {
        item.wall = f.text("wall", "");
        item.at = f.number("at");
        item.side = side_value(f, "side");
        if (f.has("center")) f.fail("give either \"center\" or \"wall\", not both");
    } else {
        item.center = f.point("center");
    }
    item.shelves = static_cast<int>(f.number("shelves", 4));
    if (item.shelves < 0 || item.shelves > 20) f.fail("expected 0 to 20", "shelves");
    item.elevation = f.number("elevation", 0);
    if (item.elevation < 0) f.fail("must not be negative", "elevation");
    return item;
}

// Reads every element of the level's array `key` with `read(reader, index)`.
template <typename T, typename Read>
void read_all(const Reader& r, const std::string& source, const std::string& where, const char* key,
              std::vector<T>& into, Read read) {
    const json& items = r.array(key);
    for (std::size_t i = 0; i < items.size(); ++i) {
        into.push_back(read(Reader(items[i], source, index_path(where, key, i)), i));
    }
}

LayoutLevel read_level(const json& lj, const std::string& source, const std::string& where,
                       std::size_t index, double default_floor) {
    Reader r(lj, source, where);
    r.only({"name", "floor_z", "ceiling_z", "slab_thickness", "walls", "rooms", "openings",
            "furniture", "stairs", "voids"});
    LayoutLevel level;
    level.name = r.text("name", index == 0 ? "Ground floor" : "Level " + std::to_string(index));
    level.floor_z = r.number("floor_z", default_floor);
    level.ceiling_z = r.number("ceiling_z", level.floor_z + 2.5);
    level.slab_thickness = r.positive("slab_thickness", 0.25);
    if (level.ceiling_z <= level.floor_z + 0.5)
        r.fail("ceiling_z must be at least 0.5 m above floor_z", "ceiling_z");
    read_all(r, source, where, "walls", level.walls, read_wall);
    read_all(r, source, where, "rooms", level.rooms,
             [&](const Reader& rr, std::size_t i) { return read_room(rr, source, i); });
    read_all(r, source, where, "openings", level.openings, read_opening);
    read_all(r, source, where, "furniture", level.furniture,
             [](const Reader& f, std::size_t) { return read_furniture(f); });
    layout_json::read_level_extras(r, level);
    return level;
}

void check_simple_polygon(const std::vector<Vec2>& poly, const std::string& source,
                          const std::string& where) {
    std::size_t n = poly.size();
    if (n < 3) throw FormatError("sim", source, where, "a room needs at least 3 corners");
    if (std::abs(geometry::polygon_area(poly)) < 0.05)
        throw FormatError("sim", source, where, "the room has (almost) no area");
    for (std::size_t i = 0; i < n; ++i) {
        if ((poly[(i + 1) % n] - poly[i]).norm() < 1e-6) {
            throw FormatError("sim", source, where + "[" + std::to_string(i) + "]",
                              "repeated corner");
        }
        for (std::size_t k = i + 2; k < n; ++k) {
            if (i == 0 && k == n - 1) continue;
            if (geometry::segments_cross(poly[i], poly[(i + 1) % n], poly[k], poly[(k + 1) % n],
                                         kCrossingTolerance)) {
                throw FormatError("sim", source, where, "the outline crosses itself");
            }
        }
    }
}

// Above the level's floor: the flat ceiling or the highest room ceiling (a default wall's height).
double highest_ceiling(const LayoutLevel& level) {
    double h = level.ceiling_z - level.floor_z;
    for (const auto& room : level.rooms) {
        if (room.ceiling) h = std::max(h, room.ceiling->top());
    }
    return h;
}

}  // namespace

namespace {

using WallIndex = std::map<std::string, std::size_t>;

WallIndex validate_walls(const LayoutLevel& level, const std::string& source,
                         const std::string& where) {
    WallIndex wall_index;
    for (std::size_t i = 0; i < level.walls.size(); ++i) {
        const LayoutWall& w = level.walls[i];
        std::string ww = index_path(where, "walls", i);
        if (!wall_index.emplace(w.id, i).second)
            throw FormatError("sim", source, ww + ".id", "duplicate wall id \"" + w.id + "\"");
        if ((w.end - w.start).norm() < 2 * w.thickness) {
            throw FormatError("sim", source, ww,
                              "a wall must be at least twice as long as it is thick");
        }
        if (w.thickness > 1.0)
            throw FormatError("sim", source, ww + ".thickness", "thicker than 1 m");
    }
    return wall_index;
}

void validate_rooms(const LayoutLevel& level, const std::string& source, const std::string& where) {
    std::set<std::string> ids;
    for (std::size_t i = 0; i < level.rooms.size(); ++i) {
        const LayoutRoom& room = level.rooms[i];
        std::string rw = index_path(where, "rooms", i);
        if (!ids.insert(room.id).second)
            throw FormatError("sim", source, rw + ".id", "duplicate room id \"" + room.id + "\"");
        const auto& poly = room.outline.empty() ? room.polygon : room.outline;
        std::string key = room.outline.empty() ? ".polygon" : ".outline";
        check_simple_polygon(poly, source, rw + key);
        for (std::size_t k = 0; !room.outline.empty() && k < poly.size(); ++k) {
            const Vec2& a = poly[k];
            const Vec2& b = poly[(k + 1) % poly.size()];
            bool on_wall =
                std::any_of(level.walls.begin(), level.walls.end(), [&](const LayoutWall& w) {
                    return geometry::point_on_segment(a, w.start, w.end, 1e-6) &&
                           geometry::point_on_segment(b, w.start, w.end, 1e-6);
                });
            if (!on_wall) {
                throw FormatError("sim", source, rw + ".outline[" + std::to_string(k) + "]",
                                  "the outline edge from this corner does not lie on a "
                                  "wall's centre line");
            }
        }
        // A double-height room reaches the ceiling of the storey above.
        if (room.ceiling && level.floor_z + room.ceiling->high > level.ceiling_z + 6.0) {
            throw FormatError("sim", source, rw + ".ceiling",
                              "more than 6 m above the level's ceiling_z");
        }
    }
}

void validate_openings(const LayoutLevel& level, const WallIndex& wall_index,
                       const std::string& source, const std::string& where) {
    std::map<std::string, std::vector<std::pair<double, double>>> spans;
    for (std::size_t i = 0; i < level.openings.size(); ++i) {
        const LayoutOpening& o = level.openings[i];
        std::string ow = index_path(where, "openings", i);
        auto it = wall_index.find(o.wall);
        if (it == wall_index.end())
            throw FormatError("sim", source, ow + ".wall",
                              "no wall \"" + o.wall + "\" on this level");
        const LayoutWall& w = level.walls[it->second];
        double len = (w.end - w.start).norm();
        double margin = w.thickness;
        if (o.at - o.width / 2 < margin || o.at + o.width / 2 > len - margin) {
            throw FormatError("sim", source, ow + ".at",
                              "the opening must stay at least one wall thickness from the "
                              "wall's ends (wall length " +
                                  metres(len) + ")");
        }
        if (w.height && o.top >= *w.height)
            throw FormatError("sim", source, ow + ".top", "at or above the wall's height");
        if (!w.height && o.top >= highest_ceiling(level))
            throw FormatError("sim", source, ow + ".top", "at or above the ceiling");
        for (const auto& [a, b] : spans[o.wall]) {
            if (o.at - o.width / 2 < b + 0.05 && o.at + o.width / 2 > a - 0.05) {
                throw FormatError(
                    "sim", source, ow,
                    "overlaps another opening in wall \"" + o.wall + "\" (keep 5 cm between)");
            }
        }
        spans[o.wall].emplace_back(o.at - o.width / 2, o.at + o.width / 2);
    }
}

}  // namespace

void validate_layout(const Layout& layout, const std::string& source) {
    if (layout.levels.empty())
        throw FormatError("sim", source, "levels", "a layout needs at least one level");
    for (std::size_t li = 0; li < layout.levels.size(); ++li) {
        const LayoutLevel& level = layout.levels[li];
        std::string where = "levels[" + std::to_string(li) + "]";
        if (li > 0 &&
            level.floor_z < layout.levels[li - 1].ceiling_z + level.slab_thickness - 1e-9) {
            throw FormatError(
                "sim", source, where + ".floor_z",
                "must be at least slab_thickness above the previous level's ceiling_z");
        }
        if (level.walls.empty())
            throw FormatError("sim", source, where + ".walls", "a level needs walls");
        if (level.rooms.empty())
            throw FormatError("sim", source, where + ".rooms", "a level needs rooms");
        WallIndex wall_index = validate_walls(level, source, where);
        validate_rooms(level, source, where);
        validate_openings(level, wall_index, source, where);
        for (std::size_t i = 0; i < level.furniture.size(); ++i) {
            const LayoutFurniture& f = level.furniture[i];
            if (!f.wall.empty() && !wall_index.count(f.wall)) {
                throw FormatError("sim", source, index_path(where, "furniture", i) + ".wall",
                                  "no wall \"" + f.wall + "\" on this level");
            }
        }
        layout_json::validate_level_extras(layout, li, source);
    }
}

Layout parse_layout(const json& j, const std::string& source) {
    Reader r(j, source, "");
    r.only({"schema", "name", "levels", "capture"});
    std::string schema = r.text("schema", "floorscan.layout/1");
    if (schema != "floorscan.layout/1")
        r.fail("unsupported schema \"" + schema + "\" (expected floorscan.layout/1)", "schema");
    Layout layout;
    layout.name = r.text("name", "layout");
    if (r.has("capture")) {
        Reader c(r.at("capture"), source, "capture");
        c.only({"sensor", "points", "drift", "rotate_deg", "outliers"});
        if (c.has("sensor")) layout.capture.sensor = c.text("sensor", "");
        if (c.has("points"))
            layout.capture.points = static_cast<std::size_t>(c.positive("points", 1));
        if (c.has("drift")) layout.capture.drift = c.number("drift");
        if (c.has("rotate_deg")) layout.capture.rotate_deg = c.number("rotate_deg");
        if (c.has("outliers")) layout.capture.outliers = c.number("outliers");
    }
    const json& levels = r.at("levels");
    if (!levels.is_array()) r.fail("expected an array", "levels");
    double next_floor = 0;
    for (std::size_t i = 0; i < levels.size(); ++i) {
        layout.levels.push_back(
            read_level(levels[i], source, index_path("", "levels", i), i, next_floor));
        next_floor = layout.levels.back().ceiling_z + 0.3;
    }
    validate_layout(layout, source);
    return layout;
}

Layout load_layout(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw InputError("sim", path, "", "cannot open layout file");
    json j;
    try {
        j = json::parse(in);
    } catch (const json::parse_error& e) {
        throw FormatError("sim", path, at_byte(e.byte), "invalid JSON");
    }
    if (is_roomplan(j)) return roomplan_layout(j, path);  // an Apple RoomPlan capture
    return parse_layout(j, path);
}

namespace {
json pt(const Vec2& p) { return json::array({p.x(), p.y()}); }
json pts(const std::vector<Vec2>& v) {
    json a = json::array();
    for (const auto& p : v) a.push_back(pt(p));
    return a;
}
}  // namespace

json to_json(const Layout& layout) {
    json levels = json::array();
    for (const auto& level : layout.levels) {
        json walls = json::array(), rooms = json::array(), openings = json::array(),
             furniture = json::array();
        for (const auto& w : level.walls) {
            json jw = {{"id", w.id},
                       {"start", pt(w.start)},
                       {"end", pt(w.end)},
                       {"thickness", w.thickness}};
            if (w.height) jw["height"] = *w.height;
            walls.push_back(jw);
        }
        for (const auto& r : level.rooms) {
            json jr = {{"id", r.id}, {"name", r.name}};
            if (!r.outline.empty()) jr["outline"] = pts(r.outline);
            if (!r.polygon.empty()) jr["polygon"] = pts(r.polygon);
            if (r.ceiling) jr["ceiling"] = layout_json::ceiling_json(*r.ceiling);
            if (!r.scanned) jr["scanned"] = false;
            rooms.push_back(jr);
        }
        for (const auto& o : level.openings) {
            json jo = {{"id", o.id},       {"type", opening_kind_name(o.kind)},
                       {"wall", o.wall},   {"at", o.at},
                       {"width", o.width}, {"bottom", o.bottom},
                       {"top", o.top}};
            if (o.kind == OpeningKind::kDoor) {
                jo["open"] = o.open;
                jo["leaf_side"] = o.leaf_side > 0 ? "left" : "right";
            }
            openings.push_back(jo);
        }
        for (const auto& f : level.furniture) {
            json jf = {{"type", furniture_kind_name(f.kind)},
                       {"size", {f.size.x(), f.size.y(), f.size.z()}}};
            if (f.wall.empty()) {
                jf["center"] = pt(f.center);
                jf["rotation_deg"] = f.rotation_deg;
            } else {
                jf["wall"] = f.wall;
                jf["at"] = f.at;
                jf["side"] = f.side > 0 ? "left" : "right";
            }
            if (f.kind == FurnitureKind::kShelf) jf["shelves"] = f.shelves;
            if (f.elevation > 0) jf["elevation"] = f.elevation;
            furniture.push_back(jf);
        }
        json jl = {{"name", level.name},
                   {"floor_z", level.floor_z},
                   {"ceiling_z", level.ceiling_z},
                   {"slab_thickness", level.slab_thickness},
                   {"walls", walls},
                   {"rooms", rooms},
                   {"openings", openings},
                   {"furniture", furniture}};
        layout_json::level_extras_json(level, jl);
        levels.push_back(jl);
    }
    json out = {{"schema", "floorscan.layout/1"}, {"name", layout.name}, {"levels", levels}};
    json capture = json::object();
    if (layout.capture.sensor) capture["sensor"] = *layout.capture.sensor;
    if (layout.capture.points) capture["points"] = *layout.capture.points;
    if (layout.capture.drift) capture["drift"] = *layout.capture.drift;
    if (layout.capture.rotate_deg) capture["rotate_deg"] = *layout.capture.rotate_deg;
    if (layout.capture.outliers) capture["outliers"] = *layout.capture.outliers;
    if (!capture.empty()) out["capture"] = capture;
    return out;
}

void transform_layout(Layout& layout, double rotate_deg, const Vec2& shift) {
    double a = rotate_deg * kPi / 180.0;
    Eigen::Matrix2d r;
    r << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
    auto tf = [&](Vec2& p) { p = r * p + shift; };
    for (auto& level : layout.levels) {
        for (auto& w : level.walls) {
            tf(w.start);
            tf(w.end);
        }
        for (auto& room : level.rooms) {
            for (auto& p : room.outline) tf(p);
            for (auto& p : room.polygon) tf(p);
            if (room.ceiling) room.ceiling->rise_direction_deg += rotate_deg;
        }
        for (auto& f : level.furniture) {
            if (f.wall.empty()) {
                tf(f.center);
                f.rotation_deg += rotate_deg;
            }
        }
        for (auto& st : level.stairs) {
            tf(st.start);
            st.direction_deg += rotate_deg;
        }
        for (auto& v : level.voids) {
            for (auto& p : v) tf(p);
        }
    }
}

}  // namespace floorscan::sim
