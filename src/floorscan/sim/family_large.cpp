#include <algorithm>
#include <cmath>

#include "floorscan/sim/apartment.h"
#include "floorscan/sim/families.h"

namespace floorscan::sim {

namespace {

double thickness(Dice& d, double lo, double hi) {
    return std::round(d.uniform(lo, hi) * 100) / 100;
}

// Side rooms along the hall's top wall, outside it, each with an open door into the hall.
void side_rooms(LevelBuilder& b, Dice& d, const std::string& hall_top, double length, double w,
                double t) {
    int count = d.integer(1, 3);
    double ti = thickness(d, 0.1, 0.15);
    double y0 = w + t / 2, depth = d.uniform(3, 5);
    double x = d.uniform(0.5, 4) + t / 2;
    std::string left = b.wall({x, y0}, {x, y0 + depth}, ti);
    for (int k = 0; k < count; ++k) {
        double width = d.uniform(3.5, 6);
        if (x + width > length - 0.5) break;
        std::string top = b.wall({x, y0 + depth}, {x + width, y0 + depth}, ti);
        std::string right = b.wall({x + width, y0 + depth}, {x + width, y0}, ti);
        b.room("Side room " + std::to_string(k + 1),
               {{x, y0}, {x + width, y0}, {x + width, y0 + depth}, {x, y0 + depth}});
        Vec2 inside(x + width / 2, y0 + depth / 2);
        b.door(hall_top, {x + width / 2, y0}, 0.9, true, inside);
        b.window(top, {x + width / 2, y0 + depth}, std::min(1.4, width - 1.2));
        b.against(FurnitureKind::kTable, {1.2, 0.6, 0.75}, right, {x + width, y0 + depth / 2},
                  inside);
        x += width;
        left = right;
    }
    (void)left;
}

}  // namespace

// A hall 20-30 m long: sometimes a row or two of columns, side rooms along one long wall, doors
// at the ends and along the other, windows between them.
Layout hall_family(Dice& d) {
    double length = d.uniform(20, 30), w = d.uniform(8, 14), t = thickness(d, 0.2, 0.35);
    double h = d.uniform(3.0, 4.5);
    BoxRoomLevel scene("Hall", length, w, t, h);
    LevelBuilder& b = scene.b;
    b.door(scene.ids[3], {-t / 2, w / 2}, 1.2, d.chance(0.5), scene.inside);
    b.door(scene.ids[1], {length + t / 2, d.uniform(0.3, 0.7) * w}, 1.0, false, scene.inside);
    double door_x = d.uniform(0.3, 0.7) * length;
    b.door(scene.ids[0], {door_x, -t / 2}, 1.0, false, scene.inside);
    for (double x = 2.5; x < length - 2; x += d.uniform(3.5, 5)) {
        if (std::abs(x - door_x) < 1.8) continue;
        b.window(scene.ids[0], {x, -t / 2}, d.uniform(1.2, 1.8), 1.0, std::min(2.4, h - 0.4));
    }
    if (d.chance(0.6)) {
        int rows = d.integer(1, 2);
        double spacing = d.uniform(5, 7.5), s = d.uniform(0.4, 0.6);
        for (int r = 0; r < rows; ++r) {
            double y = w * (r + 1) / (rows + 1);
            for (double x = spacing; x < length - 1.5; x += spacing)
                b.free_standing(FurnitureKind::kBox, {s, s, h}, {x, y}, 0);
        }
    }
    if (d.chance(0.6)) side_rooms(b, d, scene.ids[2], length, w, t);
    for (int k = 0; k < 6; ++k) {
        Eigen::AlignedBox2d box(Vec2(1.5, 1.5), Vec2(length - 1.5, w - 1.5));
        place_somewhere(b, d, FurnitureKind::kTable, {1.6, 0.8, 0.75}, box, 90);
    }
    b.against(FurnitureKind::kShelf, {1.2, 0.4, 2.0}, scene.ids[2], {length - 2.5, w + t / 2},
              scene.inside);
    return turned_and_moved(scene.layout(), d);
}

// Offices on both sides of a long corridor: `rooms` of them (10-16 when 0).
Layout offices_family(Dice& d, int rooms) {
    int n = rooms > 0 ? rooms : d.integer(10, 16);
    ApartmentSpec s;
    s.name = "offices";
    for (int i = 0; i < n; ++i) {
        RoomSpec r{"Office " + std::to_string(i + 1), "office", d.uniform(2.6, 4.0)};
        (i < (n + 1) / 2 ? s.top : s.bottom).push_back(r);
    }
    s.top_depth = d.uniform(3.5, 5.0);
    s.bottom_depth = d.uniform(3.5, 5.0);
    s.corridor = d.uniform(1.6, 2.4);
    s.t_ext = thickness(d, 0.2, 0.35);
    s.t_int = thickness(d, 0.1, 0.15);
    s.height = d.uniform(2.6, 3.2);
    s.seed = d.next();
    return turned_and_moved(corridor_apartment(s), d);
}

}  // namespace floorscan::sim
