#include "floorscan/model/wall_outline.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

#include "floorscan/core/geometry.h"

namespace floorscan::model {

namespace {

void extend_to_junctions(std::vector<WallOutline>& walls) {
    for (auto& w : walls) {
        // An end continued by a collinear wall needs no lengthening: the next outline goes on,
        // and lengthening would make the two overlap.
        bool continued_a = false, continued_b = false;
        for (const auto& other : walls) {
            if (&other == &w || std::abs(geometry::cross(w.u, other.u)) > kStraightOnSine) continue;
            for (const Vec2& p : {other.a, other.b}) {
                continued_a |= (p - w.a).norm() <= kWallJunctionToleranceM;
                continued_b |= (p - w.b).norm() <= kWallJunctionToleranceM;
            }
        }
        for (const auto& other : walls) {
            if (&other == &w || std::abs(geometry::cross(w.u, other.u)) <= kStraightOnSine)
                continue;
            const double reach = other.thickness / 2 + kWallJunctionToleranceM;
            if (!continued_a && distance_to_segment(w.a, other.a, other.b) <= reach) {
                w.extend_a = std::max(w.extend_a, other.thickness / 2);
            }
            if (!continued_b && distance_to_segment(w.b, other.a, other.b) <= reach) {
                w.extend_b = std::max(w.extend_b, other.thickness / 2);
            }
        }
    }
}

Vec2 intersect_lines(const Vec2& p, const Vec2& d, const Vec2& q, const Vec2& e) {
    double det = geometry::cross(d, e);
    double t = geometry::cross(q - p, e) / det;
    return p + t * d;
}

// The mitre of `w`'s end (start when `at_start`): where exactly one other wall ends at the same
// point and turns by a clear angle, the faces meet inner with inner and outer with outer.
std::optional<std::pair<Vec2, Vec2>> mitre(const std::vector<WallOutline>& walls,
                                           const WallOutline& w, bool at_start) {
    Vec2 end = at_start ? w.a : w.b;
    Vec2 into = at_start ? w.u : Vec2(-w.u);
    const WallOutline* partner = nullptr;
    Vec2 partner_into = Vec2::Zero();
    for (const auto& other : walls) {
        if (&other == &w) continue;
        double reach = other.thickness / 2 + kWallJunctionToleranceM;
        if (distance_to_segment(end, other.a, other.b) > reach) continue;
        bool starts = (other.a - end).norm() <= kWallJunctionToleranceM;
        bool ends = (other.b - end).norm() <= kWallJunctionToleranceM;
        if (partner || (!starts && !ends)) return std::nullopt;  // a tee or a crossing
        partner = &other;
        partner_into = starts ? other.u : Vec2(-other.u);
    }
    if (!partner || std::abs(geometry::cross(into, partner_into)) < kStraightOnSine) {
        return std::nullopt;  // a free end, or nearly straight on (under 15°)
    }
    // The inner face of each wall is the one on the side of the other wall.
    double partner_inner = partner->n.dot(into) > 0 ? 1 : -1;
    auto corner = [&](double sign) {
        bool inner = (w.n * sign).dot(partner_into) > 0;
        double other_sign = inner ? partner_inner : -partner_inner;
        return intersect_lines(end + w.n * (sign * w.thickness / 2), into,
                               end + partner->n * (other_sign * partner->thickness / 2),
                               partner_into);
    };
    Vec2 minus = corner(-1), plus = corner(1);
    double limit = 3 * std::max(w.thickness, partner->thickness);
    if ((minus - end).norm() > limit || (plus - end).norm() > limit) return std::nullopt;
    return std::make_pair(minus, plus);
}

}  // namespace

LevelOutlines wall_outlines(const Level& level, double default_thickness_m) {
    LevelOutlines out;
    std::map<std::string, std::size_t> outline_of;
    for (std::size_t k = 0; k < level.walls.size(); ++k) {
        const Wall& wall = level.walls[k];
        WallOutline w;
        w.wall = k;
        w.a = wall.start;
        w.b = wall.end;
        w.length = (w.b - w.a).norm();
        if (!drawable(w.a) || !drawable(w.b) || !(w.length > 1e-6)) {
            ++out.dropped_walls;
            continue;
        }
        w.u = (w.b - w.a) / w.length;
        w.n = Vec2(-w.u.y(), w.u.x());
        w.assumed =
            !(wall.thickness_m && std::isfinite(*wall.thickness_m) && *wall.thickness_m > 0);
        w.thickness = w.assumed ? default_thickness_m : *wall.thickness_m;
        outline_of[wall.id] = out.walls.size();
        out.walls.push_back(w);
    }
    extend_to_junctions(out.walls);
    for (auto& w : out.walls) {
        w.mitre_a = mitre(out.walls, w, true);
        w.mitre_b = mitre(out.walls, w, false);
    }

    for (std::size_t k = 0; k < level.openings.size(); ++k) {
        const Opening& opening = level.openings[k];
        if (!drawable(opening.center) || !std::isfinite(opening.width_m) ||
            !(opening.width_m > 0)) {
            ++out.dropped_openings;
            continue;
        }
        std::size_t index = out.walls.size();
        auto it = outline_of.find(opening.wall);
        if (it != outline_of.end()) {
            index = it->second;
        } else {
            double best = 0.5;
            for (std::size_t i = 0; i < out.walls.size(); ++i) {
                const double d =
                    distance_to_segment(opening.center, out.walls[i].a, out.walls[i].b);
                if (d < best) best = d, index = i;
            }
        }
        if (index >= out.walls.size()) {
            out.unplaced_openings.push_back(k);
            continue;
        }
        WallOutline& w = out.walls[index];
        const double s = (opening.center - w.a).dot(w.u);
        const double s0 = std::clamp(s - opening.width_m / 2, 0.0, w.length);
        const double s1 = std::clamp(s + opening.width_m / 2, 0.0, w.length);
        if (s1 - s0 < 1e-3) continue;
        w.gaps.push_back({s0, s1});
        out.openings.push_back({k, index, s0, s1});
    }
    for (auto& w : out.walls) std::sort(w.gaps.begin(), w.gaps.end());
    return out;
}

std::vector<WallPiece> wall_pieces(const LevelOutlines& outlines) {
    std::vector<WallPiece> pieces;
    for (std::size_t k = 0; k < outlines.walls.size(); ++k) {
        const WallOutline& w = outlines.walls[k];
        auto emit = [&](double s0, double s1) {
            if (s1 - s0 < 1e-4) return;
            Vec2 p0 = w.a + w.u * s0, p1 = w.a + w.u * s1, h = w.n * (w.thickness / 2);
            std::pair<Vec2, Vec2> start{p0 - h, p0 + h}, end{p1 - h, p1 + h};
            if (w.mitre_a && s0 <= -w.extend_a + 1e-9) start = *w.mitre_a;
            if (w.mitre_b && s1 >= w.length + w.extend_b - 1e-9) end = *w.mitre_b;
            pieces.push_back({k, {start.first, end.first, end.second, start.second}, w.assumed});
        };
        double cursor = -w.extend_a;
        for (const auto& gap : w.gaps) {
            emit(cursor, gap.first);
            cursor = std::max(cursor, gap.second);
        }
        emit(cursor, w.length + w.extend_b);
    }
    return pieces;
}

bool wall_side_faces(const WallOutline& wall, int side,
                     const std::function<bool(const Vec2&)>& inside) {
    const double probe = wall.thickness / 2 + 0.25;
    int hits = 0, probes = 0;
    for (double t : {0.2, 0.35, 0.5, 0.65, 0.8}) {
        ++probes;
        hits += inside(wall.a + (wall.b - wall.a) * t + wall.n * (side * probe));
    }
    return 2 * hits > probes;
}

}  // namespace floorscan::model
