#include "floorscan/model/wall_outline.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

namespace floorscan::model {

namespace {

double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

void extend_to_junctions(std::vector<WallOutline>& walls) {
    for (auto& w : walls) {
        // An end continued by a collinear wall needs no lengthening: the next outline goes on,
        // and lengthening would make the two overlap.
        bool continued_a = false, continued_b = false;
        for (const auto& other : walls) {
            if (&other == &w || std::abs(cross(w.u, other.u)) > kStraightOnSine) continue;
            for (const Vec2& p : {other.a, other.b}) {
                continued_a |= (p - w.a).norm() <= kWallJunctionToleranceM;
                continued_b |= (p - w.b).norm() <= kWallJunctionToleranceM;
            }
        }
        for (const auto& other : walls) {
            if (&other == &w || std::abs(cross(w.u, other.u)) <= kStraightOnSine) continue;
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
