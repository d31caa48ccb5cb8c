#include "floorscan/sim/scene.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "floorscan/core/error.h"
#include "floorscan/core/geometry.h"
#include "floorscan/sim/scene_mesh.h"

namespace floorscan::sim {

double wall_height(const LayoutLevel& level, const LayoutWall& wall) {
    if (wall.height) return *wall.height;
    double h = level.ceiling_z - level.floor_z;
    for (const auto& room : level.rooms) {
        if (room.ceiling) h = std::max(h, room.ceiling->top());
    }
    return h;
}

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kOnLine = 1e-6;
// m above the floor: furniture hung higher (soffits, bulkheads) does not keep the walk away.
constexpr double kHeadHeight = 1.7;

Vec2 perp(const Vec2& v) { return {-v.y(), v.x()}; }
bool on_segment(const Vec2& p, const Vec2& a, const Vec2& b, double tol) {
    Vec2 ab = b - a;
    double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    return (a + t * ab - p).norm() <= tol;
}

// Where line p1 + s d1 meets line p2 + r d2, as s; NaN when parallel.
double line_meet(const Vec2& p1, const Vec2& d1, const Vec2& p2, const Vec2& d2) {
    double den = geometry::cross(d1, d2);
    if (std::abs(den) < 1e-9) return std::nan("");
    return geometry::cross(p2 - p1, d2) / den;
}

// One wall as built: centre line, unit direction, and how far each face runs (u from the start
// along the direction; the left face is on the +perp side).
struct WallFrame {
    Vec2 start, dir, normal;
    double length = 0, thickness = 0, height = 0;
    double left0 = 0, left1 = 0, right0 = 0, right1 = 0;
    Vec2 left(double u) const { return start + u * dir + 0.5 * thickness * normal; }
    Vec2 right(double u) const { return start + u * dir - 0.5 * thickness * normal; }
    Vec2 at(double u, double v) const { return start + u * dir + v * normal; }
};

struct Arm {
    Vec2 dir;
    double thickness;
    bool self;
};

// The face corners of a wall end at P, from the walls meeting there: each face runs until it meets
// the facing face of the angularly next wall, so that walls join without gaps at any angle.
// Returns the signed distances along `out` (the direction from P into the wall) at which the
// counter-clockwise and clockwise faces end.
std::pair<double, double> end_cut(const LayoutLevel& level, std::size_t self, const Vec2& p,
                                  const Vec2& out) {
    const LayoutWall& me = level.walls[self];
    std::vector<Arm> arms{{out, me.thickness, true}};
    for (std::size_t j = 0; j < level.walls.size(); ++j) {
        if (j == self) continue;
        const LayoutWall& w = level.walls[j];
        Vec2 d = (w.end - w.start).normalized();
        bool at_start = (w.start - p).norm() < kOnLine, at_end = (w.end - p).norm() < kOnLine;
        if (at_start) {
            arms.push_back({d, w.thickness, false});
        } else if (at_end) {
            arms.push_back({-d, w.thickness, false});
        } else if (on_segment(p, w.start, w.end, kOnLine)) {
            arms.push_back({d, w.thickness, false});
            arms.push_back({-d, w.thickness, false});
        }
    }
    if (arms.size() == 1) return {0.0, 0.0};
    auto angle = [&](const Vec2& d) {
        double a = std::atan2(geometry::cross(out, d), out.dot(d));
        return a <= 1e-12 ? a + 2 * kPi : a;  // (0, 2 pi]: counter-clockwise from `out`
    };
    const Arm* ccw = nullptr;
    const Arm* cw = nullptr;
    double best_ccw = 1e9, best_cw = -1e9;
    for (const Arm& a : arms) {
        if (a.self) continue;
        double ang = angle(a.dir);
        if (ang < best_ccw) best_ccw = ang, ccw = &a;
        if (ang > best_cw) best_cw = ang, cw = &a;
    }
    double half = 0.5 * me.thickness;
    double limit = 3 * me.thickness;
    auto cut = [&](double side, const Arm* other) {
        Vec2 p1 = p + side * half * perp(out);
        Vec2 p2 = p - side * 0.5 * other->thickness * perp(other->dir);
        double s = line_meet(p1, out, p2, other->dir);
        if (std::isnan(s)) return 0.0;
        return std::clamp(s, -limit, limit);
    };
    return {cut(+1, ccw), cut(-1, cw)};
}

class Builder {
public:
    explicit Builder(Scene& scene) : scene_(scene) {}

    void add_triangle(const Vec3& a, const Vec3& b, const Vec3& c, SurfaceKind kind,
                      std::uint32_t object) {
        scene_.triangles.push_back(Triangle{a, b, c, kind, object});
        scene_.bounds.extend(a);
        scene_.bounds.extend(b);
        scene_.bounds.extend(c);
    }

    // A vertical prism over a simple footprint polygon from z0 to z1.
    void add_prism(const std::vector<Vec2>& footprint, double z0, double z1, SurfaceKind kind,
                   std::uint32_t object) {
        if (z1 - z0 < 1e-9 || footprint.size() < 3) return;
        std::vector<Vec2> fp = footprint;
        if (geometry::polygon_area(fp) < 0) std::reverse(fp.begin(), fp.end());
        if (geometry::polygon_area(fp) < 1e-12) return;
        auto v3 = [](const Vec2& p, double z) { return Vec3(p.x(), p.y(), z); };
        for (const auto& t : geometry::triangulate_polygon(fp)) {
            add_triangle(v3(fp[t[0]], z0), v3(fp[t[1]], z0), v3(fp[t[2]], z0), kind, object);
            add_triangle(v3(fp[t[0]], z1), v3(fp[t[1]], z1), v3(fp[t[2]], z1), kind, object);
        }
        for (std::size_t i = 0, n = fp.size(); i < n; ++i) {
            const Vec2& a = fp[i];
            const Vec2& b = fp[(i + 1) % n];
            if ((b - a).norm() < 1e-9) continue;
            add_triangle(v3(a, z0), v3(b, z0), v3(b, z1), kind, object);
            add_triangle(v3(a, z0), v3(b, z1), v3(a, z1), kind, object);
        }
    }

    // An oriented box: centre (x, y), half sizes along `axis` and its perpendicular.
    void add_box(const Vec2& center, const Vec2& axis, double half_u, double half_v, double z0,
                 double z1, SurfaceKind kind, std::uint32_t object) {
        Vec2 n = perp(axis);
        add_prism({center - half_u * axis - half_v * n, center + half_u * axis - half_v * n,
                   center + half_u * axis + half_v * n, center - half_u * axis + half_v * n},
                  z0, z1, kind, object);
    }

private:
    Scene& scene_;
};

std::vector<WallFrame> wall_frames(const LayoutLevel& level) {
    std::vector<WallFrame> frames;
    for (std::size_t i = 0; i < level.walls.size(); ++i) {
        const LayoutWall& w = level.walls[i];
        WallFrame f;
        f.start = w.start;
        f.length = (w.end - w.start).norm();
        f.dir = (w.end - w.start) / f.length;
        f.normal = perp(f.dir);
        f.thickness = w.thickness;
        f.height = wall_height(level, w);
        auto [s_ccw, s_cw] = end_cut(level, i, w.start, f.dir);
        f.left0 = s_ccw;
        f.right0 = s_cw;
        auto [e_ccw, e_cw] = end_cut(level, i, w.end, -f.dir);
        // Seen from the end, counter-clockwise of the reversed direction is the wall's right face.
        f.right1 = f.length - e_ccw;
        f.left1 = f.length - e_cw;
        frames.push_back(f);
    }
    return frames;
}

void furniture_parts(Builder& b, const LayoutFurniture& f, const Vec2& c, double angle, double z0,
                     std::uint32_t id) {
    Vec2 ax(std::cos(angle), std::sin(angle));
    Vec2 ay = perp(ax);
    double sx = f.size.x(), sy = f.size.y(), sz = f.size.z();
    auto part = [&](double x, double y, double hx, double hy, double za, double zb) {
        b.add_box(c + x * ax + y * ay, ax, hx, hy, z0 + za, z0 + zb, SurfaceKind::kFurniture, id);
    };
    switch (f.kind) {
        case FurnitureKind::kBox:
        case FurnitureKind::kCupboard:
            part(0, 0, sx / 2, sy / 2, 0, sz);
            break;
        case FurnitureKind::kTable: {
            double top = std::min(0.04, sz / 4), leg = std::min({0.05, sx / 6, sy / 6});
            part(0, 0, sx / 2, sy / 2, sz - top, sz);
            for (int i : {-1, 1}) {
                for (int k : {-1, 1})
                    part(i * (sx / 2 - leg), k * (sy / 2 - leg), leg / 2, leg / 2, 0, sz - top);
            }
            break;
        }
        case FurnitureKind::kShelf: {
            double board = 0.02;
            part(-(sx / 2 - board / 2), 0, board / 2, sy / 2, 0, sz);
            part(sx / 2 - board / 2, 0, board / 2, sy / 2, 0, sz);
            part(0, sy / 2 - board / 2, sx / 2 - board, board / 2, 0, sz);
            int boards = f.shelves + 2;
            for (int i = 0; i < boards; ++i) {
                double z = (sz - board) * i / (boards - 1);
                part(0, -board / 2, sx / 2 - board, sy / 2 - board / 2, z, z + board);
            }
            break;
        }
        case FurnitureKind::kSofa: {
            double seat = std::min(0.45, sz * 0.55), back = std::min(0.22, sy / 3),
                   arm = std::min(0.2, sx / 6);
            part(0, -back / 2, sx / 2 - arm, sy / 2 - back / 2, 0, seat);
            part(0, sy / 2 - back / 2, sx / 2, back / 2, 0, sz);
            part(-(sx / 2 - arm / 2), -back / 2, arm / 2, sy / 2 - back / 2, 0,
                 std::min(sz, seat + 0.2));
            part(sx / 2 - arm / 2, -back / 2, arm / 2, sy / 2 - back / 2, 0,
                 std::min(sz, seat + 0.2));
            break;
        }
        case FurnitureKind::kBed: {
            double head = 0.06;
            part(0, -head / 2, sx / 2, sy / 2 - head / 2, 0, sz);
            part(0, sy / 2 - head / 2, sx / 2, head / 2, 0, std::max(sz + 0.1, 1.0));
            break;
        }
    }
}

}  // namespace

double SceneRoom::ceiling_height_at(const Vec2& p) const {
    if (!ceiling.sloped()) return ceiling.low;
    double a = ceiling.rise_direction_deg * kPi / 180.0;
    Vec2 d(std::cos(a), std::sin(a));
    double f = std::clamp((p - rise_origin).dot(d) / rise_span, 0.0, 1.0);
    if (ceiling.gable) f = 1 - std::abs(2 * f - 1);
    double h = ceiling.low + (ceiling.high - ceiling.low) * f;
    return ceiling.cap ? std::min(h, *ceiling.cap) : h;
}

std::vector<double> SceneRoom::ceiling_kinks() const {
    if (!ceiling.sloped()) return {};
    double a = ceiling.rise_direction_deg * kPi / 180.0;
    double lo = rise_origin.dot(Vec2(std::cos(a), std::sin(a)));
    std::vector<double> fractions;
    if (ceiling.gable) fractions.push_back(0.5);
    if (ceiling.cap) {
        double f = (*ceiling.cap - ceiling.low) / (ceiling.high - ceiling.low);
        fractions.push_back(ceiling.gable ? f / 2 : f);
        if (ceiling.gable) fractions.push_back(1 - f / 2);
    }
    std::vector<double> cuts;
    for (double f : fractions) cuts.push_back(lo + f * rise_span);
    return cuts;
}

std::vector<Vec2> interior_polygon(const LayoutLevel& level, const std::vector<Vec2>& outline_in,
                                   const std::string& source, const std::string& where) {
    std::vector<Vec2> outline = outline_in;
    bool reversed = geometry::polygon_area(outline) < 0;
    if (reversed) std::reverse(outline.begin(), outline.end());
    std::size_t n = outline.size();
    struct Edge {
        Vec2 p, d;
    };
    std::vector<Edge> edges;
    for (std::size_t k = 0; k < n; ++k) {
        const Vec2& a = outline[k];
        const Vec2& b = outline[(k + 1) % n];
        const LayoutWall* wall = nullptr;
        for (const auto& w : level.walls) {
            if (on_segment(a, w.start, w.end, kOnLine) && on_segment(b, w.start, w.end, kOnLine)) {
                wall = &w;
                break;
            }
        }
        if (!wall) {
            std::size_t original = reversed ? (2 * n - 2 - k) % n : k;
            throw FormatError(
                "sim", source, where + "[" + std::to_string(original) + "]",
                "the outline edge from this corner does not lie on a wall's centre line");
        }
        Vec2 d = (b - a).normalized();
        edges.push_back({a + 0.5 * wall->thickness * perp(d), d});
    }
    std::vector<Vec2> poly;
    for (std::size_t k = 0; k < n; ++k) {
        const Edge& prev = edges[(k + n - 1) % n];
        const Edge& cur = edges[k];
        double s = line_meet(prev.p, prev.d, cur.p, cur.d);
        if (std::isnan(s)) {
            // Collinear edges: a step where the wall thickness changes, else no corner at all.
            Vec2 a = prev.p + (outline[k] - prev.p).dot(prev.d) * prev.d;
            Vec2 b = cur.p;
            if ((a - b).norm() > 1e-9) {
                poly.push_back(a);
                poly.push_back(b);
            }
            continue;
        }
        poly.push_back(prev.p + s * prev.d);
    }
    return poly;
}

namespace {

// What building one level needs besides the layout.
struct LevelBuild {
    const Layout& layout;
    std::size_t li;
    const LayoutLevel& level;
    std::vector<WallFrame> frames;
    Eigen::AlignedBox2d extent;
    std::vector<std::vector<Vec2>> obstacles;  // walk keeps away: door leaves, furniture, stairs
};

void add_door_leaf(Builder& b, LevelBuild& c, const WallFrame& f, const LayoutOpening& o,
                   double a) {
    double z0 = c.level.floor_z;
    double s = o.leaf_side;
    double leaf = std::min(0.04, f.thickness - 0.03);
    auto door_id = static_cast<std::uint32_t>(&o - c.level.openings.data());
    if (o.open) {
        double reach = o.width - 0.01;
        Vec2 hinge = f.at(a, s * 0.5 * f.thickness);
        Vec2 centre = hinge + (0.02) * f.dir + s * (reach / 2) * f.normal;
        b.add_box(centre, f.dir, 0.02, reach / 2, z0 + 0.01, z0 + o.top - 0.005,
                  SurfaceKind::kDoorLeaf, door_id);
        c.obstacles.push_back({centre - 0.02 * f.dir - reach / 2 * f.normal,
                               centre + 0.02 * f.dir - reach / 2 * f.normal,
                               centre + 0.02 * f.dir + reach / 2 * f.normal,
                               centre - 0.02 * f.dir + reach / 2 * f.normal});
    } else {
        double v = s * (0.5 * f.thickness - 0.02 - leaf / 2);
        b.add_box(f.at(o.at, v), f.dir, o.width / 2 - 0.003, leaf / 2, z0 + 0.01,
                  z0 + o.top - 0.005, SurfaceKind::kDoorLeaf, door_id);
    }
}

// Wall pieces beside, below and above every opening; door leaves; walkable doorways.
void build_walls(Builder& b, Scene& scene, LevelBuild& c) {
    const LayoutLevel& level = c.level;
    double z0 = level.floor_z;
    for (std::size_t wi = 0; wi < c.frames.size(); ++wi) {
        const WallFrame& f = c.frames[wi];
        std::vector<const LayoutOpening*> cut;
        for (const auto& o : level.openings) {
            if (o.wall == level.walls[wi].id) cut.push_back(&o);
        }
        std::sort(cut.begin(), cut.end(), [](auto* a, auto* e) { return a->at < e->at; });
        auto id = static_cast<std::uint32_t>(wi);
        double u_left = f.left0, u_right = f.right0;
        for (const LayoutOpening* o : cut) {
            double a = o->at - o->width / 2, e = o->at + o->width / 2;
            b.add_prism({f.left(u_left), f.right(u_right), f.right(a), f.left(a)}, z0,
                        z0 + f.height, SurfaceKind::kWall, id);
            std::vector<Vec2> gap{f.left(a), f.right(a), f.right(e), f.left(e)};
            b.add_prism(gap, z0, z0 + o->bottom, SurfaceKind::kWall, id);
            b.add_prism(gap, z0 + o->top, z0 + f.height, SurfaceKind::kWall, id);
            u_left = u_right = e;
            if (o->kind == OpeningKind::kDoor) add_door_leaf(b, c, f, *o, a);
            // Closed doors cannot be walked through; they stay out of the walk.
            if (o->kind == OpeningKind::kOpening || (o->kind == OpeningKind::kDoor && o->open)) {
                SceneDoor door;
                door.level = c.li;
                door.center = f.at(o->at, 0);
                door.normal = f.normal;
                door.width = o->width;
                door.thickness = f.thickness;
                scene.doors.push_back(door);
            }
        }
        b.add_prism({f.left(u_left), f.right(u_right), f.right(f.right1), f.left(f.left1)}, z0,
                    z0 + f.height, SurfaceKind::kWall, id);
        for (double u : {f.left0, f.left1}) c.extent.extend(f.left(u));
        for (double u : {f.right0, f.right1}) c.extent.extend(f.right(u));
    }
}

// The floor under the whole level (rays through doorways meet it too); upper levels stand on a
// slab whose underside is hidden above the lower level's ceilings, cut where stairs come up and
// over double-height spaces.
void build_floor(Builder& b, LevelBuild& c) {
    const Eigen::AlignedBox2d& e = c.extent;
    std::vector<Vec2> slab{e.min(), Vec2(e.max().x(), e.min().y()), e.max(),
                           Vec2(e.min().x(), e.max().y())};
    double z0 = c.level.floor_z;
    auto v3 = [](const Vec2& p, double z) { return Vec3(p.x(), p.y(), z); };
    if (c.li == 0) {
        for (const auto& t : geometry::triangulate_polygon(slab))
            b.add_triangle(v3(slab[t[0]], z0), v3(slab[t[1]], z0), v3(slab[t[2]], z0),
                           SurfaceKind::kFloor, 0);
        return;
    }
    auto holes = floor_holes(c.layout, c.li);
    auto id = static_cast<std::uint32_t>(c.li);
    double z1 = z0 - c.level.slab_thickness;
    if (holes.empty()) {
        b.add_prism(slab, z1, z0, SurfaceKind::kSlab, id);
        return;
    }
    for (const auto& t : region_triangles(slab, holes, Vec2::UnitX(), {})) {
        b.add_triangle(v3(t[0], z0), v3(t[1], z0), v3(t[2], z0), SurfaceKind::kSlab, id);
        b.add_triangle(v3(t[0], z1), v3(t[1], z1), v3(t[2], z1), SurfaceKind::kSlab, id);
    }
    holes.push_back(slab);
    for (const auto& ring : holes) {
        for (std::size_t i = 0, n = ring.size(); i < n; ++i) {
            const Vec2& p = ring[i];
            const Vec2& q = ring[(i + 1) % n];
            b.add_triangle(v3(p, z1), v3(q, z1), v3(q, z0), SurfaceKind::kSlab, id);
            b.add_triangle(v3(p, z1), v3(q, z0), v3(p, z0), SurfaceKind::kSlab, id);
        }
    }
    c.obstacles.insert(c.obstacles.end(), holes.begin(), holes.end() - 1);
}

SceneRoom scene_room(const LevelBuild& c, std::size_t ri) {
    const LayoutLevel& level = c.level;
    const LayoutRoom& lr = level.rooms[ri];
    SceneRoom room;
    room.id = lr.id;
    room.name = lr.name;
    room.level = c.li;
    room.scanned = lr.scanned;
    std::string where = "levels[" + std::to_string(c.li) + "].rooms[" + std::to_string(ri) + "]";
    room.polygon = lr.outline.empty()
                       ? lr.polygon
                       : interior_polygon(level, lr.outline, "layout", where + ".outline");
    if (geometry::polygon_area(room.polygon) < 0)
        std::reverse(room.polygon.begin(), room.polygon.end());
    double flat = level.ceiling_z - level.floor_z;
    room.ceiling = lr.ceiling ? *lr.ceiling : LayoutCeiling::flat(flat);
    if (room.ceiling.sloped()) {
        double a = room.ceiling.rise_direction_deg * kPi / 180.0;
        Vec2 d(std::cos(a), std::sin(a));
        double lo = 1e300, hi = -1e300;
        for (const auto& p : room.polygon) {
            double s = p.dot(d);
            if (s < lo) lo = s, room.rise_origin = p;
            hi = std::max(hi, s);
        }
        room.rise_span = std::max(hi - lo, 1e-6);
    }
    return room;
}

// Room ceilings at their (flat, sloped or gabled) height, cut where the level above has holes
// that reach down to them.
void build_rooms(Builder& b, Scene& scene, const LevelBuild& c) {
    double z0 = c.level.floor_z;
    bool above = c.li + 1 < c.layout.levels.size();
    auto holes = above ? floor_holes(c.layout, c.li + 1) : std::vector<std::vector<Vec2>>{};
    for (std::size_t ri = 0; ri < c.level.rooms.size(); ++ri) {
        SceneRoom room = scene_room(c, ri);
        auto room_id = static_cast<std::uint32_t>(scene.rooms.size());
        bool cut =
            !holes.empty() && z0 + room.ceiling.top() < c.layout.levels[c.li + 1].floor_z - 1e-6;
        auto kinks = room.ceiling_kinks();
        auto lift = [&](const Vec2& p) {
            return Vec3(p.x(), p.y(), z0 + room.ceiling_height_at(p));
        };
        if (!cut && kinks.empty()) {
            for (const auto& t : geometry::triangulate_polygon(room.polygon))
                b.add_triangle(lift(room.polygon[t[0]]), lift(room.polygon[t[1]]),
                               lift(room.polygon[t[2]]), SurfaceKind::kCeiling, room_id);
        } else {
            double a = room.ceiling.rise_direction_deg * kPi / 180.0;
            Vec2 d(std::cos(a), std::sin(a));
            for (const auto& t :
                 region_triangles(room.polygon, cut ? holes : decltype(holes){}, d, kinks))
                b.add_triangle(lift(t[0]), lift(t[1]), lift(t[2]), SurfaceKind::kCeiling, room_id);
        }
        scene.rooms.push_back(std::move(room));
    }
}

void build_furniture(Builder& b, LevelBuild& c, std::uint32_t& furniture_id) {
    double z0 = c.level.floor_z;
    std::map<std::string, std::size_t> wall_index;
    for (std::size_t i = 0; i < c.level.walls.size(); ++i) wall_index[c.level.walls[i].id] = i;
    for (const auto& f : c.level.furniture) {
        Vec2 center = f.center;
        double angle = f.rotation_deg * kPi / 180.0;
        if (!f.wall.empty()) {
            const WallFrame& w = c.frames[wall_index.at(f.wall)];
            Vec2 n = f.side * w.normal;
            center = w.at(f.at, f.side * 0.5 * w.thickness) + n * (f.size.y() / 2 + 0.005);
            Vec2 back = -n;
            angle = std::atan2(-back.x(), back.y());
        }
        furniture_parts(b, f, center, angle, z0 + f.elevation, furniture_id++);
        // Things hung above head height (soffits, bulkheads) leave the floor free.
        if (f.elevation > kHeadHeight) continue;
        Vec2 ax(std::cos(angle), std::sin(angle));
        Vec2 ay = perp(ax);
        double hx = f.size.x() / 2, hy = f.size.y() / 2;
        c.obstacles.push_back({center - hx * ax - hy * ay, center + hx * ax - hy * ay,
                               center + hx * ax + hy * ay, center - hx * ax + hy * ay});
    }
}

// Solid steps, each a box from the floor to its tread.
void build_stairs(Builder& b, LevelBuild& c) {
    double z0 = c.level.floor_z;
    for (std::size_t si = 0; si < c.level.stairs.size(); ++si) {
        const LayoutStair& st = c.level.stairs[si];
        double rise = st.rise ? *st.rise : c.layout.levels[c.li + 1].floor_z - z0;
        double a = st.direction_deg * kPi / 180.0;
        Vec2 d(std::cos(a), std::sin(a));
        double tread = st.length / st.steps;
        for (int k = 0; k < st.steps; ++k) {
            Vec2 centre = st.start + (k + 0.5) * tread * d;
            b.add_box(centre, d, tread / 2, st.width / 2, z0, z0 + (k + 1) * rise / st.steps,
                      SurfaceKind::kStair, static_cast<std::uint32_t>(si));
        }
        c.obstacles.push_back(st.footprint());
    }
}

void link_doors(Scene& scene) {
    for (auto& door : scene.doors) {
        double reach = 0.5 * door.thickness + 0.25;
        for (std::size_t r = 0; r < scene.rooms.size(); ++r) {
            if (scene.rooms[r].level != door.level) continue;
            if (geometry::point_in_polygon(door.center + reach * door.normal,
                                           scene.rooms[r].polygon))
                door.room_left = static_cast<int>(r);
            if (geometry::point_in_polygon(door.center - reach * door.normal,
                                           scene.rooms[r].polygon))
                door.room_right = static_cast<int>(r);
        }
    }
}

}  // namespace

Scene build_scene(const Layout& layout) {
    Scene scene;
    Builder b(scene);
    std::uint32_t furniture_id = 0;
    for (std::size_t li = 0; li < layout.levels.size(); ++li) {
        LevelBuild c{layout, li, layout.levels[li], wall_frames(layout.levels[li]), {}, {}};
        scene.level_floor_z.push_back(c.level.floor_z);
        build_walls(b, scene, c);
        build_floor(b, c);
        build_rooms(b, scene, c);
        build_furniture(b, c, furniture_id);
        build_stairs(b, c);
        scene.obstacles.push_back(std::move(c.obstacles));
    }
    link_doors(scene);
    scene.bvh = Bvh(scene.triangles);
    return scene;
}

}  // namespace floorscan::sim
