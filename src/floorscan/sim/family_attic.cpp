#include <algorithm>
#include <cmath>
#include <utility>

#include "floorscan/sim/families.h"

namespace floorscan::sim {

namespace {

struct Roof {
    double depth = 5;            // interior across the ridge (y), m
    double knee = 1;             // knee wall height, m
    double ridge = 3;            // m
    double cap = 0;              // > 0: the flat collar ceiling
    double at(double y) const {  // ceiling height at interior y
        double f = std::clamp(y / depth, 0.0, 1.0);
        double h = knee + (ridge - knee) * (1 - std::abs(2 * f - 1));
        return cap > 0 ? std::min(h, cap) : h;
    }
};

// A doorway centred under the ridge of a gable-end or partition wall, as tall as the slope lets it
// be (attic doors are often low).
double door_top(const Roof& roof, double width) {
    double edge = roof.at(roof.depth / 2 + width / 2);
    return std::min(2.05, edge - 0.12);
}

}  // namespace

// Rooms under a gable roof: the knee walls along x at the eaves, the gable ends along y; the
// ceiling rises from the knee walls to the ridge halfway across, sometimes cut flat by a collar.
Layout attic_family(Dice& d) {
    double w = d.uniform(4.5, 9), t = std::round(d.uniform(0.15, 0.3) * 100) / 100;
    Roof roof;
    roof.depth = d.uniform(4.5, 7.5);
    roof.knee = d.uniform(0.8, 1.4);
    roof.ridge = d.uniform(2.8, 3.8);
    if (d.chance(0.4)) roof.cap = d.uniform(std::max(2.3, roof.knee + 1.0), roof.ridge - 0.2);
    const double dd = roof.depth, h = t / 2;
    double top = roof.cap > 0 ? roof.cap : roof.ridge;
    Layout layout;
    LayoutLevel level = make_level("Attic", 0, top);
    LevelBuilder b(level);
    Vec2 c0(-h, -h), c1(w + h, -h), c2(w + h, dd + h), c3(-h, dd + h);
    std::string eaves_low = b.wall(c0, c1, t), gable_right = b.wall(c1, c2, t);
    std::string eaves_high = b.wall(c2, c3, t), gable_left = b.wall(c3, c0, t);
    for (auto& wall : level.walls) {
        if (wall.id == eaves_low || wall.id == eaves_high) wall.height = roof.knee;
    }
    LayoutCeiling ceiling;
    ceiling.low = roof.knee;
    ceiling.high = roof.ridge;
    ceiling.rise_direction_deg = 90;
    ceiling.gable = true;
    if (roof.cap > 0) ceiling.cap = roof.cap;
    Vec2 inside(w / 2, dd / 2);
    bool split = w > 6 && d.chance(0.6);
    double xs = split ? d.uniform(0.4, 0.6) * w : w;
    if (split) {
        std::string mid = b.wall({xs, -h}, {xs, dd + h}, 0.12);
        b.room("Attic room", {c0, {xs, -h}, {xs, dd + h}, c3});
        b.room("Attic room 2", {{xs, -h}, c1, c2, {xs, dd + h}});
        b.door(mid, {xs, dd / 2}, 0.8, true, {xs + 1, dd / 2});
        level.openings.back().top = door_top(roof, 0.8);
    } else {
        b.room("Attic room", {c0, c1, c2, c3});
    }
    for (auto& room : level.rooms) room.ceiling = ceiling;
    b.door(gable_left, {-h, dd / 2}, 0.8, d.chance(0.3), inside);
    level.openings.back().top = door_top(roof, 0.8);
    double win = d.uniform(0.7, 1.0);
    double win_top = std::min(2.1, roof.at(dd / 2 + win / 2) - 0.15);
    if (win_top > 1.5) b.window(gable_right, {w + h, dd / 2}, win, 0.9, win_top);
    // Low things under the eaves, a bed under the ridge.
    b.against(FurnitureKind::kBox, {1.2, 0.5, std::min(0.6, roof.knee - 0.1)}, eaves_low,
              {0.3 * xs, -h}, inside);
    b.against(FurnitureKind::kCupboard, {1.0, 0.45, std::min(0.8, roof.knee - 0.05)}, eaves_high,
              {0.7 * xs, dd + h}, inside);
    b.free_standing(FurnitureKind::kBed, {1.4, 2.0, 0.5}, {0.5 * xs, dd / 2}, 90);
    layout.levels.push_back(level);
    return turned_and_moved(std::move(layout), d);
}

}  // namespace floorscan::sim
