#include "floorscan/sim/presets.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>

#include "floorscan/core/error.h"

namespace floorscan::sim {

namespace {

constexpr double kPi = 3.14159265358979323846;

double cross2(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

using Quad = std::vector<Vec2>;

// Separating-axis test for two convex polygons.
bool overlap(const Quad& a, const Quad& b) {
    for (const Quad* p : {&a, &b}) {
        for (std::size_t i = 0; i < p->size(); ++i) {
            Vec2 e = (*p)[(i + 1) % p->size()] - (*p)[i];
            Vec2 axis(-e.y(), e.x());
            double amin = 1e300, amax = -1e300, bmin = 1e300, bmax = -1e300;
            for (const auto& v : a)
                amin = std::min(amin, v.dot(axis)), amax = std::max(amax, v.dot(axis));
            for (const auto& v : b)
                bmin = std::min(bmin, v.dot(axis)), bmax = std::max(bmax, v.dot(axis));
            if (amax <= bmin || bmax <= amin) return false;
        }
    }
    return true;
}

Quad rect(const Vec2& c, const Vec2& ax, double hx, double hy) {
    Vec2 ay(-ax.y(), ax.x());
    return {c - hx * ax - hy * ay, c + hx * ax - hy * ay, c + hx * ax + hy * ay,
            c - hx * ax + hy * ay};
}

// Adds walls, rooms, openings and furniture to one level, keeping furniture clear of doors and of
// each other.
class LevelBuilder {
public:
    explicit LevelBuilder(LayoutLevel& level) : level_(level) {}

    std::string wall(const Vec2& a, const Vec2& b, double thickness) {
        LayoutWall w;
        w.id = "w" + std::to_string(level_.walls.size());
        w.start = a;
        w.end = b;
        w.thickness = thickness;
        level_.walls.push_back(w);
        return w.id;
    }

    void room(const std::string& name, const std::vector<Vec2>& outline) {
        LayoutRoom r;
        r.id = "r" + std::to_string(level_.rooms.size());
        r.name = name;
        r.outline = outline;
        level_.rooms.push_back(r);
    }

    // A door centred at `at_point` (on the wall's centre line); its leaf opens toward `toward`.
    void door(const std::string& wall_id, const Vec2& at_point, double width, bool open,
              const Vec2& toward) {
        const LayoutWall& w = find(wall_id);
        LayoutOpening o;
        o.id = "d" + std::to_string(level_.openings.size());
        o.kind = OpeningKind::kDoor;
        o.wall = wall_id;
        o.at = along(w, at_point);
        o.width = width;
        o.bottom = 0;
        o.top = 2.05;
        o.open = open;
        o.leaf_side = side(w, toward);
        level_.openings.push_back(o);
        // Keep a swing zone clear on both sides of the doorway.
        Vec2 d = (w.end - w.start).normalized();
        Vec2 c = w.start + o.at * d;
        occupied_.push_back(rect(c, d, width / 2 + 0.15, 1.1));
    }

    void window(const std::string& wall_id, const Vec2& at_point, double width, double bottom = 0.9,
                double top = 2.1) {
        const LayoutWall& w = find(wall_id);
        LayoutOpening o;
        o.id = "win" + std::to_string(level_.openings.size());
        o.kind = OpeningKind::kWindow;
        o.wall = wall_id;
        o.at = along(w, at_point);
        o.width = width;
        o.bottom = bottom;
        o.top = top;
        level_.openings.push_back(o);
    }

    // Furniture with its back against a wall, centred at `at_point`, standing on `toward`'s side.
    bool against(FurnitureKind kind, const Eigen::Vector3d& size, const std::string& wall_id,
                 const Vec2& at_point, const Vec2& toward) {
        const LayoutWall& w = find(wall_id);
        LayoutFurniture f;
        f.kind = kind;
        f.size = size;
        f.wall = wall_id;
        f.at = along(w, at_point);
        f.side = side(w, toward);
        Vec2 d = (w.end - w.start).normalized();
        Vec2 n = f.side * Vec2(-d.y(), d.x());
        double len = (w.end - w.start).norm();
        if (f.at - size.x() / 2 < w.thickness || f.at + size.x() / 2 > len - w.thickness)
            return false;
        Vec2 c = w.start + f.at * d + n * (0.5 * w.thickness + size.y() / 2 + 0.005);
        return claim(rect(c, d, size.x() / 2, size.y() / 2), f);
    }

    bool free_standing(FurnitureKind kind, const Eigen::Vector3d& size, const Vec2& center,
                       double rotation_deg) {
        LayoutFurniture f;
        f.kind = kind;
        f.size = size;
        f.center = center;
        f.rotation_deg = rotation_deg;
        double a = rotation_deg * kPi / 180;
        return claim(rect(center, Vec2(std::cos(a), std::sin(a)), size.x() / 2, size.y() / 2), f);
    }

    LayoutLevel& level() { return level_; }

private:
    const LayoutWall& find(const std::string& id) const {
        for (const auto& w : level_.walls) {
            if (w.id == id) return w;
        }
        throw ProcessingError("sim", "", "", "preset refers to a missing wall " + id);
    }
    static double along(const LayoutWall& w, const Vec2& p) {
        return (p - w.start).dot((w.end - w.start).normalized());
    }
    static double side(const LayoutWall& w, const Vec2& p) {
        return cross2(w.end - w.start, p - w.start) >= 0 ? 1 : -1;
    }

    bool claim(const Quad& footprint, const LayoutFurniture& f) {
        Quad padded = footprint;
        for (const auto& q : occupied_) {
            if (overlap(q, padded)) return false;
        }
        occupied_.push_back(footprint);
        level_.furniture.push_back(f);
        return true;
    }

    LayoutLevel& level_;
    std::vector<Quad> occupied_;
};

LayoutLevel make_level(const std::string& name, double floor_z, double ceiling_z) {
    LayoutLevel level;
    level.name = name;
    level.floor_z = floor_z;
    level.ceiling_z = ceiling_z;
    return level;
}

// A room with the given interior size, its inner corner at the origin; returns the wall ids
// (bottom, right, top, left, counter-clockwise).
std::vector<std::string> box_room(LevelBuilder& b, const std::string& name, double w, double d,
                                  double t) {
    double h = t / 2;
    Vec2 c0(-h, -h), c1(w + h, -h), c2(w + h, d + h), c3(-h, d + h);
    std::vector<std::string> ids{b.wall(c0, c1, t), b.wall(c1, c2, t), b.wall(c2, c3, t),
                                 b.wall(c3, c0, t)};
    b.room(name, {c0, c1, c2, c3});
    return ids;
}

Layout single_room_preset(const std::string& name, double w, double d, bool furnish) {
    Layout layout;
    layout.name = name;
    LayoutLevel level = make_level("Ground floor", 0, 2.6);
    LevelBuilder b(level);
    double t = 0.15;
    auto ids = box_room(b, "Room", w, d, t);
    Vec2 inside(w / 2, d / 2);
    b.door(ids[0], Vec2(std::min(1.0, w / 3), -t / 2), 0.85, false, inside);
    b.window(ids[2], Vec2(w / 2, d + t / 2), std::min(1.4, w - 1.0));
    if (w > 4) b.window(ids[1], Vec2(w + t / 2, d / 2), std::min(1.2, d - 1.0));
    if (furnish) {
        b.free_standing(FurnitureKind::kTable, {1.2, 0.8, 0.75}, Vec2(w / 2, d / 2), 0);
        b.against(FurnitureKind::kCupboard, {1.0, 0.55, 1.9}, ids[3], Vec2(-t / 2, d * 0.7),
                  inside);
        if (w > 5)
            b.against(FurnitureKind::kSofa, {2.0, 0.9, 0.85}, ids[2], Vec2(w * 0.25, d + t / 2),
                      inside);
    }
    layout.levels.push_back(level);
    return layout;
}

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

struct RoomSpec {
    std::string name;
    std::string kind;    // living, bedroom, kitchen, bathroom, study
    double width;        // centre-line width along the corridor, m
    double ceiling = 0;  // > 0: a lowered flat ceiling, m above the floor
};

struct ApartmentSpec {
    std::string name;
    std::vector<RoomSpec> top, bottom;
    double top_depth = 4.0, bottom_depth = 3.6;  // centre-line depths, m
    double corridor = 1.4;                       // centre-line width, m
    double t_ext = 0.25, t_int = 0.12;
    double height = 2.6;
    double chamfer = 0;  // > 0: a 45 degree wall across the top-right corner, legs of this length
    bool furnish = true;
    std::uint64_t seed = 1;
};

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

// Rooms in two rows along a corridor (all coordinates on wall centre lines; x along the corridor).
Layout corridor_apartment(const ApartmentSpec& s) {
    std::mt19937_64 rng(s.seed);
    auto pick = [&](double a, double b) {
        return std::uniform_real_distribution<double>(a, b)(rng);
    };
    Layout layout;
    layout.name = s.name;
    LayoutLevel level = make_level("Ground floor", 0, s.height);
    LevelBuilder b(level);
    double top_sum = 0, bottom_sum = 0;
    for (const auto& r : s.top) top_sum += r.width;
    for (const auto& r : s.bottom) bottom_sum += r.width;
    double length = std::max(top_sum, bottom_sum);
    // A row shorter by less than 0.8 m stretches its widest room that is not a bathroom; a longer
    // gap is left to the corridor, which then turns into an L.
    auto row_end = [&](double sum) { return length - sum < 0.8 ? length : sum; };
    double top_end = row_end(top_sum), bottom_end = row_end(bottom_sum);
    double y1 = s.bottom_depth, y2 = y1 + s.corridor, y3 = y2 + s.top_depth;
    double c = top_end >= length ? s.chamfer : 0;
    std::string w_bottom = b.wall({0, 0}, {length, 0}, s.t_ext);
    std::string w_right = b.wall({length, 0}, {length, y3 - c}, s.t_ext);
    std::string w_oblique = c > 0 ? b.wall({length, y3 - c}, {length - c, y3}, s.t_ext) : "";
    std::string w_top = b.wall({length - c, y3}, {0, y3}, s.t_ext);
    std::string w_left = b.wall({0, y3}, {0, 0}, s.t_ext);
    std::string w_corr_low = b.wall({0, y1}, {bottom_end, y1}, s.t_int);
    std::string w_corr_high = b.wall({0, y2}, {top_end, y2}, s.t_int);
    std::vector<Vec2> corridor{{0, y1}};
    if (bottom_end < length) {
        corridor.insert(corridor.end(), {{bottom_end, y1}, {bottom_end, 0}, {length, 0}});
        b.wall({bottom_end, 0}, {bottom_end, y1}, s.t_int);
    } else {
        corridor.push_back({length, y1});
    }
    if (top_end < length) {
        corridor.insert(corridor.end(), {{length, y3}, {top_end, y3}, {top_end, y2}});
        b.wall({top_end, y2}, {top_end, y3}, s.t_int);
    } else {
        corridor.push_back({length, y2});
    }
    corridor.push_back({0, y2});
    b.room("Corridor", corridor);
    b.door(w_left, {0, (y1 + y2) / 2}, 0.9, false, {1, (y1 + y2) / 2});

    struct Placed {
        RoomSpec spec;
        double xa, xb;
        bool top;
        std::string side_wall;
    };
    std::vector<Placed> placed;
    for (int row = 0; row < 2; ++row) {
        const auto& rooms = row == 0 ? s.top : s.bottom;
        double sum = row == 0 ? top_sum : bottom_sum;
        double end = row == 0 ? top_end : bottom_end;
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
            std::string left_wall = i == 0 ? w_left : "";
            if (i > 0) {
                left_wall =
                    row == 0 ? b.wall({x, y2}, {x, y3}, s.t_int) : b.wall({x, 0}, {x, y1}, s.t_int);
            }
            placed.push_back({rooms[i], x, xb, row == 0, left_wall});
            x = xb;
        }
    }
    for (const auto& p : placed) {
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
        if (p.spec.ceiling > 0)
            b.level().rooms.back().ceiling = LayoutCeiling{p.spec.ceiling, p.spec.ceiling, 0};
        double yc = p.top ? (y2 + y3) / 2 : y1 / 2;
        double xr = p.xa + 0.5 * (p.xb - p.xa);
        Vec2 inside(xr, yc);
        double door_w = p.spec.kind == "bathroom" ? 0.75 : 0.85;
        double room_w = p.xb - p.xa;
        double lo = p.xa + s.t_int + 0.15 + door_w / 2, hi = p.xb - s.t_int - 0.15 - door_w / 2;
        double door_x = hi > lo ? pick(lo, std::min(hi, lo + 0.6)) : 0.5 * (p.xa + p.xb);
        b.door(p.top ? w_corr_high : w_corr_low, {door_x, p.top ? y2 : y1}, door_w, true, inside);
        std::string outer = p.top ? w_top : w_bottom;
        double outer_hi = corner ? length - c : p.xb;
        Vec2 outer_mid((p.xa + outer_hi) / 2, p.top ? y3 : 0);
        double span = outer_hi - p.xa;
        if (p.spec.kind != "bathroom" && span > 1.6) {
            double sill = p.spec.kind == "kitchen" ? 1.05 : 0.9;
            b.window(outer, outer_mid, std::min(1.4, span - 1.0), sill, 2.1);
        }
        if (corner)
            b.window(w_oblique, {length - c / 2, y3 - c / 2}, std::min(0.9, c * 1.414 - 0.7), 0.9,
                     2.1);
        if (s.furnish) {
            double depth = p.top ? s.top_depth : s.bottom_depth;
            Vec2 side_point(p.xa, p.top ? y3 - 0.35 * depth : 0.35 * depth);
            std::mt19937_64 room_rng(rng());
            furnish_room(b, p.spec.kind, outer, outer_mid, p.side_wall, side_point, inside,
                         std::min(span, room_w), room_rng);
        }
    }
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
    Layout layout;
    layout.name = "cluttered-room";
    LayoutLevel level = make_level("Ground floor", 0, 2.6);
    LevelBuilder b(level);
    double w = 5.0, d = 4.0, t = 0.15;
    auto ids = box_room(b, "Room", w, d, t);
    Vec2 in(w / 2, d / 2);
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
    layout.levels.push_back(level);
    return layout;
}

Layout corridor_preset() {
    Layout layout;
    layout.name = "corridor";
    LayoutLevel level = make_level("Ground floor", 0, 2.7);
    LevelBuilder b(level);
    auto ids = box_room(b, "Corridor", 10.0, 1.6, 0.2);
    Vec2 in(5, 0.8);
    for (double x : {1.5, 4.5, 7.5}) b.door(ids[0], {x, -0.1}, 0.9, false, in);
    for (double x : {3.0, 6.0, 9.0}) b.door(ids[2], {x, 1.7}, 0.9, false, in);
    b.window(ids[1], {10.1, 0.8}, 0.8);
    layout.levels.push_back(level);
    return layout;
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
    {
        s.bottom.push_back({"Bathroom", "bathroom", pick(1.9, 2.6)});
        int in_top = (others + 1) / 2;
        for (int i = 0; i < others; ++i) {
            RoomSpec r{kNames[i % 5], kKinds[i % 5], pick(2.8, 4.8)};
            if (i >= 5) r.name += " " + std::to_string(i / 5 + 1);
            (i < in_top ? s.top : s.bottom).push_back(r);
        }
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
