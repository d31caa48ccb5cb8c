#include <algorithm>
#include <cmath>
#include <utility>

#include "floorscan/core/geometry.h"
#include "floorscan/model/floor_plan.h"
#include "floorscan/sim/families.h"
#include "floorscan/sim/scene_mesh.h"

namespace floorscan::sim {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kMinRoomArea = 7.0;   // m^2
constexpr double kMinRoomWidth = 2.2;  // m

// A convex outline of 5-7 corners on a jittered ellipse, edges at least 1.8 m long, each corner
// turning by at least 20 degrees, and two edge directions at least 15 degrees from square.
bool random_outline(Dice& d, std::vector<Vec2>* out) {
    int n = d.integer(5, 7);
    double rx = d.uniform(3.5, 6), ry = d.uniform(3, 5);
    std::vector<double> angles;
    for (int i = 0; i < n; ++i) angles.push_back(2 * kPi * (i + d.uniform(-0.3, 0.3)) / n);
    std::vector<Vec2> poly;
    for (double a : angles) poly.emplace_back(rx * std::cos(a), ry * std::sin(a));
    bool oblique = false;
    for (int i = 0; i < n; ++i) {
        Vec2 e0 = poly[(i + 1) % n] - poly[i], e1 = poly[(i + 2) % n] - poly[(i + 1) % n];
        if (e0.norm() < 1.8) return false;
        double turn = std::atan2(geometry::cross(e0, e1), e0.dot(e1));
        if (turn < 20 * kPi / 180) return false;  // also rejects reflex corners
        double diff =
            std::fmod(std::abs(std::atan2(e1.y(), e1.x()) - std::atan2(e0.y(), e0.x())), kPi / 2);
        if (diff > 15 * kPi / 180 && diff < 75 * kPi / 180) oblique = true;
    }
    *out = poly;
    return oblique;
}

double min_corner_distance(const Vec2& p, const std::vector<Vec2>& poly) {
    double best = 1e300;
    for (const auto& q : poly) best = std::min(best, (p - q).norm());
    return best;
}

struct Split {
    std::vector<Vec2> a, b;
    Vec2 chord0, chord1;
};

// Cuts a convex piece by a random line near its centroid; both parts must be rooms.
bool split_piece(Dice& d, const std::vector<Vec2>& piece, Split* out) {
    Vec2 c = Vec2::Zero();
    for (const auto& p : piece) c += p;
    c /= static_cast<double>(piece.size());
    double angle = d.uniform(0, kPi);
    Vec2 normal(std::cos(angle), std::sin(angle));
    double offset = normal.dot(c) + d.uniform(-0.6, 0.6);
    Split s;
    s.a = geometry::clip_half_plane(piece, normal, offset);
    s.b = geometry::clip_half_plane(piece, -normal, -offset);
    std::vector<Vec2> ends;
    for (const auto& p : s.a) {
        if (std::abs(normal.dot(p) - offset) < 1e-9) ends.push_back(p);
    }
    if (ends.size() != 2) return false;
    s.chord0 = ends[0];
    s.chord1 = ends[1];
    for (const auto* part : {&s.a, &s.b}) {
        if (std::abs(model::polygon_area(*part)) < kMinRoomArea) return false;
        if (model::min_area_rect_size(*part).first < kMinRoomWidth) return false;
    }
    if ((s.chord1 - s.chord0).norm() < 2.2) return false;
    for (const auto& e : ends) {
        if (min_corner_distance(e, piece) < 0.6) return false;
    }
    *out = s;
    return true;
}

bool draw_pieces(Dice& d, std::vector<Vec2>* outline, std::vector<std::vector<Vec2>>* pieces,
                 std::vector<std::pair<Vec2, Vec2>>* chords) {
    if (!random_outline(d, outline)) return false;
    pieces->assign({*outline});
    chords->clear();
    int rooms = d.integer(2, 3);
    while (static_cast<int>(pieces->size()) < rooms) {
        auto largest = std::max_element(pieces->begin(), pieces->end(), [](auto& a, auto& b) {
            return std::abs(model::polygon_area(a)) < std::abs(model::polygon_area(b));
        });
        Split s;
        bool done = false;
        for (int attempt = 0; attempt < 30 && !done; ++attempt) done = split_piece(d, *largest, &s);
        if (!done) return pieces->size() >= 2;
        *largest = s.a;
        pieces->push_back(s.b);
        chords->emplace_back(s.chord0, s.chord1);
    }
    return true;
}

// A place for an opening of `width` on the wall from a to e: at least the wall thickness plus
// 10 cm from its ends and 30 cm clear of every junction on it. Returns the distance from a, or a
// negative value.
double free_spot(Dice& d, const Vec2& a, const Vec2& e, double width, double t,
                 const std::vector<Vec2>& junctions) {
    double len = (e - a).norm();
    double lo = t + 0.1 + width / 2, hi = len - lo;
    if (hi < lo) return -1;
    for (int attempt = 0; attempt < 20; ++attempt) {
        double at = attempt == 0 ? 0.5 * (lo + hi) : d.uniform(lo, hi);
        bool clear = true;
        for (const auto& j : junctions) {
            double u = (j - a).dot((e - a) / len);
            double off = model::distance_to_segment(j, a, e);
            if (off < 1e-6 && std::abs(u - at) < width / 2 + 0.3) clear = false;
        }
        if (clear) return at;
    }
    return -1;
}

}  // namespace

// Rooms of a convex outline in 5-7 directions, split by walls at any angle; an open door in every
// dividing wall, a closed entrance door, windows in the outer walls.
Layout angled_family(Dice& d) {
    std::vector<Vec2> outline;
    std::vector<std::vector<Vec2>> pieces;
    std::vector<std::pair<Vec2, Vec2>> chords;
    while (!draw_pieces(d, &outline, &pieces, &chords)) {
    }
    double t_ext = std::round(d.uniform(0.18, 0.3) * 100) / 100;
    double t_int = std::round(d.uniform(0.1, 0.15) * 100) / 100;
    Layout layout;
    LayoutLevel level = make_level("Ground floor", 0, d.uniform(2.5, 2.9));
    LevelBuilder b(level);
    std::vector<std::string> outer;
    for (std::size_t i = 0; i < outline.size(); ++i)
        outer.push_back(b.wall(outline[i], outline[(i + 1) % outline.size()], t_ext));
    for (std::size_t i = 0; i < pieces.size(); ++i)
        b.room(i == 0 ? "Living room" : "Room " + std::to_string(i + 1), pieces[i]);
    std::vector<Vec2> junctions;
    for (const auto& [a, e] : chords) junctions.insert(junctions.end(), {a, e});
    for (const auto& [a, e] : chords) {
        std::string id = b.wall(a, e, t_int);
        Vec2 n = (e - a).normalized();
        double at = free_spot(d, a, e, 0.85, t_int, junctions);
        if (at > 0) b.door(id, along_wall(a, e, at), 0.85, true, a + Vec2(-n.y(), n.x()));
    }
    Vec2 centre = Vec2::Zero();
    for (const auto& p : outline) centre += p;
    centre /= static_cast<double>(outline.size());
    bool entrance = false;
    for (std::size_t i = 0; i < outline.size(); ++i) {
        const Vec2 &a = outline[i], &e = outline[(i + 1) % outline.size()];
        double len = (e - a).norm();
        double win = std::min(1.4, len - 1.4);
        if (!entrance) {
            double at = free_spot(d, a, e, 0.9, t_ext, junctions);
            if (at > 0) b.door(outer[i], along_wall(a, e, at), 0.9, false, centre);
            entrance = at > 0;
        } else if (win > 0.6 && d.chance(0.6)) {
            double at = free_spot(d, a, e, win, t_ext, junctions);
            if (at > 0) b.window(outer[i], along_wall(a, e, at), win);
        }
    }
    for (const auto& piece : pieces) {
        Vec2 c = Vec2::Zero();
        for (const auto& p : piece) c += p;
        c /= static_cast<double>(piece.size());
        b.free_standing(FurnitureKind::kTable, {1.0, 0.7, 0.75}, c, d.uniform(0, 90));
    }
    layout.levels.push_back(level);
    return turned_and_moved(std::move(layout), d);
}

}  // namespace floorscan::sim
