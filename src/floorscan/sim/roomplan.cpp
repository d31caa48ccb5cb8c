#include "floorscan/sim/roomplan.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>

#include "floorscan/core/error.h"
#include "floorscan/core/geometry.h"
#include "floorscan/core/log.h"
#include "floorscan/sim/scene.h"

namespace floorscan::sim {

namespace {

using nlohmann::json;

constexpr double kPi = 3.14159265358979323846;

// One RoomPlan surface or object: its pose (column-major 4x4: columns are the local x, y, z axes
// and the position) and its dimensions (x = width, y = height, z = depth; 0 for surfaces).
struct Surface {
    std::string id, parent, kind, where;
    bool open = false;  // doors: category.door.isOpen
    Eigen::Matrix4d pose = Eigen::Matrix4d::Identity();
    Eigen::Vector3d size = Eigen::Vector3d::Zero();
    int story = 0;
    std::vector<Eigen::Vector3d> corners;  // polygonCorners, local coordinates

    Eigen::Vector3d position() const { return pose.block<3, 1>(0, 3); }
    Eigen::Vector3d axis(int k) const { return pose.block<3, 1>(0, k); }
    // ARKit (x, y up, z) to the plan: (x, -z), height y.
    static Vec2 plan(const Eigen::Vector3d& p) { return {p.x(), -p.z()}; }
    Vec2 centre() const { return plan(position()); }
    Vec2 along() const { return Vec2(axis(0).x(), -axis(0).z()).normalized(); }
    double bottom() const { return position().y() - 0.5 * size.y() * std::abs(axis(1).y()); }
    double top() const { return position().y() + 0.5 * size.y() * std::abs(axis(1).y()); }
};

[[noreturn]] void fail(const std::string& source, const std::string& where,
                       const std::string& what) {
    throw FormatError("sim", source, where, what);
}

double finite(const json& v, const std::string& source, const std::string& where) {
    if (!v.is_number() || !std::isfinite(v.get<double>()) || std::abs(v.get<double>()) > 1e5)
        fail(source, where, "expected a finite number within 1e5");
    return v.get<double>();
}

Surface read_surface(const json& j, const std::string& source, const std::string& where) {
    if (!j.is_object()) fail(source, where, "expected an object");
    Surface s;
    s.where = where;
    if (j.contains("identifier") && j["identifier"].is_string()) s.id = j["identifier"];
    if (j.contains("parentIdentifier") && j["parentIdentifier"].is_string())
        s.parent = j["parentIdentifier"];
    if (j.contains("story") && j["story"].is_number_integer()) s.story = j["story"];
    if (!j.contains("category") || !j["category"].is_object() || j["category"].empty())
        fail(source, where + ".category", "expected an object naming the category");
    s.kind = j["category"].begin().key();
    const json& c = j["category"].begin().value();
    if (c.is_object() && c.contains("isOpen") && c["isOpen"].is_boolean()) s.open = c["isOpen"];
    const json* t = j.contains("transform") ? &j["transform"] : nullptr;
    if (!t || !t->is_array() || t->size() != 16)
        fail(source, where + ".transform", "expected 16 numbers (a column-major 4x4)");
    for (int k = 0; k < 16; ++k) {
        s.pose(k % 4, k / 4) =
            finite((*t)[k], source, where + ".transform[" + std::to_string(k) + "]");
    }
    const json* d = j.contains("dimensions") ? &j["dimensions"] : nullptr;
    if (!d || !d->is_array() || d->size() != 3)
        fail(source, where + ".dimensions", "expected [width, height, depth]");
    for (int k = 0; k < 3; ++k) {
        s.size[k] = finite((*d)[k], source, where + ".dimensions[" + std::to_string(k) + "]");
        if (s.size[k] < 0) fail(source, where + ".dimensions", "must not be negative");
    }
    if (j.contains("polygonCorners") && j["polygonCorners"].is_array()) {
        for (std::size_t i = 0; i < j["polygonCorners"].size(); ++i) {
            const json& p = j["polygonCorners"][i];
            const std::string w = where + ".polygonCorners[" + std::to_string(i) + "]";
            if (!p.is_array() || p.size() != 3) fail(source, w, "expected [x, y, z]");
            s.corners.emplace_back(finite(p[0], source, w), finite(p[1], source, w),
                                   finite(p[2], source, w));
        }
    }
    if (s.axis(0).norm() < 1e-6 || s.axis(1).norm() < 1e-6)
        fail(source, where + ".transform", "the pose has no axes");
    if (j.contains("curve") && !j["curve"].is_null()) {
        log::warn(log::str(source, ": ", where,
                           ": a curved wall, taken as straight (its width along its x axis)"));
    }
    return s;
}

std::vector<Surface> read_list(const json& j, const char* key, const std::string& source) {
    std::vector<Surface> out;
    if (!j.contains(key) || j[key].is_null()) return out;
    if (!j[key].is_array()) fail(source, key, "expected an array");
    for (std::size_t i = 0; i < j[key].size(); ++i) {
        out.push_back(
            read_surface(j[key][i], source, std::string(key) + "[" + std::to_string(i) + "]"));
    }
    return out;
}

double median(std::vector<double> v, double fallback) {
    if (v.empty()) return fallback;
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
    return v[v.size() / 2];
}

// "livingRoom" -> "Living room"; RoomPlan's "unidentified" names nothing.
std::string room_label(const std::string& label) {
    if (label.empty() || label == "unidentified") return "";
    std::string out;
    for (char c : label) {
        if (std::isupper(static_cast<unsigned char>(c)) && !out.empty()) {
            out += ' ';
            out += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
        } else {
            out += c;
        }
    }
    out[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(out[0])));
    return out;
}

struct Section {
    std::string name;
    Vec2 centre;
    int story = 0;
};

std::vector<Section> read_sections(const json& j) {
    std::vector<Section> out;
    if (!j.contains("sections") || !j["sections"].is_array()) return out;
    for (const json& s : j["sections"]) {
        if (!s.is_object() || !s.contains("center") || !s["center"].is_array() ||
            s["center"].size() != 3 || !s.contains("label") || !s["label"].is_string())
            continue;
        const json& c = s["center"];
        if (!c[0].is_number() || !c[2].is_number()) continue;
        out.push_back(
            {room_label(s["label"]), Vec2(c[0].get<double>(), -c[2].get<double>()),
             s.contains("story") && s["story"].is_number_integer() ? s["story"].get<int>() : 0});
    }
    return out;
}

// What one story of the capture holds.
struct Story {
    std::vector<Surface> walls, openings, floors, objects;
};

class LevelBuilder {
public:
    LevelBuilder(const Story& story, const std::vector<Section>& sections, int number,
                 const RoomPlanOptions& options, const std::string& source)
        : story_(story), sections_(sections), number_(number), options_(options), source_(source) {}

    LayoutLevel build();

private:
    void walls_and_rooms(LayoutLevel& level);
    std::vector<roomplan::Face> room_faces(const roomplan::WallGraph& graph,
                                           const std::vector<roomplan::Face>& faces,
                                           std::vector<std::string>& names) const;
    void rooms(LayoutLevel& level, const roomplan::WallGraph& graph,
               const std::vector<roomplan::Face>& faces, const std::vector<std::string>& names);
    void openings(LayoutLevel& level);
    bool place(LayoutLevel& level, LayoutOpening o, const Vec2& centre, int source_wall,
               const std::string& where);
    void furniture(LayoutLevel& level);

    const Story& story_;
    const std::vector<Section>& sections_;
    int number_;
    const RoomPlanOptions& options_;
    const std::string& source_;
    double floor_y_ = 0;
    std::vector<double> wall_top_;  // per RoomPlan wall: its top above the floor
    std::vector<int> edge_source_;  // per layout wall: the RoomPlan wall, -1 for a gap
    std::map<std::string, int> wall_of_id_;
};

LayoutLevel LevelBuilder::build() {
    LayoutLevel level;
    level.name = number_ == 0 ? "Ground floor" : "Level " + std::to_string(number_ + 1);
    std::vector<double> floors, bottoms, heights;
    for (const auto& f : story_.floors) floors.push_back(f.position().y());
    for (const auto& w : story_.walls) bottoms.push_back(w.bottom());
    floor_y_ = median(floors, median(bottoms, 0.0));
    for (const auto& w : story_.walls) {
        wall_top_.push_back(w.top() - floor_y_);
        heights.push_back(w.top() - floor_y_);
    }
    level.floor_z = floor_y_;
    level.ceiling_z = floor_y_ + std::max(0.6, median(heights, 2.5));
    walls_and_rooms(level);
    openings(level);
    if (options_.furniture) furniture(level);
    return level;
}

void LevelBuilder::walls_and_rooms(LayoutLevel& level) {
    std::vector<roomplan::Segment> segments;
    for (std::size_t i = 0; i < story_.walls.size(); ++i) {
        const Surface& w = story_.walls[i];
        const Vec2 half = 0.5 * w.size.x() * w.along();
        segments.push_back({w.centre() - half, w.centre() + half});
        if (!w.id.empty()) wall_of_id_[w.id] = static_cast<int>(i);
    }
    roomplan::WallGraph graph(segments, options_.graph);
    std::vector<int> gaps = graph.close_gaps();
    std::vector<std::string> names;
    const std::vector<roomplan::Face> faces = room_faces(graph, graph.faces(), names);
    // A closed gap that bounds no room closes nothing worth a wall.
    std::vector<int> useless;
    for (int e : gaps) {
        const auto& edge = graph.edges()[static_cast<std::size_t>(e)];
        bool bounds = false;
        for (const auto& f : faces) {
            for (std::size_t i = 0; i < f.nodes.size() && !bounds; ++i) {
                const int a = f.nodes[i], b = f.nodes[(i + 1) % f.nodes.size()];
                bounds = (a == edge.a && b == edge.b) || (a == edge.b && b == edge.a);
            }
        }
        if (!bounds) useless.push_back(e);
    }
    graph.remove_edges(useless);
    graph.offset_exterior(faces, options_.wall_thickness_m);
    const auto& nodes = graph.nodes();
    int gap_count = 0;
    for (const auto& e : graph.edges()) {
        LayoutWall w;
        const Vec2& a = nodes[e.a];
        const Vec2& b = nodes[e.b];
        w.start = a;
        w.end = b;
        w.id = e.source >= 0 ? "w" + std::to_string(level.walls.size() + 1)
                             : "gap" + std::to_string(++gap_count);
        // A wall at least twice as long as it is thick (layout rule); short ones are thinner.
        w.thickness = std::min(options_.wall_thickness_m, (b - a).norm() / 2.05);
        double top = e.source >= 0 ? wall_top_[static_cast<std::size_t>(e.source)] : 0.0;
        if (e.source < 0) {  // a closed gap: as high as the walls it joins
            for (const auto& other : graph.edges()) {
                if (other.source >= 0 &&
                    (other.a == e.a || other.b == e.a || other.a == e.b || other.b == e.b))
                    top = std::max(top, wall_top_[static_cast<std::size_t>(other.source)]);
            }
        }
        w.height = std::max(0.6, top > 0 ? top : level.ceiling_z - level.floor_z);
        level.walls.push_back(w);
        edge_source_.push_back(e.source);
    }
    if (gap_count > 0) {
        log::info(log::str(source_, ": level ", number_ + 1, ": ", gap_count,
                           " gaps between walls closed by openings"));
    }
    rooms(level, graph, faces, names);
}

// The faces that are rooms, with their names. Where the capture has sections (RoomPlan's own
// rooms), the faces holding one, named by it (a section whose centre lies in no face goes to the
// nearest face within 1 m, as an L-shaped room's centre may lie outside it); faces without a
// section (closets, shafts) are no rooms. Without sections every face is a room.
std::vector<roomplan::Face> LevelBuilder::room_faces(const roomplan::WallGraph& graph,
                                                     const std::vector<roomplan::Face>& faces,
                                                     std::vector<std::string>& names) const {
    std::vector<std::vector<Vec2>> polygons;
    for (const auto& f : faces) {
        polygons.emplace_back();
        for (int n : f.nodes) polygons.back().push_back(graph.nodes()[n]);
    }
    std::vector<std::string> label(faces.size());
    std::vector<bool> named(faces.size(), false);
    bool any_section = false;
    for (const auto& s : sections_) {
        if (s.story != number_) continue;
        any_section = true;
        std::size_t best = faces.size();
        double best_distance = 1.0;
        for (std::size_t i = 0; i < faces.size() && best_distance > 0; ++i) {
            double d = geometry::point_in_polygon(s.centre, polygons[i]) ? 0.0 : 1e300;
            for (std::size_t k = 0; d > 0 && k < polygons[i].size(); ++k) {
                const Vec2& a = polygons[i][k];
                const Vec2& b = polygons[i][(k + 1) % polygons[i].size()];
                d = std::min(d, model::distance_to_segment(s.centre, a, b));
            }
            if (d < best_distance) best_distance = d, best = i;
        }
        if (best == faces.size() || named[best]) continue;
        named[best] = true;
        label[best] = s.name;
    }
    std::vector<roomplan::Face> out;
    std::map<std::string, int> used;
    for (std::size_t i = 0; i < faces.size(); ++i) {
        if (any_section && !named[i]) continue;
        const std::string base = label[i].empty() ? "Room" : label[i];
        const int n = ++used[base];
        names.push_back(n > 1 || base == "Room" ? base + " " + std::to_string(n) : base);
        out.push_back(faces[i]);
    }
    return out;
}

// Rooms are the room faces of the wall graph; without one, the floor polygons are the rooms.
void LevelBuilder::rooms(LayoutLevel& level, const roomplan::WallGraph& graph,
                         const std::vector<roomplan::Face>& faces,
                         const std::vector<std::string>& names) {
    for (std::size_t fi = 0; fi < faces.size(); ++fi) {
        const roomplan::Face& f = faces[fi];
        LayoutRoom room;
        for (int n : f.nodes) room.outline.push_back(graph.nodes()[n]);
        room.id = "r" + std::to_string(level.rooms.size() + 1);
        room.name = names[fi];
        // The ceiling: the median top of the walls around it.
        std::vector<double> tops;
        for (std::size_t k = 0; k < level.walls.size(); ++k) {
            const auto& e = graph.edges()[k];
            if (edge_source_[k] < 0) continue;
            const bool on = std::find(f.nodes.begin(), f.nodes.end(), e.a) != f.nodes.end() &&
                            std::find(f.nodes.begin(), f.nodes.end(), e.b) != f.nodes.end();
            if (on) tops.push_back(wall_top_[static_cast<std::size_t>(edge_source_[k])]);
        }
        const double h = median(tops, level.ceiling_z - level.floor_z);
        if (std::abs(h - (level.ceiling_z - level.floor_z)) > 0.01)
            room.ceiling = LayoutCeiling::flat(h);
        level.rooms.push_back(room);
    }
    if (!level.rooms.empty()) return;
    for (const auto& floor : story_.floors) {
        if (floor.corners.size() < 3) continue;
        LayoutRoom room;
        for (const auto& c : floor.corners) {
            const Eigen::Vector4d p = floor.pose * Eigen::Vector4d(c.x(), c.y(), c.z(), 1.0);
            room.polygon.push_back(Surface::plan(p.head<3>()));
        }
        room.id = "r" + std::to_string(level.rooms.size() + 1);
        room.name = "Room " + std::to_string(level.rooms.size() + 1);
        level.rooms.push_back(room);
    }
}

// Doors, windows and openings on the layout wall that carries their RoomPlan parent wall (the
// nearest piece of it when a tee split it), kept a wall thickness from its ends and 5 cm from
// each other, as layouts require; the gaps closed in the wall graph get an opening each.
void LevelBuilder::openings(LayoutLevel& level) {
    int index = 0;
    for (const Surface& s : story_.openings) {
        LayoutOpening o;
        o.kind = s.kind == "door"     ? OpeningKind::kDoor
                 : s.kind == "window" ? OpeningKind::kWindow
                                      : OpeningKind::kOpening;
        o.id = (o.kind == OpeningKind::kWindow ? "win" : "d") + std::to_string(++index);
        o.open = s.open;
        o.width = s.size.x();
        o.bottom = std::max(0.0, s.bottom() - floor_y_);
        if (o.kind != OpeningKind::kWindow && o.bottom < 0.15) o.bottom = 0;
        o.top = s.top() - floor_y_;
        const auto it = wall_of_id_.find(s.parent);
        place(level, o, s.centre(), it == wall_of_id_.end() ? -1 : it->second, s.where);
    }
    for (std::size_t k = 0; k < level.walls.size(); ++k) {
        if (edge_source_[k] >= 0) continue;
        LayoutOpening o;
        o.kind = OpeningKind::kOpening;
        o.id = "o" + level.walls[k].id;
        o.width = (level.walls[k].end - level.walls[k].start).norm();
        o.bottom = 0;
        o.top = *level.walls[k].height;
        place(level, o, 0.5 * (level.walls[k].start + level.walls[k].end), -2, level.walls[k].id);
    }
}

// source_wall: the RoomPlan wall index, -1 for the nearest wall, -2 for a closed gap.
bool LevelBuilder::place(LayoutLevel& level, LayoutOpening o, const Vec2& centre, int source_wall,
                         const std::string& where) {
    std::size_t best = level.walls.size();
    double best_distance = source_wall == -1 ? 0.5 : 1e300;
    for (std::size_t k = 0; k < level.walls.size(); ++k) {
        if (source_wall >= 0 && edge_source_[k] != source_wall) continue;
        if (source_wall == -2 && level.walls[k].id != where) continue;
        const LayoutWall& w = level.walls[k];
        const double d = model::distance_to_segment(centre, w.start, w.end);
        if (d < best_distance) best_distance = d, best = k;
    }
    if (best == level.walls.size()) {
        log::warn(log::str(source_, ": ", where, ": on no wall; left out"));
        return false;
    }
    const LayoutWall& w = level.walls[best];
    const double len = (w.end - w.start).norm(), margin = w.thickness + 0.005;
    const double ceiling = std::min(*w.height, level.ceiling_z - level.floor_z) - 0.02;
    o.wall = w.id;
    o.width = std::min(o.width, len - 2 * margin);
    o.at = std::clamp((centre - w.start).dot((w.end - w.start) / len), margin + o.width / 2,
                      len - margin - o.width / 2);
    o.top = std::min(o.top, ceiling);
    // Keep 5 cm from the openings already in this wall: shrink on the side that overlaps.
    for (const auto& other : level.openings) {
        if (other.wall != o.wall) continue;
        const double a = other.at - other.width / 2 - 0.051, b = other.at + other.width / 2 + 0.051;
        double lo = o.at - o.width / 2, hi = o.at + o.width / 2;
        if (hi <= a || lo >= b) continue;
        if (o.at < other.at)
            hi = std::min(hi, a);
        else
            lo = std::max(lo, b);
        o.at = (lo + hi) / 2;
        o.width = hi - lo;
    }
    if (o.width < 0.2 || o.top - o.bottom < 0.1) {
        log::warn(log::str(source_, ": ", where, ": no room for it on wall ", w.id, "; left out"));
        return false;
    }
    level.openings.push_back(o);
    return true;
}

// RoomPlan's objects standing on the floor, as the layout's furniture types.
void LevelBuilder::furniture(LayoutLevel& level) {
    static const std::map<std::string, FurnitureKind> kinds = {
        {"bed", FurnitureKind::kBed},
        {"sofa", FurnitureKind::kSofa},
        {"table", FurnitureKind::kTable},
        {"storage", FurnitureKind::kCupboard},
        {"refrigerator", FurnitureKind::kCupboard}};
    for (const Surface& s : story_.objects) {
        if (s.bottom() - floor_y_ > 0.3 || s.size.minCoeff() < 0.02 || s.size.maxCoeff() > 20)
            continue;
        LayoutFurniture f;
        const auto it = kinds.find(s.kind);
        f.kind = it == kinds.end() ? FurnitureKind::kBox : it->second;
        f.size = {s.size.x(), s.size.z(), s.size.y()};  // width, depth, height
        f.center = s.centre();
        f.rotation_deg = std::atan2(s.along().y(), s.along().x()) * 180.0 / kPi;
        level.furniture.push_back(f);
    }
}

Story& story_of(std::map<int, Story>& stories, const Surface& s) { return stories[s.story]; }

}  // namespace

void RoomPlanOptions::validate() const {
    if (!(wall_thickness_m > 0.01 && wall_thickness_m <= 1.0))
        throw UsageError("sim", "", "wall_thickness_m", "must be in (0.01, 1] m");
    if (!(graph.snap_m > 0 && graph.snap_m < 1) || !(graph.gap_m >= 0) ||
        !(graph.min_room_area_m2 > 0))
        throw UsageError("sim", "", "graph", "bad wall graph options");
}

bool is_roomplan(const json& j) {
    if (!j.is_object() || j.contains("levels") || !j.contains("walls") || !j["walls"].is_array())
        return false;
    const json& walls = j["walls"];
    return walls.empty() || (walls[0].is_object() && walls[0].contains("transform") &&
                             walls[0].contains("dimensions"));
}

Layout roomplan_layout(const json& j, const std::string& source, const RoomPlanOptions& options) {
    options.validate();
    if (!is_roomplan(j)) fail(source, "", "not a RoomPlan CapturedRoom (no walls with transforms)");
    std::map<int, Story> stories;
    for (auto& s : read_list(j, "walls", source)) story_of(stories, s).walls.push_back(s);
    for (const char* key : {"doors", "windows", "openings"}) {
        for (auto& s : read_list(j, key, source)) story_of(stories, s).openings.push_back(s);
    }
    for (auto& s : read_list(j, "floors", source)) story_of(stories, s).floors.push_back(s);
    for (auto& s : read_list(j, "objects", source)) story_of(stories, s).objects.push_back(s);
    const std::vector<Section> sections = read_sections(j);
    Layout layout;
    layout.name = "roomplan " + std::filesystem::path(source).stem().string();
    for (const auto& [number, story] : stories) {
        if (story.walls.empty()) continue;
        layout.levels.push_back(LevelBuilder(story, sections, number, options, source).build());
        if (layout.levels.size() < 2) continue;
        LayoutLevel& lower = layout.levels[layout.levels.size() - 2];
        LayoutLevel& upper = layout.levels.back();
        const double gap = upper.floor_z - lower.ceiling_z;
        if (gap < 0.01) {
            fail(source, "story " + std::to_string(number),
                 "this story's floor is not above the ceiling of the one below");
        }
        upper.slab_thickness = std::min(0.25, gap);
    }
    if (layout.levels.empty()) fail(source, "walls", "the capture has no walls");
    for (const auto& level : layout.levels) {
        if (level.rooms.empty())
            fail(source, "walls", "no room: the walls close no area and there is no floor polygon");
    }
    validate_layout(layout, source);
    return layout;
}

bool is_roomplan_file(const std::string& path) {
    std::ifstream in(path);
    if (!in) return false;
    const json j = json::parse(in, nullptr, false);
    return !j.is_discarded() && is_roomplan(j);
}

model::FloorPlan roomplan_ground_truth(const std::string& path, const RoomPlanOptions& options) {
    std::ifstream in(path);
    if (!in) throw InputError("sim", path, "", "cannot open the RoomPlan capture");
    json j;
    try {
        j = json::parse(in);
    } catch (const json::parse_error& e) {
        throw FormatError("sim", path, at_byte(e.byte), "invalid JSON");
    }
    const Layout layout = roomplan_layout(j, path, options);
    model::FloorPlan gt = ground_truth(layout, build_scene(layout));
    gt.input = {{"roomplan", path}, {"layout", layout.name}};
    return gt;
}

}  // namespace floorscan::sim
