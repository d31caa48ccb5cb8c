#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace floorscan::sim {

using Vec2 = Eigen::Vector2d;

// A building to simulate, in its world frame (metres, z up). docs/layout-schema.md describes the
// JSON form; parse_layout() and to_json() convert both ways.

struct LayoutWall {
    std::string id;
    Vec2 start = Vec2::Zero();  // centre line
    Vec2 end = Vec2::Zero();
    double thickness = 0.12;       // m
    std::optional<double> height;  // m above the level floor; default: the highest ceiling
};

enum class OpeningKind { kDoor, kWindow, kOpening };

struct LayoutOpening {
    std::string id;
    OpeningKind kind = OpeningKind::kDoor;
    std::string wall;      // id of the wall it is cut into
    double at = 0;         // distance of the opening's centre from the wall's start, m
    double width = 0.9;    // m
    double bottom = 0;     // sill above the level floor, m (0 for doors)
    double top = 2.05;     // head above the level floor, m
    bool open = true;      // doors: an open leaf swings into a room
    double leaf_side = 1;  // +1: leaf on the wall's left side (CCW normal), -1 right
};

// A ceiling over one room: flat at `low` when low == high, else a plane rising from `low` to
// `high` across the room along `rise_direction_deg`. A gable rises from `low` at both extremes
// across that direction to `high` at the ridge halfway (an attic over knee walls); `cap` cuts
// either shape flat at that height (an attic's collar ceiling).
struct LayoutCeiling {
    double low = 2.5;  // m above the level floor
    double high = 2.5;
    double rise_direction_deg = 0;
    bool gable = false;
    std::optional<double> cap;  // m above the level floor, between low and high
    bool sloped() const { return high != low; }
    double top() const { return cap ? std::min(*cap, high) : high; }
    static LayoutCeiling flat(double height) {
        LayoutCeiling c;
        c.low = c.high = height;
        return c;
    }
};

struct LayoutRoom {
    std::string id;
    std::string name;
    // Exactly one of the two: `outline` follows wall centre lines and the interior polygon is
    // derived from the walls' thicknesses; `polygon` is the interior polygon itself.
    std::vector<Vec2> outline;
    std::vector<Vec2> polygon;
    std::optional<LayoutCeiling> ceiling;  // default: flat at the level's ceiling
    // false: built (walls, ceiling) but never entered by the walk and not in gt.json, like the
    // next room seen through an open door of a single-room scan.
    bool scanned = true;
};

enum class FurnitureKind { kBox, kTable, kShelf, kCupboard, kSofa, kBed };

// Furniture stands on the floor. Its local frame: x along `size[0]` (width), y along `size[1]`
// (depth; the back is at +y), z up to `size[2]`. It is placed either by centre and rotation or
// against a wall (`wall`, `at` along it, `side` of it), its back on the wall face.
struct LayoutFurniture {
    FurnitureKind kind = FurnitureKind::kBox;
    Eigen::Vector3d size{1.0, 0.5, 0.8};  // m
    Vec2 center = Vec2::Zero();
    double rotation_deg = 0;  // of the local x axis from world x, CCW
    std::string wall;         // set: placed against this wall
    double at = 0;            // m from the wall start to the furniture's centre
    double side = 1;          // +1: on the wall's left (CCW normal) side
    int shelves = 4;          // boards inside shelves
    double elevation = 0;     // m from the floor to its underside (wall cupboards, soffits)
};

// A straight flight of stairs from its level's floor up to the next level's floor (or `rise`):
// `steps` solid steps over a run of `length` from `start` (the middle of the bottom step's front
// edge) along `direction_deg`. The next level's floor has a hole over it.
struct LayoutStair {
    std::string id;
    Vec2 start = Vec2::Zero();
    double direction_deg = 0;
    double width = 1.0;                   // m
    double length = 3.0;                  // m, horizontal run
    int steps = 14;                       // risers
    std::optional<double> rise;           // m; default: up to the next level's floor
    std::vector<Vec2> footprint() const;  // counter-clockwise
};

struct LayoutLevel {
    std::string name;
    double floor_z = 0;            // m
    double ceiling_z = 2.5;        // m, the default flat ceiling of its rooms
    double slab_thickness = 0.25;  // m, the floor slab under a level above the first
    std::vector<LayoutWall> walls;
    std::vector<LayoutRoom> rooms;
    std::vector<LayoutOpening> openings;
    std::vector<LayoutFurniture> furniture;
    std::vector<LayoutStair> stairs;
    // Convex holes in this level's floor slab (and in the ceilings of the level below them):
    // stairwells beyond the stairs' own, the upper part of double-height spaces.
    std::vector<std::vector<Vec2>> voids;
};

// Capture defaults carried by a layout (presets use them); command-line options override them.
struct CaptureDefaults {
    std::optional<std::string> sensor;
    std::optional<std::size_t> points;
    std::optional<double> drift;
    std::optional<double> rotate_deg;
    std::optional<double> outliers;
};

struct Layout {
    std::string name;
    std::vector<LayoutLevel> levels;
    CaptureDefaults capture;
};

const char* opening_kind_name(OpeningKind kind);
const char* furniture_kind_name(FurnitureKind kind);

// Parses and validates; `source` names the file in errors, which give the JSON path
// ("levels[0].walls[2].thickness"). Throws FormatError.
Layout parse_layout(const nlohmann::json& j, const std::string& source);
Layout load_layout(const std::string& path);
nlohmann::json to_json(const Layout& layout);

// Checks references and geometry (wall lengths, openings inside their wall and not overlapping,
// rooms with at least 3 corners on walls, ceilings above floors). Throws FormatError naming
// `source` and the JSON path.
void validate_layout(const Layout& layout, const std::string& source);

// Moves and turns the whole layout about the origin (used for rotated presets and random layouts).
void transform_layout(Layout& layout, double rotate_deg, const Vec2& shift);

}  // namespace floorscan::sim
