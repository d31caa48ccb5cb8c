#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "floorscan/sim/layout.h"

namespace floorscan::sim {

// The shared tools of the presets and the layout families: a level builder that names walls,
// rooms and openings, and keeps furniture clear of doorways and of each other.

using Quad = std::vector<Vec2>;

// A rectangle centred at `c` with half sizes `hx` along the unit axis `ax` and `hy` across it.
Quad rect(const Vec2& c, const Vec2& ax, double hx, double hy);
// Separating-axis test for two convex polygons (touching counts as apart).
bool convex_overlap(const Quad& a, const Quad& b);

// Uniform numbers and choices from one seeded stream.
class Dice {
public:
    explicit Dice(std::uint64_t seed) : rng_(seed) {}
    double uniform(double a, double b) {
        return std::uniform_real_distribution<double>(a, b)(rng_);
    }
    int integer(int a, int b) { return std::uniform_int_distribution<int>(a, b)(rng_); }
    bool chance(double p) { return uniform(0, 1) < p; }
    std::uint64_t next() { return rng_(); }
    std::mt19937_64& engine() { return rng_; }

private:
    std::mt19937_64 rng_;
};

class LevelBuilder {
public:
    explicit LevelBuilder(LayoutLevel& level) : level_(level) {}

    // Returns the new wall's id.
    std::string wall(const Vec2& a, const Vec2& b, double thickness);
    void room(const std::string& name, const std::vector<Vec2>& outline);
    // A door centred at `at_point` (on the wall's centre line); its leaf opens toward `toward`.
    void door(const std::string& wall_id, const Vec2& at_point, double width, bool open,
              const Vec2& toward);
    void window(const std::string& wall_id, const Vec2& at_point, double width, double bottom = 0.9,
                double top = 2.1);
    // A doorway without a leaf.
    void opening(const std::string& wall_id, const Vec2& at_point, double width, double top);
    // Furniture with its back against a wall, centred at `at_point`, standing on `toward`'s side.
    // False (and nothing added) when it would not fit on the wall or would overlap something.
    bool against(FurnitureKind kind, const Eigen::Vector3d& size, const std::string& wall_id,
                 const Vec2& at_point, const Vec2& toward, double elevation = 0);
    bool free_standing(FurnitureKind kind, const Eigen::Vector3d& size, const Vec2& center,
                       double rotation_deg, double elevation = 0);
    // Marks a footprint as taken from the floor to `top` without adding anything (stairs).
    void reserve(const Quad& footprint, double top = 10) {
        occupied_.push_back({footprint, 0, top});
    }

    const LayoutWall& find(const std::string& id) const;
    LayoutLevel& level() { return level_; }

private:
    LayoutOpening& add_opening(OpeningKind kind, const char* id_prefix, const std::string& wall_id,
                               const Vec2& at_point, double width, double bottom, double top);
    void keep_clear(const LayoutOpening& o);
    static double along(const LayoutWall& w, const Vec2& p);
    static double side(const LayoutWall& w, const Vec2& p);
    bool claim(const Quad& footprint, const LayoutFurniture& f);

    // A taken footprint and the heights it spans above the floor: things overlap only when both
    // their footprints and their height spans do (a wall cupboard hangs above a worktop).
    struct Taken {
        Quad footprint;
        double z0 = 0, z1 = 0;
    };
    LayoutLevel& level_;
    std::vector<Taken> occupied_;
};

LayoutLevel make_level(const std::string& name, double floor_z, double ceiling_z);

// A room with the given interior size, its inner corner at the origin; returns the wall ids
// (bottom, right, top, left, counter-clockwise).
std::vector<std::string> box_room(LevelBuilder& b, const std::string& name, double w, double d,
                                  double t);

// A ground floor holding one box room (`box_room`) under a ceiling at `ceiling_z`: the start of
// every one-room scene. The builder refers to the level, so the whole is built in place.
struct BoxRoomLevel {
    BoxRoomLevel(const std::string& room, double w, double d, double t, double ceiling_z);
    BoxRoomLevel(const BoxRoomLevel&) = delete;
    BoxRoomLevel& operator=(const BoxRoomLevel&) = delete;
    // A layout named `name` whose only level is this one.
    Layout layout(const std::string& name = "") const;

    LayoutLevel level;
    LevelBuilder b;
    std::vector<std::string> ids;  // the walls: bottom, right, top, left
    Vec2 inside;                   // the room's centre
};

}  // namespace floorscan::sim
