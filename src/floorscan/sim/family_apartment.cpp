#include <algorithm>
#include <cmath>
#include <random>

#include "floorscan/core/error.h"
#include "floorscan/sim/apartment.h"
#include "floorscan/sim/presets.h"

namespace floorscan::sim {

void furnish_room(LevelBuilder& b, const std::string& kind, const std::string& outer,
                  const Vec2& outer_mid, const std::string& side_wall, const Vec2& side_point,
                  const Vec2& inside, double span, std::mt19937_64& rng) {
    auto jitter = [&](double a) { return std::uniform_real_distribution<double>(-a, a)(rng); };
    if (kind == "living") {
        b.against(FurnitureKind::kSofa, {std::min(2.2, span - 0.8), 0.9, 0.85}, outer, outer_mid,
                  inside);
        b.free_standing(FurnitureKind::kTable, {1.1, 0.6, 0.45},
                        inside + Vec2(jitter(0.2), jitter(0.2)), jitter(10));
        b.against(FurnitureKind::kShelf, {0.9, 0.35, 1.9}, side_wall, side_point, inside);
    } else if (kind == "bedroom") {
        b.against(FurnitureKind::kBed, {std::min(1.6, span - 0.9), 2.0, 0.5}, outer, outer_mid,
                  inside);
        b.against(FurnitureKind::kCupboard, {1.0, 0.6, 2.0}, side_wall, side_point, inside);
    } else if (kind == "kitchen") {
        b.against(FurnitureKind::kCupboard, {std::min(2.4, span - 0.6), 0.6, 0.9}, outer, outer_mid,
                  inside);
        b.free_standing(FurnitureKind::kTable, {1.0, 0.8, 0.75},
                        inside + Vec2(jitter(0.2), jitter(0.2)), jitter(15));
    } else if (kind == "bathroom") {
        b.against(FurnitureKind::kBox, {std::min(1.6, span - 0.4), 0.7, 0.55}, outer, outer_mid,
                  inside);
        b.against(FurnitureKind::kCupboard, {0.6, 0.45, 0.85}, side_wall, side_point, inside);
    } else {
        b.against(FurnitureKind::kTable, {1.2, 0.6, 0.75}, outer, outer_mid, inside);
        b.against(FurnitureKind::kShelf, {0.8, 0.3, 1.8}, side_wall, side_point, inside);
    }
}

namespace {

// The walls and corridor of an apartment, before its rooms.
struct Shell {
    double length = 0, y1 = 0, y2 = 0, y3 = 0, c = 0;
    double top_sum = 0, bottom_sum = 0, top_end = 0, bottom_end = 0;
    std::string w_bottom, w_right, w_oblique, w_top, w_left, w_corr_low, w_corr_high;
};

struct Placed {
    RoomSpec spec;
    double xa, xb;
    bool top;
    std::string side_wall;
};

Shell build_shell(LevelBuilder& b, const ApartmentSpec& s) {
    Shell h;
    for (const auto& r : s.top) h.top_sum += r.width;
    for (const auto& r : s.bottom) h.bottom_sum += r.width;
    h.length = std::max(h.top_sum, h.bottom_sum);
    const double length = h.length;
    // A row shorter by less than 0.8 m stretches its widest room that is not a bathroom; a longer
    // gap is left to the corridor, which then turns into an L.
    auto row_end = [&](double sum) { return length - sum < 0.8 ? length : sum; };
    h.top_end = row_end(h.top_sum);
    h.bottom_end = row_end(h.bottom_sum);
    h.y1 = s.bottom_depth;
    h.y2 = h.y1 + s.corridor;
    h.y3 = h.y2 + s.top_depth;
    const double y1 = h.y1, y2 = h.y2, y3 = h.y3;
    h.c = h.top_end >= length ? s.chamfer : 0;
    const double c = h.c;
    h.w_bottom = b.wall({0, 0}, {length, 0}, s.t_ext);
    h.w_right = b.wall({length, 0}, {length, y3 - c}, s.t_ext);
    h.w_oblique = c > 0 ? b.wall({length, y3 - c}, {length - c, y3}, s.t_ext) : "";
    h.w_top = b.wall({length - c, y3}, {0, y3}, s.t_ext);
    h.w_left = b.wall({0, y3}, {0, 0}, s.t_ext);
    h.w_corr_low = b.wall({0, y1}, {h.bottom_end, y1}, s.t_int);
    h.w_corr_high = b.wall({0, y2}, {h.top_end, y2}, s.t_int);
    std::vector<Vec2> corridor{{0, y1}};
    if (h.bottom_end < length) {
        corridor.insert(corridor.end(), {{h.bottom_end, y1}, {h.bottom_end, 0}, {length, 0}});
        b.wall({h.bottom_end, 0}, {h.bottom_end, y1}, s.t_int);
    } else {
        corridor.push_back({length, y1});
    }
    if (h.top_end < length) {
        corridor.insert(corridor.end(), {{length, y3}, {h.top_end, y3}, {h.top_end, y2}});
        b.wall({h.top_end, y2}, {h.top_end, y3}, s.t_int);
    } else {
        corridor.push_back({length, y2});
    }
    corridor.push_back({0, y2});
    b.room("Corridor", corridor);
    b.door(h.w_left, {0, (y1 + y2) / 2}, 0.9, false, {1, (y1 + y2) / 2});
    return h;
}

std::vector<Placed> place_rooms(LevelBuilder& b, const ApartmentSpec& s, const Shell& h) {
    std::vector<Placed> placed;
    for (int row = 0; row < 2; ++row) {
        const auto& rooms = row == 0 ? s.top : s.bottom;
        double sum = row == 0 ? h.top_sum : h.bottom_sum;
        double end = row == 0 ? h.top_end : h.bottom_end;
        std::size_t stretch = 0;
        for (std::size_t i = 0; i < rooms.size(); ++i) {
            bool better = rooms[stretch].kind == "bathroom" ||
                          (rooms[i].kind != "bathroom" && rooms[i].width > rooms[stretch].width);
            if (better) stretch = i;
        }
        double x = 0;
        for (std::size_t i = 0; i < rooms.size(); ++i) {
            double w = rooms[i].width + (i == stretch ? end - sum : 0);
            double xb = x + w;
            std::string left_wall = i == 0 ? h.w_left : "";
            if (i > 0) {
                left_wall = row == 0 ? b.wall({x, h.y2}, {x, h.y3}, s.t_int)
                                     : b.wall({x, 0}, {x, h.y1}, s.t_int);
            }
            placed.push_back({rooms[i], x, xb, row == 0, left_wall});
            x = xb;
        }
    }
    return placed;
}

void finish_room(LevelBuilder& b, const ApartmentSpec& s, const Shell& h, const Placed& p,
                 std::mt19937_64& rng) {
    auto pick = [&](double a, double c) {
        return std::uniform_real_distribution<double>(a, c)(rng);
    };
    const double length = h.length, c = h.c, y1 = h.y1, y2 = h.y2, y3 = h.y3;
    bool corner = p.top && c > 0 && p.xb >= length - 1e-9;
    std::vector<Vec2> outline;
    if (p.top) {
        outline = {{p.xa, y2}, {p.xb, y2}};
        if (corner) {
            outline.push_back({length, y3 - c});
            outline.push_back({length - c, y3});
        } else {
            outline.push_back({p.xb, y3});
        }
        outline.push_back({p.xa, y3});
    } else {
        outline = {{p.xa, 0}, {p.xb, 0}, {p.xb, y1}, {p.xa, y1}};
    }
    b.room(p.spec.name, outline);
    if (p.spec.ceiling > 0) b.level().rooms.back().ceiling = LayoutCeiling::flat(p.spec.ceiling);
    double yc = p.top ? (y2 + y3) / 2 : y1 / 2;
    double xr = p.xa + 0.5 * (p.xb - p.xa);
    Vec2 inside(xr, yc);
    double door_w = p.spec.kind == "bathroom" ? 0.75 : 0.85;
    double room_w = p.xb - p.xa;
    double lo = p.xa + s.t_int + 0.15 + door_w / 2, hi = p.xb - s.t_int - 0.15 - door_w / 2;
    double door_x = hi > lo ? pick(lo, std::min(hi, lo + 0.6)) : 0.5 * (p.xa + p.xb);
    b.door(p.top ? h.w_corr_high : h.w_corr_low, {door_x, p.top ? y2 : y1}, door_w, true, inside);
    std::string outer = p.top ? h.w_top : h.w_bottom;
    double outer_hi = corner ? length - c : p.xb;
    Vec2 outer_mid((p.xa + outer_hi) / 2, p.top ? y3 : 0);
    double span = outer_hi - p.xa;
    if (p.spec.kind != "bathroom" && span > 1.6) {
        double sill = p.spec.kind == "kitchen" ? 1.05 : 0.9;
        b.window(outer, outer_mid, std::min(1.4, span - 1.0), sill, 2.1);
    }
    if (corner)
        b.window(h.w_oblique, {length - c / 2, y3 - c / 2}, std::min(0.9, c * 1.414 - 0.7), 0.9,
                 2.1);
    if (s.furnish) {
        double depth = p.top ? s.top_depth : s.bottom_depth;
        Vec2 side_point(p.xa, p.top ? y3 - 0.35 * depth : 0.35 * depth);
        std::mt19937_64 room_rng(rng());
        furnish_room(b, p.spec.kind, outer, outer_mid, p.side_wall, side_point, inside,
                     std::min(span, room_w), room_rng);
    }
}

}  // namespace

Layout corridor_apartment(const ApartmentSpec& s) {
    std::mt19937_64 rng(s.seed);
    Layout layout;
    layout.name = s.name;
    LayoutLevel level = make_level("Ground floor", 0, s.height);
    LevelBuilder b(level);
    Shell h = build_shell(b, s);
    for (const auto& p : place_rooms(b, s, h)) finish_room(b, s, h, p, rng);
    layout.levels.push_back(level);
    return layout;
}

Layout single_room_preset(const std::string& name, double w, double d, bool furnish) {
    double t = 0.15;
    BoxRoomLevel scene("Room", w, d, t, 2.6);
    LevelBuilder& b = scene.b;
    b.door(scene.ids[0], Vec2(std::min(1.0, w / 3), -t / 2), 0.85, false, scene.inside);
    b.window(scene.ids[2], Vec2(w / 2, d + t / 2), std::min(1.4, w - 1.0));
    if (w > 4) b.window(scene.ids[1], Vec2(w + t / 2, d / 2), std::min(1.2, d - 1.0));
    if (furnish) {
        b.free_standing(FurnitureKind::kTable, {1.2, 0.8, 0.75}, Vec2(w / 2, d / 2), 0);
        b.against(FurnitureKind::kCupboard, {1.0, 0.55, 1.9}, scene.ids[3], Vec2(-t / 2, d * 0.7),
                  scene.inside);
        if (w > 5)
            b.against(FurnitureKind::kSofa, {2.0, 0.9, 0.85}, scene.ids[2],
                      Vec2(w * 0.25, d + t / 2), scene.inside);
    }
    return scene.layout(name);
}

void RandomApartmentOptions::validate() const {
    if (rooms < 1 || rooms > 12) throw UsageError("sim", "", "--rooms", "expected 1 to 12 rooms");
}

Layout random_apartment(const RandomApartmentOptions& options) {
    options.validate();
    std::mt19937_64 rng(options.seed * 0x9e3779b97f4a7c15ULL + 17);
    auto pick = [&](double a, double b) {
        return std::uniform_real_distribution<double>(a, b)(rng);
    };
    ApartmentSpec s;
    s.name = "random-apartment-" + std::to_string(options.rooms) + "-seed-" +
             std::to_string(options.seed);
    s.seed = rng();
    s.furnish = options.furnish;
    s.t_ext = std::round(pick(0.18, 0.32) * 100) / 100;
    s.t_int = std::round(pick(0.08, 0.15) * 100) / 100;
    s.corridor = pick(1.2, 1.6);
    s.top_depth = pick(3.4, 4.6);
    s.bottom_depth = pick(2.8, 4.0);
    s.height = pick(2.45, 2.9);
    static const char* kKinds[] = {"living", "bedroom", "kitchen", "study", "bedroom"};
    static const char* kNames[] = {"Living room", "Bedroom", "Kitchen", "Study", "Bedroom"};
    int others = options.rooms - 1;
    if (options.rooms == 1) {
        Layout layout = single_room_preset(s.name, pick(2.8, 6.5), pick(2.5, 5.0), options.furnish);
        if (options.rotate)
            transform_layout(layout, pick(0, 360), Vec2(pick(-20, 20), pick(-20, 20)));
        return layout;
    }
    s.bottom.push_back({"Bathroom", "bathroom", pick(1.9, 2.6)});
    int in_top = (others + 1) / 2;
    for (int i = 0; i < others; ++i) {
        RoomSpec r{kNames[i % 5], kKinds[i % 5], pick(2.8, 4.8)};
        if (i >= 5) r.name += " " + std::to_string(i / 5 + 1);
        (i < in_top ? s.top : s.bottom).push_back(r);
    }
    if (options.allow_oblique && std::uniform_int_distribution<int>(0, 1)(rng) == 1) {
        double last = s.top.back().width;
        s.chamfer = std::min({pick(1.0, 1.8), last - 1.2, s.top_depth - 1.2});
        if (s.chamfer < 0.8) s.chamfer = 0;
    }
    Layout layout = corridor_apartment(s);
    layout.name = s.name;
    if (options.rotate) transform_layout(layout, pick(0, 360), Vec2(pick(-20, 20), pick(-20, 20)));
    validate_layout(layout, "random apartment");
    return layout;
}

}  // namespace floorscan::sim
