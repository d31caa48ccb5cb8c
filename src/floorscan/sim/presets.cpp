#include "floorscan/sim/presets.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>

#include "floorscan/core/error.h"
#include "floorscan/sim/apartment.h"
#include "floorscan/sim/builder.h"

namespace floorscan::sim {

namespace {

// One room on a centre-line outline, with a closed door in its first wall and a window in the
// middle of wall `window_wall`.
Layout polygon_room_preset(const std::string& name, const std::vector<Vec2>& outline, double t,
                           std::size_t window_wall, const Vec2& inside) {
    Layout layout;
    layout.name = name;
    LayoutLevel level = make_level("Ground floor", 0, 2.6);
    LevelBuilder b(level);
    std::vector<std::string> ids;
    for (std::size_t i = 0; i < outline.size(); ++i)
        ids.push_back(b.wall(outline[i], outline[(i + 1) % outline.size()], t));
    b.room("Room", outline);
    Vec2 d = (outline[1] - outline[0]).normalized();
    b.door(ids[0], outline[0] + 1.2 * d, 0.85, false, inside);
    const Vec2& a = outline[window_wall];
    const Vec2& e = outline[(window_wall + 1) % outline.size()];
    b.window(ids[window_wall], 0.5 * (a + e), std::min(1.2, (e - a).norm() - 3 * t));
    layout.levels.push_back(level);
    return layout;
}

ApartmentSpec apartment_spec(int rooms) {
    ApartmentSpec s;
    s.name = "apartment-" + std::to_string(rooms);
    s.seed = 100 + rooms;
    switch (rooms) {
        case 2:
            s.top = {{"Living room", "living", 4.6}};
            s.bottom = {{"Bathroom", "bathroom", 2.2}};
            s.bottom_depth = 2.6;
            break;
        case 3:
            s.top = {{"Living room", "living", 5.8}};
            s.bottom = {{"Bedroom", "bedroom", 3.5}, {"Bathroom", "bathroom", 2.3}};
            s.bottom_depth = 3.2;
            break;
        case 4:
            s.top = {{"Living room", "living", 4.6}, {"Bedroom", "bedroom", 3.5}};
            s.bottom = {{"Kitchen", "kitchen", 3.2}, {"Bathroom", "bathroom", 2.3}};
            s.bottom_depth = 3.0;
            break;
        default:
            s.name = "apartment-6";
            s.top = {{"Living room", "living", 5.0},
                     {"Bedroom", "bedroom", 3.6},
                     {"Bedroom 2", "bedroom", 3.2}};
            s.bottom = {{"Kitchen", "kitchen", 4.4},
                        {"Bathroom", "bathroom", 2.4, 2.35},
                        {"Study", "study", 3.4}};
            s.bottom_depth = 3.2;
            break;
    }
    return s;
}

Layout two_storey() {
    Layout layout;
    layout.name = "two-storey";
    double w = 7.0, d = 5.0, t = 0.25, ti = 0.12;
    for (int k = 0; k < 2; ++k) {
        double floor_z = k == 0 ? 0.0 : 2.9;
        LayoutLevel level =
            make_level(k == 0 ? "Ground floor" : "First floor", floor_z, floor_z + 2.6);
        level.slab_thickness = 0.3;
        LevelBuilder b(level);
        std::string bottom = b.wall({0, 0}, {w, 0}, t), right = b.wall({w, 0}, {w, d}, t);
        std::string top = b.wall({w, d}, {0, d}, t), left = b.wall({0, d}, {0, 0}, t);
        double split = k == 0 ? 4.0 : 3.0;
        std::string mid = b.wall({split, 0}, {split, d}, ti);
        b.room(k == 0 ? "Living room" : "Bedroom", {{0, 0}, {split, 0}, {split, d}, {0, d}});
        b.room(k == 0 ? "Kitchen" : "Study", {{split, 0}, {w, 0}, {w, d}, {split, d}});
        b.door(mid, {split, 1.4}, 0.85, true, {split + 1, 1.4});
        b.window(top, {split / 2, d}, 1.4);
        b.window(bottom, {(split + w) / 2, 0}, 1.2);
        b.window(right, {w, d / 2}, 1.0);
        if (k == 0) b.door(left, {0, 2.0}, 0.9, false, {1, 2});
        b.against(FurnitureKind::kCupboard, {1.0, 0.6, 1.9}, left, {0, 3.6}, {1, 3.6});
        layout.levels.push_back(level);
    }
    return layout;
}

Layout cluttered_room() {
    double w = 5.0, d = 4.0, t = 0.15;
    BoxRoomLevel scene("Room", w, d, t, 2.6);
    LevelBuilder& b = scene.b;
    const auto& ids = scene.ids;
    const Vec2 in = scene.inside;
    b.door(ids[0], {0.7, -t / 2}, 0.85, true, in);
    b.window(ids[2], {3.4, d + t / 2}, 1.2, 1.0, 2.1);
    b.against(FurnitureKind::kShelf, {1.0, 0.35, 1.9}, ids[0], {2.1, -t / 2}, in);
    b.against(FurnitureKind::kCupboard, {1.2, 0.6, 2.0}, ids[0], {3.45, -t / 2}, in);
    b.against(FurnitureKind::kBox, {0.6, 0.5, 0.8}, ids[0], {4.55, -t / 2}, in);
    b.against(FurnitureKind::kSofa, {2.0, 0.9, 0.85}, ids[1], {w + t / 2, 2.0}, in);
    b.against(FurnitureKind::kBed, {1.6, 2.0, 0.55}, ids[2], {3.4, d + t / 2}, in);
    b.against(FurnitureKind::kShelf, {0.9, 0.3, 1.2}, ids[2], {1.2, d + t / 2}, in);
    b.against(FurnitureKind::kCupboard, {1.4, 0.6, 1.1}, ids[3], {-t / 2, 2.4}, in);
    b.against(FurnitureKind::kBox, {0.5, 0.5, 0.7}, ids[3], {-t / 2, 3.6}, in);
    b.free_standing(FurnitureKind::kTable, {1.0, 0.7, 0.75}, {1.6, 1.9}, 8);
    return scene.layout("cluttered-room");
}

Layout corridor_preset() {
    BoxRoomLevel scene("Corridor", 10.0, 1.6, 0.2, 2.7);
    const auto& ids = scene.ids;
    for (double x : {1.5, 4.5, 7.5}) scene.b.door(ids[0], {x, -0.1}, 0.9, false, scene.inside);
    for (double x : {3.0, 6.0, 9.0}) scene.b.door(ids[2], {x, 1.7}, 0.9, false, scene.inside);
    scene.b.window(ids[1], {10.1, 0.8}, 0.8);
    return scene.layout("corridor");
}

Layout sloped_ceiling() {
    Layout layout = single_room_preset("sloped-ceiling", 5.0, 4.0, true);
    LayoutCeiling c;
    c.low = 2.2;
    c.high = 3.2;
    c.rise_direction_deg = 90;
    layout.levels[0].rooms[0].ceiling = c;
    layout.levels[0].ceiling_z = 3.2;
    return layout;
}

Layout demo_apartment() {
    ApartmentSpec s;
    s.name = "demo-apartment";
    s.seed = 7;
    s.top = {{"Living room", "living", 4.8}, {"Bedroom", "bedroom", 3.6}};
    s.bottom = {{"Kitchen", "kitchen", 3.3}, {"Bathroom", "bathroom", 2.4}};
    s.bottom_depth = 3.0;
    Layout layout = corridor_apartment(s);
    layout.capture.sensor = "kinect_v1";
    layout.capture.points = 1500000;
    layout.capture.drift = 1.0;
    layout.capture.outliers = 0.005;
    return layout;
}

struct Entry {
    const char* name;
    const char* description;
    std::function<Layout()> make;
};

const std::vector<Entry>& entries() {
    static const std::vector<Entry> kEntries = {
        {"room-small", "one 3.0 x 2.5 m room, a closed door, a window",
         [] { return single_room_preset("room-small", 3.0, 2.5, false); }},
        {"room-medium", "one 4.2 x 3.6 m room with a table and a cupboard",
         [] { return single_room_preset("room-medium", 4.2, 3.6, true); }},
        {"room-large", "one 7.5 x 5.2 m room, two windows, furniture",
         [] { return single_room_preset("room-large", 7.5, 5.2, true); }},
        {"room-rotated", "one 4.0 x 3.0 m room, the scan turned by 30 degrees (--rotate overrides)",
         [] {
             Layout l = single_room_preset("room-rotated", 4.0, 3.0, true);
             l.capture.rotate_deg = 30;
             return l;
         }},
        {"l-shape", "one L-shaped room (6 x 5 m less a 2.5 x 2 m corner), a door, a window",
         [] {
             return polygon_room_preset(
                 "l-shape", {{0, 0}, {6, 0}, {6, 3}, {3.5, 3}, {3.5, 5}, {0, 5}}, 0.2, 4, {2, 2});
         }},
        {"oblique-45",
         "a 5 x 4 m room with one corner cut by a 45 degree wall (with a window), a door",
         [] {
             return polygon_room_preset("oblique-45", {{0, 0}, {5, 0}, {5, 2.5}, {3.5, 4}, {0, 4}},
                                        0.2, 2, {2, 2});
         }},
        {"cluttered-room", "a 5 x 4 m room with shelves, cupboards, sofa and bed along every wall",
         cluttered_room},
        {"apartment-2", "living room and bathroom off a corridor",
         [] { return corridor_apartment(apartment_spec(2)); }},
        {"apartment-3", "living room, bedroom, bathroom, corridor",
         [] { return corridor_apartment(apartment_spec(3)); }},
        {"apartment-4", "living room, bedroom, kitchen, bathroom, corridor",
         [] { return corridor_apartment(apartment_spec(4)); }},
        {"apartment-6",
         "six rooms on both sides of a corridor, the bathroom's ceiling lowered to 2.35 m",
         [] { return corridor_apartment(apartment_spec(6)); }},
        {"corridor", "a 10 x 1.6 m corridor with six closed doors", corridor_preset},
        {"sloped-ceiling", "a 5 x 4 m room whose ceiling rises from 2.2 to 3.2 m", sloped_ceiling},
        {"two-storey", "two levels of two rooms, split by a 0.3 m floor slab", two_storey},
        {"demo-apartment",
         "the bundled sample: 4 rooms, corridor, furniture, Kinect v1, drift, 1.5 M points",
         demo_apartment},
    };
    return kEntries;
}

}  // namespace

std::vector<PresetInfo> preset_list() {
    std::vector<PresetInfo> out;
    for (const auto& e : entries()) out.push_back({e.name, e.description});
    return out;
}

Layout preset_layout(const std::string& name) {
    for (const auto& e : entries()) {
        if (name == e.name) {
            Layout layout = e.make();
            validate_layout(layout, "preset " + name);
            return layout;
        }
    }
    std::string known;
    for (const auto& e : entries()) known += (known.empty() ? "" : ", ") + std::string(e.name);
    throw UsageError("sim", "", "--preset",
                     "unknown preset \"" + name + "\" (known: " + known + ")");
}

}  // namespace floorscan::sim
