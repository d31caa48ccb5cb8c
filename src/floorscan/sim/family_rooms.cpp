#include <algorithm>
#include <cmath>

#include "floorscan/sim/families.h"

namespace floorscan::sim {

// One-room families: open plan, kitchens with soffits, rooms with tall built-ins, single rooms
// with doors. Rooms are built with their interior from (0, 0) to (w, d); wall ids are bottom,
// right, top, left.

namespace {

double thickness(Dice& d, double lo, double hi) {
    return std::round(d.uniform(lo, hi) * 100) / 100;
}

// A closed or (to nowhere) open entrance door in the bottom wall, near its start.
void entrance(LevelBuilder& b, Dice& d, const std::vector<std::string>& ids, double w, double t,
              const Vec2& inside) {
    const bool open = d.chance(0.4);
    const double width = d.uniform(0.8, 0.95);
    const double x = d.uniform(0.6, std::min(2.2, 0.3 * w)) + t;
    b.door(ids[0], {x, -t / 2}, width, open, inside);
}

// A partition stub from the bottom or top wall into the room, full height.
void stub(LevelBuilder& b, Dice& d, double w, double dd, double t) {
    double x = d.uniform(0.4, 0.7) * w;
    double len = d.uniform(0.3, 0.55) * dd;
    double ts = thickness(d, 0.1, 0.15);
    bool from_top = d.chance(0.5);
    Vec2 a(x, from_top ? dd + t / 2 : -t / 2);
    Vec2 e(x, from_top ? dd - len : len);
    b.wall(a, e, ts);
    b.reserve(rect(0.5 * (a + e), Vec2(0, 1), (e - a).norm() / 2 + 0.3, ts / 2 + 0.4));
}

// A half-height wall, from the left or right wall or free-standing, across the room.
void half_wall(LevelBuilder& b, Dice& d, double w, double dd, double t) {
    double len = d.uniform(1.6, std::min(3.4, 0.5 * dd + 0.6));
    double th = thickness(d, 0.1, 0.2);
    double y = d.uniform(0.35, 0.65) * dd;
    Vec2 a, e;
    if (d.chance(0.5)) {
        a = Vec2(-t / 2, y);  // from the left wall
        e = Vec2(len, y);
    } else {
        double x = d.uniform(0.3, 0.6) * w;
        a = Vec2(x, y);
        e = Vec2(std::min(w - 1.0, x + len), y);
    }
    if ((e - a).norm() < 2 * th + 0.5) return;
    std::string id = b.wall(a, e, th);
    for (auto& wall : b.level().walls) {
        if (wall.id == id) wall.height = d.uniform(0.9, 1.25);
    }
    b.reserve(rect(0.5 * (a + e), Vec2(1, 0), (e - a).norm() / 2 + 0.3, th / 2 + 0.4));
}

Eigen::AlignedBox2d inner_box(double w, double d, double margin) {
    return Eigen::AlignedBox2d(Vec2(margin, margin), Vec2(w - margin, d - margin));
}

}  // namespace

Layout open_plan_family(Dice& d) {
    double w = d.uniform(7, 11), dd = d.uniform(5, 8), t = thickness(d, 0.15, 0.3);
    double h = d.uniform(2.5, 2.9);
    BoxRoomLevel scene("Living space", w, dd, t, h);
    LevelBuilder& b = scene.b;
    entrance(b, d, scene.ids, w, t, scene.inside);
    const double left_width = d.uniform(1.0, 1.6);
    b.window(scene.ids[2], {d.uniform(0.2, 0.4) * w, dd + t / 2}, left_width);
    const double right_width = d.uniform(1.0, 1.6);
    b.window(scene.ids[2], {d.uniform(0.6, 0.8) * w, dd + t / 2}, right_width);
    b.window(scene.ids[1], {w + t / 2, dd / 2}, d.uniform(0.9, 1.4));
    // At least one thing that must not split the room.
    int kinds = 0;
    while (kinds == 0) {
        if (d.chance(0.6)) stub(b, d, w, dd, t), ++kinds;
        if (d.chance(0.5)) half_wall(b, d, w, dd, t), ++kinds;
        if (d.chance(0.5)) {
            double s = d.uniform(0.3, 0.5);
            kinds +=
                place_somewhere(b, d, FurnitureKind::kBox, {s, s, h}, inner_box(w, dd, 1.2), 0);
        }
        if (d.chance(0.5)) {
            kinds += place_somewhere(b, d, FurnitureKind::kCupboard,
                                     {d.uniform(1.5, 2.4), d.uniform(0.8, 1.0), 0.9},
                                     inner_box(w, dd, 1.5), 8);
        }
    }
    b.against(FurnitureKind::kSofa, {2.2, 0.9, 0.85}, scene.ids[2], {0.5 * w, dd + t / 2},
              scene.inside);
    b.against(FurnitureKind::kShelf, {1.0, 0.35, 1.9}, scene.ids[3], {-t / 2, 0.6 * dd},
              scene.inside);
    place_somewhere(b, d, FurnitureKind::kTable, {1.4, 0.9, 0.75}, inner_box(w, dd, 1.0), 20);
    return turned_and_moved(scene.layout(), d);
}

Layout soffit_family(Dice& d) {
    double w = d.uniform(3.2, 5.5), dd = d.uniform(2.8, 4.5), t = thickness(d, 0.12, 0.25);
    double h = d.uniform(2.4, 2.75);
    BoxRoomLevel scene("Kitchen", w, dd, t, h);
    LevelBuilder& b = scene.b;
    entrance(b, d, scene.ids, w, t, scene.inside);
    b.window(scene.ids[2], {w / 2, dd + t / 2}, std::min(1.4, w - 1.2), 1.05, 2.1);
    double soffit_h = d.uniform(0.25, 0.45);
    double soffit_z = h - soffit_h;
    // The kitchen run on the left and sometimes the right wall: worktop, wall cupboards up to
    // the soffit, the soffit up to the ceiling.
    for (int side : {3, 1}) {
        if (side == 1 && d.chance(0.5)) continue;
        Vec2 mid(side == 3 ? -t / 2 : w + t / 2, dd / 2);
        double run = dd - t - 0.01;
        double depth = d.uniform(0.35, 0.6);
        b.against(FurnitureKind::kCupboard, {run, 0.6, 0.9}, scene.ids[side], mid, scene.inside);
        b.against(FurnitureKind::kCupboard, {run, 0.35, soffit_z - 1.45}, scene.ids[side], mid,
                  scene.inside, 1.45);
        b.against(FurnitureKind::kBox, {run, depth, soffit_h}, scene.ids[side], mid, scene.inside,
                  soffit_z);
    }
    // A bulkhead beam across the room, wall to wall.
    double beam_h = d.uniform(0.2, 0.35);
    const double beam_y = d.uniform(0.35, 0.65) * dd;
    const double beam_depth = d.uniform(0.25, 0.5);
    b.free_standing(FurnitureKind::kBox, {w - 0.01, beam_depth, beam_h}, {w / 2, beam_y}, 0,
                    h - beam_h);
    if (w > 4.2) {
        place_somewhere(b, d, FurnitureKind::kTable, {1.0, 0.8, 0.75}, inner_box(w, dd, 1.3), 10);
    }
    return turned_and_moved(scene.layout(), d);
}

Layout built_ins_family(Dice& d) {
    double w = d.uniform(3.5, 6), dd = d.uniform(3.0, 5), t = thickness(d, 0.12, 0.28);
    double h = d.uniform(2.4, 2.8);
    BoxRoomLevel scene(d.chance(0.5) ? "Bedroom" : "Kitchen", w, dd, t, h);
    LevelBuilder& b = scene.b;
    entrance(b, d, scene.ids, w, t, scene.inside);
    b.window(scene.ids[2], {w / 2, dd + t / 2}, std::min(1.4, w - 1.4));
    // Runs of tall units on the left wall, sometimes the right one too: up to near the ceiling
    // (the wall seen only beside them) or with the wall seen above.
    for (int side : {3, 1}) {
        if (side == 1 && d.chance(0.6)) continue;
        double height = d.chance(0.3) ? h - 0.02 : d.uniform(2.0, 2.35);
        double depth = d.uniform(0.55, 0.65);
        double run = d.uniform(0.5, 0.95) * (dd - t);
        double y = d.uniform(t / 2 + 0.01, dd - run - t / 2 - 0.01);
        double x = side == 3 ? -t / 2 : w + t / 2;
        while (run > 0.4) {
            double unit = std::min(run, d.uniform(0.5, 1.2));
            b.against(FurnitureKind::kCupboard, {unit, depth, height}, scene.ids[side],
                      {x, y + unit / 2}, scene.inside);
            y += unit;
            run -= unit;
        }
    }
    place_somewhere(b, d, FurnitureKind::kTable, {1.2, 0.8, 0.75}, inner_box(w, dd, 1.2), 10);
    return turned_and_moved(scene.layout(), d);
}

Layout single_room_family(Dice& d) {
    double w = d.uniform(3, 6), dd = d.uniform(3, 5), t = thickness(d, 0.1, 0.25);
    double h = d.uniform(2.4, 2.8);
    BoxRoomLevel scene("Room", w, dd, t, h);
    LevelBuilder& b = scene.b;
    double half = t / 2;
    // The open door in the bottom wall; beyond it an unscanned corridor, or nothing.
    double door_x = d.uniform(0.7, w - 0.7 - 0.9) + t / 2;
    Vec2 swing = d.chance(0.5) ? scene.inside : Vec2(door_x, -2.0);
    b.door(scene.ids[0], {door_x, -half}, d.uniform(0.8, 0.95), true, swing);
    if (d.chance(0.6)) {
        double depth = d.uniform(1.2, 2.0) + t;
        Vec2 c0(-half, -half), c1(w + half, -half);
        Vec2 f0(-half, -half - depth), f1(w + half, -half - depth);
        b.wall(c0, f0, t);
        b.wall(f0, f1, t);
        b.wall(f1, c1, t);
        b.room("Corridor", {f0, f1, c1, c0});
        b.level().rooms.back().scanned = false;
    }
    if (w > 3.6) b.window(scene.ids[2], {0.25 * w + 0.5, dd + half}, 1.0);
    // Closed doors: leaves in their frames, on the left, right or top wall.
    int closed = d.integer(1, 2);
    std::vector<int> walls{3, 1, 2};
    for (int k = 0; k < closed; ++k) {
        int side = walls[(k + d.integer(0, 2)) % 3];
        bool vertical = side != 2;
        double len = vertical ? dd : w;
        double at = d.uniform(0.3, 0.7) * len;
        Vec2 p = side == 3 ? Vec2(-half, at) : side == 1 ? Vec2(w + half, at) : Vec2(at, dd + half);
        Vec2 toward = d.chance(0.5) ? scene.inside : 2 * p - scene.inside;
        const LayoutWall& wall = b.find(scene.ids[side]);
        double along = (p - wall.start).norm();
        double width = d.uniform(0.75, 0.9);
        bool clear = true;
        for (const auto& o : b.level().openings) {
            if (o.wall == scene.ids[side] && std::abs(o.at - along) < width + 0.2) clear = false;
        }
        if (clear && along - width / 2 > t + 0.05 &&
            along + width / 2 < (wall.end - wall.start).norm() - t)
            b.door(scene.ids[side], p, width, false, toward);
    }
    b.against(FurnitureKind::kBed, {1.4, 2.0, 0.5}, scene.ids[2], {0.75 * w, dd + half},
              scene.inside);
    b.against(FurnitureKind::kCupboard, {1.0, 0.6, 2.0}, scene.ids[3], {-half, 0.25 * dd},
              scene.inside);
    return turned_and_moved(scene.layout(), d);
}

}  // namespace floorscan::sim
