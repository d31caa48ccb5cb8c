#include "floorscan/sim/builder.h"

#include <algorithm>
#include <cmath>

#include "floorscan/core/error.h"
#include "floorscan/core/geometry.h"

namespace floorscan::sim {

namespace {
constexpr double kPi = 3.14159265358979323846;
}  // namespace

Quad rect(const Vec2& c, const Vec2& ax, double hx, double hy) {
    Vec2 ay(-ax.y(), ax.x());
    return {c - hx * ax - hy * ay, c + hx * ax - hy * ay, c + hx * ax + hy * ay,
            c - hx * ax + hy * ay};
}

bool convex_overlap(const Quad& a, const Quad& b) {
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

std::string LevelBuilder::wall(const Vec2& a, const Vec2& b, double thickness) {
    LayoutWall w;
    w.id = "w" + std::to_string(level_.walls.size());
    w.start = a;
    w.end = b;
    w.thickness = thickness;
    level_.walls.push_back(w);
    return w.id;
}

void LevelBuilder::room(const std::string& name, const std::vector<Vec2>& outline) {
    LayoutRoom r;
    r.id = "r" + std::to_string(level_.rooms.size());
    r.name = name;
    r.outline = outline;
    level_.rooms.push_back(r);
}

LayoutOpening& LevelBuilder::add_opening(OpeningKind kind, const char* id_prefix,
                                         const std::string& wall_id, const Vec2& at_point,
                                         double width, double bottom, double top) {
    LayoutOpening o;
    o.id = id_prefix + std::to_string(level_.openings.size());
    o.kind = kind;
    o.wall = wall_id;
    o.at = along(find(wall_id), at_point);
    o.width = width;
    o.bottom = bottom;
    o.top = top;
    level_.openings.push_back(o);
    return level_.openings.back();
}

// Keeps a swing zone clear on both sides of a doorway.
void LevelBuilder::keep_clear(const LayoutOpening& o) {
    const LayoutWall& w = find(o.wall);
    Vec2 d = (w.end - w.start).normalized();
    occupied_.push_back({rect(w.start + o.at * d, d, o.width / 2 + 0.15, 1.1), 0, o.top});
}

void LevelBuilder::door(const std::string& wall_id, const Vec2& at_point, double width, bool open,
                        const Vec2& toward) {
    LayoutOpening& o = add_opening(OpeningKind::kDoor, "d", wall_id, at_point, width, 0, 2.05);
    o.open = open;
    o.leaf_side = side(find(wall_id), toward);
    keep_clear(o);
}

void LevelBuilder::window(const std::string& wall_id, const Vec2& at_point, double width,
                          double bottom, double top) {
    add_opening(OpeningKind::kWindow, "win", wall_id, at_point, width, bottom, top);
}

void LevelBuilder::opening(const std::string& wall_id, const Vec2& at_point, double width,
                           double top) {
    keep_clear(add_opening(OpeningKind::kOpening, "op", wall_id, at_point, width, 0, top));
}

bool LevelBuilder::against(FurnitureKind kind, const Eigen::Vector3d& size,
                           const std::string& wall_id, const Vec2& at_point, const Vec2& toward,
                           double elevation) {
    const LayoutWall& w = find(wall_id);
    LayoutFurniture f;
    f.kind = kind;
    f.size = size;
    f.wall = wall_id;
    f.at = along(w, at_point);
    f.side = side(w, toward);
    f.elevation = elevation;
    Vec2 d = (w.end - w.start).normalized();
    Vec2 n = f.side * Vec2(-d.y(), d.x());
    double len = (w.end - w.start).norm();
    if (f.at - size.x() / 2 < w.thickness || f.at + size.x() / 2 > len - w.thickness) return false;
    Vec2 c = w.start + f.at * d + n * (0.5 * w.thickness + size.y() / 2 + 0.005);
    return claim(rect(c, d, size.x() / 2, size.y() / 2), f);
}

bool LevelBuilder::free_standing(FurnitureKind kind, const Eigen::Vector3d& size,
                                 const Vec2& center, double rotation_deg, double elevation) {
    LayoutFurniture f;
    f.kind = kind;
    f.size = size;
    f.center = center;
    f.rotation_deg = rotation_deg;
    f.elevation = elevation;
    double a = rotation_deg * kPi / 180;
    return claim(rect(center, Vec2(std::cos(a), std::sin(a)), size.x() / 2, size.y() / 2), f);
}

const LayoutWall& LevelBuilder::find(const std::string& id) const {
    for (const auto& w : level_.walls) {
        if (w.id == id) return w;
    }
    throw ProcessingError("sim", "", "", "layout refers to a missing wall " + id);
}

double LevelBuilder::along(const LayoutWall& w, const Vec2& p) {
    return (p - w.start).dot((w.end - w.start).normalized());
}

double LevelBuilder::side(const LayoutWall& w, const Vec2& p) {
    return geometry::cross(w.end - w.start, p - w.start) >= 0 ? 1 : -1;
}

bool LevelBuilder::claim(const Quad& footprint, const LayoutFurniture& f) {
    double z0 = f.elevation, z1 = f.elevation + f.size.z();
    for (const auto& q : occupied_) {
        if (z0 < q.z1 && q.z0 < z1 && convex_overlap(q.footprint, footprint)) return false;
    }
    occupied_.push_back({footprint, z0, z1});
    level_.furniture.push_back(f);
    return true;
}

LayoutLevel make_level(const std::string& name, double floor_z, double ceiling_z) {
    LayoutLevel level;
    level.name = name;
    level.floor_z = floor_z;
    level.ceiling_z = ceiling_z;
    return level;
}

std::vector<std::string> box_room(LevelBuilder& b, const std::string& name, double w, double d,
                                  double t) {
    double h = t / 2;
    Vec2 c0(-h, -h), c1(w + h, -h), c2(w + h, d + h), c3(-h, d + h);
    std::vector<std::string> ids{b.wall(c0, c1, t), b.wall(c1, c2, t), b.wall(c2, c3, t),
                                 b.wall(c3, c0, t)};
    b.room(name, {c0, c1, c2, c3});
    return ids;
}

BoxRoomLevel::BoxRoomLevel(const std::string& room, double w, double d, double t, double ceiling_z)
    : level(make_level("Ground floor", 0, ceiling_z)),
      b(level),
      ids(box_room(b, room, w, d, t)),
      inside(w / 2, d / 2) {}

Layout BoxRoomLevel::layout(const std::string& name) const {
    Layout out;
    out.name = name;
    out.levels.push_back(level);
    return out;
}

}  // namespace floorscan::sim
