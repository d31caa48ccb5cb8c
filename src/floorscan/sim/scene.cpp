#include "floorscan/sim/scene.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "floorscan/core/error.h"

namespace floorscan::sim {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kOnLine = 1e-6;

Vec2 perp(const Vec2& v) { return {-v.y(), v.x()}; }
double cross2(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

double signed_area(const std::vector<Vec2>& poly) {
    double a = 0;
    for (std::size_t i = 0, n = poly.size(); i < n; ++i) a += cross2(poly[i], poly[(i + 1) % n]);
    return 0.5 * a;
}

bool on_segment(const Vec2& p, const Vec2& a, const Vec2& b, double tol) {
    Vec2 ab = b - a;
    double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    return (a + t * ab - p).norm() <= tol;
}

// Where line p1 + s d1 meets line p2 + r d2, as s; NaN when parallel.
double line_meet(const Vec2& p1, const Vec2& d1, const Vec2& p2, const Vec2& d2) {
    double den = cross2(d1, d2);
    if (std::abs(den) < 1e-9) return std::nan("");
    return cross2(p2 - p1, d2) / den;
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
        double a = std::atan2(cross2(out, d), out.dot(d));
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
        if (signed_area(fp) < 0) std::reverse(fp.begin(), fp.end());
        if (signed_area(fp) < 1e-12) return;
        auto v3 = [](const Vec2& p, double z) { return Vec3(p.x(), p.y(), z); };
        for (const auto& t : triangulate_polygon(fp)) {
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

double wall_height(const LayoutLevel& level, const LayoutWall& wall) {
    if (wall.height) return *wall.height;
    double h = level.ceiling_z - level.floor_z;
    for (const auto& room : level.rooms) {
        if (room.ceiling) h = std::max(h, room.ceiling->high);
    }
    return h;
}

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
    return ceiling.low + (ceiling.high - ceiling.low) * f;
}

bool point_in_polygon(const std::vector<Vec2>& poly, const Vec2& p) {
    bool inside = false;
    for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
        const Vec2& a = poly[i];
        const Vec2& b = poly[j];
        if ((a.y() > p.y()) != (b.y() > p.y()) &&
            p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x()) {
            inside = !inside;
        }
    }
    return inside;
}

std::vector<std::array<std::size_t, 3>> triangulate_polygon(const std::vector<Vec2>& polygon) {
    std::vector<std::array<std::size_t, 3>> out;
    std::vector<std::size_t> idx(polygon.size());
    for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = i;
    if (signed_area(polygon) < 0) std::reverse(idx.begin(), idx.end());
    std::size_t guard = 0;
    while (idx.size() > 3 && guard++ < 10 * polygon.size() * polygon.size()) {
        bool clipped = false;
        for (std::size_t k = 0, n = idx.size(); k < n; ++k) {
            std::size_t ia = idx[(k + n - 1) % n], ib = idx[k], ic = idx[(k + 1) % n];
            const Vec2 &a = polygon[ia], &b = polygon[ib], &c = polygon[ic];
            double turn = cross2(b - a, c - b);
            if (turn <= 1e-14) {
                if (std::abs(turn) <= 1e-14 && (c - a).norm() > 0) {
                    idx.erase(idx.begin() + k);  // collinear corner: drop it
                    clipped = true;
                    break;
                }
                continue;
            }
            bool ear = true;
            for (std::size_t m : idx) {
                if (m == ia || m == ib || m == ic) continue;
                const Vec2& p = polygon[m];
                if (cross2(b - a, p - a) >= -1e-14 && cross2(c - b, p - b) >= -1e-14 &&
                    cross2(a - c, p - c) >= -1e-14) {
                    ear = false;
                    break;
                }
            }
            if (!ear) continue;
            out.push_back({ia, ib, ic});
            idx.erase(idx.begin() + k);
            clipped = true;
            break;
        }
        if (!clipped) break;
    }
    if (idx.size() == 3) out.push_back({idx[0], idx[1], idx[2]});
    return out;
}

std::vector<Vec2> interior_polygon(const LayoutLevel& level, const std::vector<Vec2>& outline_in,
                                   const std::string& source, const std::string& where) {
    std::vector<Vec2> outline = outline_in;
    bool reversed = signed_area(outline) < 0;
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

Scene build_scene(const Layout& layout) {
    Scene scene;
    Builder b(scene);
    std::uint32_t furniture_id = 0;
    for (std::size_t li = 0; li < layout.levels.size(); ++li) {
        const LayoutLevel& level = layout.levels[li];
        std::string where = "levels[" + std::to_string(li) + "]";
        double z0 = level.floor_z;
        scene.level_floor_z.push_back(z0);
        auto frames = wall_frames(level);
        std::map<std::string, std::size_t> wall_index;
        for (std::size_t i = 0; i < level.walls.size(); ++i) wall_index[level.walls[i].id] = i;

        Eigen::AlignedBox2d extent;
        std::vector<std::vector<Vec2>> leaves;
        for (std::size_t wi = 0; wi < frames.size(); ++wi) {
            const WallFrame& f = frames[wi];
            std::vector<std::pair<double, double>> gaps;
            std::vector<const LayoutOpening*> cut;
            for (const auto& o : level.openings) {
                if (o.wall == level.walls[wi].id) cut.push_back(&o);
            }
            std::sort(cut.begin(), cut.end(), [](auto* a, auto* c) { return a->at < c->at; });
            auto id = static_cast<std::uint32_t>(wi);
            double u_left = f.left0, u_right = f.right0;
            for (const LayoutOpening* o : cut) {
                double a = o->at - o->width / 2, c = o->at + o->width / 2;
                b.add_prism({f.left(u_left), f.right(u_right), f.right(a), f.left(a)}, z0,
                            z0 + f.height, SurfaceKind::kWall, id);
                std::vector<Vec2> gap{f.left(a), f.right(a), f.right(c), f.left(c)};
                b.add_prism(gap, z0, z0 + o->bottom, SurfaceKind::kWall, id);
                b.add_prism(gap, z0 + o->top, z0 + f.height, SurfaceKind::kWall, id);
                u_left = u_right = c;
                if (o->kind == OpeningKind::kDoor) {
                    double s = o->leaf_side;
                    double leaf = std::min(0.04, f.thickness - 0.03);
                    auto door_id = static_cast<std::uint32_t>(&*o - level.openings.data());
                    if (o->open) {
                        double reach = o->width - 0.01;
                        Vec2 hinge = f.at(a, s * 0.5 * f.thickness);
                        Vec2 centre = hinge + (0.02) * f.dir + s * (reach / 2) * f.normal;
                        b.add_box(centre, f.dir, 0.02, reach / 2, z0 + 0.01, z0 + o->top - 0.005,
                                  SurfaceKind::kDoorLeaf, door_id);
                        leaves.push_back({centre - 0.02 * f.dir - reach / 2 * f.normal,
                                          centre + 0.02 * f.dir - reach / 2 * f.normal,
                                          centre + 0.02 * f.dir + reach / 2 * f.normal,
                                          centre - 0.02 * f.dir + reach / 2 * f.normal});
                    } else {
                        double v = s * (0.5 * f.thickness - 0.02 - leaf / 2);
                        b.add_box(f.at(o->at, v), f.dir, o->width / 2 - 0.003, leaf / 2, z0 + 0.01,
                                  z0 + o->top - 0.005, SurfaceKind::kDoorLeaf, door_id);
                    }
                }
                if (o->kind != OpeningKind::kWindow) {
                    SceneDoor door;
                    door.level = li;
                    door.center = f.at(o->at, 0);
                    door.normal = f.normal;
                    door.width = o->width;
                    door.thickness = f.thickness;
                    // Closed doors cannot be walked through; they stay out of the walk.
                    if (o->kind == OpeningKind::kOpening || o->open) scene.doors.push_back(door);
                }
            }
            b.add_prism({f.left(u_left), f.right(u_right), f.right(f.right1), f.left(f.left1)}, z0,
                        z0 + f.height, SurfaceKind::kWall, id);
            for (double u : {f.left0, f.left1}) extent.extend(f.left(u));
            for (double u : {f.right0, f.right1}) extent.extend(f.right(u));
        }

        // The floor under the whole level (rays through doorways meet it too); upper levels stand
        // on a slab whose underside is hidden above the lower level's ceilings.
        std::vector<Vec2> slab{extent.min(), Vec2(extent.max().x(), extent.min().y()), extent.max(),
                               Vec2(extent.min().x(), extent.max().y())};
        if (li == 0) {
            for (const auto& t : triangulate_polygon(slab)) {
                b.add_triangle(Vec3(slab[t[0]].x(), slab[t[0]].y(), z0),
                               Vec3(slab[t[1]].x(), slab[t[1]].y(), z0),
                               Vec3(slab[t[2]].x(), slab[t[2]].y(), z0), SurfaceKind::kFloor, 0);
            }
        } else {
            b.add_prism(slab, z0 - level.slab_thickness, z0, SurfaceKind::kSlab,
                        static_cast<std::uint32_t>(li));
        }

        for (std::size_t ri = 0; ri < level.rooms.size(); ++ri) {
            const LayoutRoom& lr = level.rooms[ri];
            SceneRoom room;
            room.id = lr.id;
            room.name = lr.name;
            room.level = li;
            room.polygon =
                lr.outline.empty()
                    ? lr.polygon
                    : interior_polygon(level, lr.outline, "layout",
                                       where + ".rooms[" + std::to_string(ri) + "].outline");
            if (signed_area(room.polygon) < 0)
                std::reverse(room.polygon.begin(), room.polygon.end());
            double flat = level.ceiling_z - level.floor_z;
            room.ceiling = lr.ceiling ? *lr.ceiling : LayoutCeiling{flat, flat, 0};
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
            auto room_id = static_cast<std::uint32_t>(scene.rooms.size());
            for (const auto& t : triangulate_polygon(room.polygon)) {
                Vec3 v[3];
                for (int k = 0; k < 3; ++k) {
                    const Vec2& p = room.polygon[t[k]];
                    v[k] = Vec3(p.x(), p.y(), z0 + room.ceiling_height_at(p));
                }
                b.add_triangle(v[0], v[1], v[2], SurfaceKind::kCeiling, room_id);
            }
            scene.rooms.push_back(std::move(room));
        }

        std::vector<std::vector<Vec2>> obstacles = leaves;
        for (const auto& f : level.furniture) {
            Vec2 center = f.center;
            double angle = f.rotation_deg * kPi / 180.0;
            if (!f.wall.empty()) {
                const WallFrame& w = frames[wall_index.at(f.wall)];
                Vec2 n = f.side * w.normal;
                center = w.at(f.at, f.side * 0.5 * w.thickness) + n * (f.size.y() / 2 + 0.005);
                Vec2 back = -n;
                angle = std::atan2(-back.x(), back.y());
            }
            furniture_parts(b, f, center, angle, z0, furniture_id++);
            Vec2 ax(std::cos(angle), std::sin(angle));
            Vec2 ay = perp(ax);
            double hx = f.size.x() / 2, hy = f.size.y() / 2;
            obstacles.push_back({center - hx * ax - hy * ay, center + hx * ax - hy * ay,
                                 center + hx * ax + hy * ay, center - hx * ax + hy * ay});
        }
        scene.obstacles.push_back(std::move(obstacles));
    }
    for (auto& door : scene.doors) {
        double reach = 0.5 * door.thickness + 0.25;
        for (std::size_t r = 0; r < scene.rooms.size(); ++r) {
            if (scene.rooms[r].level != door.level) continue;
            if (point_in_polygon(scene.rooms[r].polygon, door.center + reach * door.normal))
                door.room_left = static_cast<int>(r);
            if (point_in_polygon(scene.rooms[r].polygon, door.center - reach * door.normal))
                door.room_right = static_cast<int>(r);
        }
    }
    scene.bvh = Bvh(scene.triangles);
    return scene;
}

model::FloorPlan ground_truth(const Layout& layout, const Scene& scene) {
    model::FloorPlan plan;
    plan.schema = "floorscan.gt/1";
    for (std::size_t li = 0; li < layout.levels.size(); ++li) {
        const LayoutLevel& level = layout.levels[li];
        model::Level out;
        out.name = level.name;
        out.floor_z = level.floor_z;
        out.ceiling_z = level.ceiling_z;
        for (const auto& room : scene.rooms) {
            if (room.level != li) continue;
            model::Room r;
            r.id = room.id;
            r.name = room.name;
            r.polygon = room.polygon;
            model::finish_room_geometry(r);
            r.ceiling_min_m = room.ceiling.low;
            r.ceiling_max_m = room.ceiling.high;
            r.ceiling_height_m = room.ceiling.low;
            if (room.ceiling.sloped()) {
                // Median over the floor area, from a 2 cm grid.
                Eigen::AlignedBox2d box;
                for (const auto& p : room.polygon) box.extend(p);
                std::vector<double> heights;
                for (double x = box.min().x() + 0.01; x < box.max().x(); x += 0.02) {
                    for (double y = box.min().y() + 0.01; y < box.max().y(); y += 0.02) {
                        if (point_in_polygon(room.polygon, {x, y}))
                            heights.push_back(room.ceiling_height_at({x, y}));
                    }
                }
                if (!heights.empty()) {
                    std::nth_element(heights.begin(), heights.begin() + heights.size() / 2,
                                     heights.end());
                    r.ceiling_height_m = heights[heights.size() / 2];
                }
            }
            out.rooms.push_back(std::move(r));
        }
        for (const auto& w : level.walls) {
            model::Wall wall;
            wall.id = w.id;
            wall.start = w.start;
            wall.end = w.end;
            wall.thickness_m = w.thickness;
            wall.height_m = wall_height(level, w);
            wall.observed_fraction = 1.0;
            out.walls.push_back(wall);
        }
        for (const auto& o : level.openings) {
            const LayoutWall* w = nullptr;
            for (const auto& c : level.walls) {
                if (c.id == o.wall) w = &c;
            }
            model::Opening op;
            op.id = o.id;
            op.type = o.kind == OpeningKind::kDoor     ? model::OpeningType::kDoor
                      : o.kind == OpeningKind::kWindow ? model::OpeningType::kWindow
                                                       : model::OpeningType::kOpening;
            op.wall = o.wall;
            op.center = w->start + o.at * (w->end - w->start).normalized();
            op.width_m = o.width;
            op.bottom_m = o.bottom;
            op.top_m = o.top;
            out.openings.push_back(op);
        }
        plan.levels.push_back(std::move(out));
    }
    return plan;
}

}  // namespace floorscan::sim
