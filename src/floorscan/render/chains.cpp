// What the exterior dimension chains measure: per side of the building, the corners of the wall
// runs seen from that side and the jambs of their openings; and the building's overall extent.

#include <algorithm>
#include <array>
#include <cmath>

#include "floorscan/render/layouter.h"

namespace floorscan::render {

namespace {

constexpr double kSideCos = 0.94;      // a face belongs to a side within 20° of its direction
constexpr double kSameLineM = 0.15;    // faces this close in depth are on one line
constexpr double kSameSpanM = 0.05;    // points this close are one point
constexpr double kFragmentM = 1.0;     // a shorter piece in line with others is a fragment
constexpr double kProbeStartM = 0.10;  // visibility rays start this far off the face

struct Face {
    std::size_t outline;
    int side;
    double lo, hi, depth;
    ChainPoint lo_point, hi_point;
};

struct Run {
    double lo, hi, depth;
    ChainPoint lo_point, hi_point;
    std::vector<const Face*> faces;
    double last_length;
};

// Faces in line (within kSameLineM of depth) form runs; a gap next to a fragment shorter than
// kFragmentM is a part of the wall not seen, not a span of its own.
std::vector<Run> runs_of(std::vector<Face>& faces) {
    std::sort(faces.begin(), faces.end(),
              [](const Face& a, const Face& b) { return a.depth > b.depth; });
    std::vector<std::vector<const Face*>> lines;
    for (const auto& f : faces) {
        if (lines.empty() || lines.back().front()->depth - f.depth > kSameLineM) {
            lines.emplace_back();
        }
        lines.back().push_back(&f);
    }
    std::vector<Run> runs;
    for (auto& line : lines) {
        std::sort(line.begin(), line.end(),
                  [](const Face* a, const Face* b) { return a->lo < b->lo; });
        for (std::size_t i = 0; i < line.size(); ++i) {
            const Face& f = *line[i];
            bool joins = false;
            if (i > 0) {
                const Run& r = runs.back();
                bool fragment = r.last_length < kFragmentM || f.hi - f.lo < kFragmentM;
                joins = f.lo - r.hi <= kSameSpanM || fragment;
            }
            if (!joins) runs.push_back({f.lo, f.hi, f.depth, f.lo_point, f.hi_point, {}, 0});
            Run& run = runs.back();
            if (f.lo < run.lo) run.lo = f.lo, run.lo_point = f.lo_point;
            if (f.hi > run.hi) run.hi = f.hi, run.hi_point = f.hi_point;
            run.faces.push_back(&f);
            run.last_length = f.hi - f.lo;
        }
    }
    return runs;
}

// Points closer than kSameSpanM are one (a corner rather than a jamb), in order along the side.
std::vector<ChainPoint> merged_points(std::vector<ChainPoint> points) {
    std::sort(points.begin(), points.end(),
              [](const ChainPoint& a, const ChainPoint& b) { return a.along < b.along; });
    std::vector<ChainPoint> merged;
    for (const auto& p : points) {
        if (!merged.empty() && p.along - merged.back().along <= kSameSpanM) {
            if (p.corner && !merged.back().corner) merged.back() = p;
            continue;
        }
        merged.push_back(p);
    }
    return merged;
}

}  // namespace

// A face is on the outside when a ray from it, straight out, crosses no room and no other wall
// (at one of three places along it): the inner faces of a courtyard or of a wall whose room was
// not found do not count.
bool LevelLayouter::visible_from_outside(const model::WallOutline& w, int side) const {
    const Vec2 d = w.n * side;
    for (double t : {0.25, 0.5, 0.75}) {
        Vec2 p = w.a + (w.b - w.a) * t + d * (w.thickness / 2 + kProbeStartM);
        Vec2 q = p + d * (extent_m_ + 1);
        bool blocked = false;
        for (const auto& room : level_.rooms) {
            const auto& poly = room.polygon;
            for (std::size_t i = 0, n = poly.size(); i < n && !blocked; ++i) {
                blocked = segments_cross(p, q, poly[i], poly[(i + 1) % n]);
            }
            blocked = blocked || point_in_polygon(p, poly);
            if (blocked) break;
        }
        for (const auto& other : outlines_.walls) {
            if (blocked) break;
            if (&other == &w) continue;
            blocked = segments_cross(p, q, other.a - other.u * other.extend_a,
                                     other.b + other.u * other.extend_b);
        }
        if (!blocked) return true;
    }
    return false;
}

std::vector<ChainPoint> LevelLayouter::chain_points(const SideAxes& side) const {
    // The ends of each wall's faces as drawn: its first and last piece's corners on that face
    // (an outer corner at a convex corner, the other wall's face at a concave one).
    std::vector<std::pair<std::array<Vec2, 2>, std::array<Vec2, 2>>> ends(
        outlines_.walls.size(), {{Vec2::Zero(), Vec2::Zero()}, {Vec2::Zero(), Vec2::Zero()}});
    std::vector<bool> seen(outlines_.walls.size(), false);
    for (const auto& piece : model::wall_pieces(outlines_)) {
        auto& e = ends[piece.outline];
        if (!seen[piece.outline]) e.first = {piece.polygon[0], piece.polygon[3]};
        e.second = {piece.polygon[1], piece.polygon[2]};
        seen[piece.outline] = true;
    }
    std::vector<Face> faces;
    for (std::size_t i = 0; i < outlines_.walls.size(); ++i) {
        const model::WallOutline& w = outlines_.walls[i];
        for (int s : {1, -1}) {
            Vec2 d = w.n * s;
            if (!seen[i] || d.dot(side.outward) < kSideCos || faces_room(w, s)) continue;
            if (!visible_from_outside(w, s)) continue;
            Vec2 fa = ends[i].first[s > 0 ? 1 : 0], fb = ends[i].second[s > 0 ? 1 : 0];
            if (fa.dot(side.along) > fb.dot(side.along)) std::swap(fa, fb);
            faces.push_back({i, s, fa.dot(side.along), fb.dot(side.along),
                             std::max(fa.dot(side.outward), fb.dot(side.outward)),
                             ChainPoint{fa.dot(side.along), fa, true},
                             ChainPoint{fb.dot(side.along), fb, true}});
        }
    }
    std::vector<Run> runs = runs_of(faces);
    std::vector<ChainPoint> points;
    for (const auto& run : runs) {
        bool joined = false;
        for (const Face* f : run.faces) {
            const auto& w = outlines_.walls[f->outline];
            joined = joined || w.extend_a > 0 || w.extend_b > 0 || w.mitre_a || w.mitre_b;
        }
        // A lone fragment meeting no other wall is left to the overall dimension.
        if (run.hi - run.lo < kFragmentM && !joined) continue;
        points.push_back(run.lo_point);
        points.push_back(run.hi_point);
        for (const Face* f : run.faces) {
            const auto& w = outlines_.walls[f->outline];
            for (const auto& o : outlines_.openings) {
                if (o.outline != f->outline) continue;
                for (double s : {o.s0, o.s1}) {
                    Vec2 at = w.a + w.u * s + w.n * (f->side * w.thickness / 2);
                    points.push_back({at.dot(side.along), at, false});
                }
            }
        }
    }
    // A point whose extension line would cross another wall on its way out is not measured
    // from this side.
    const double out = outermost_depth(side) + 0.05;
    const auto pieces = model::wall_pieces(outlines_);
    std::vector<ChainPoint> clear;
    for (const auto& p : points) {
        Vec2 a = p.at + side.outward * 0.01;
        Vec2 b = p.at + side.outward * (out - p.at.dot(side.outward));
        bool blocked = false;
        for (const auto& piece : pieces) {
            blocked = blocked || segment_enters(a, b, piece.polygon, 1e-4);
        }
        if (!blocked) clear.push_back(p);
    }
    return merged_points(std::move(clear));
}

ChainSpans LevelLayouter::overall_span(const SideAxes& side) const {
    std::vector<Vec2> points;
    for (const auto& piece : model::wall_pieces(outlines_)) {
        points.insert(points.end(), piece.polygon.begin(), piece.polygon.end());
    }
    // Rooms count too: a partly seen room runs on past its walls.
    for (const auto& room : level_.rooms) {
        points.insert(points.end(), room.polygon.begin(), room.polygon.end());
    }
    if (points.empty()) return {};
    double lo = 1e300, hi = -1e300;
    for (const auto& p : points) {
        lo = std::min(lo, p.dot(side.along));
        hi = std::max(hi, p.dot(side.along));
    }
    if (!(hi - lo > 1e-3)) return {};
    // Each extension line starts at the outermost point within kSameSpanM of the extreme, so it
    // runs clear of the walls: a corner a few centimetres short of the extreme stands in for it.
    auto end_at = [&](double extreme) {
        double depth = -1e300;
        for (const auto& p : points) {
            if (std::abs(p.dot(side.along) - extreme) <= kSameSpanM) {
                depth = std::max(depth, p.dot(side.outward));
            }
        }
        return ChainPoint{extreme, side.along * extreme + side.outward * depth, true};
    };
    return {{end_at(lo), end_at(hi)}};
}

double LevelLayouter::outermost_depth(const SideAxes& side) const {
    double depth = -1e300;
    for (const auto& piece : model::wall_pieces(outlines_)) {
        for (const auto& p : piece.polygon) depth = std::max(depth, p.dot(side.outward));
    }
    for (const auto& room : level_.rooms) {
        for (const auto& p : room.polygon) depth = std::max(depth, p.dot(side.outward));
    }
    return depth;
}

}  // namespace floorscan::render
