#include "floorscan/walls/walls.h"

#include <algorithm>
#include <cmath>

namespace floorscan::walls {

namespace {

double overlap(double a0, double a1, double b0, double b1) {
    return std::max(0.0, std::min(a1, b1) - std::max(a0, b0));
}

// Intersection of the infinite lines through (p, p + u) and (q, q + v); false when parallel.
bool intersect(const Vec2d& p, const Vec2d& u, const Vec2d& q, const Vec2d& v, Vec2d& out) {
    double den = u.x() * v.y() - u.y() * v.x();
    if (std::abs(den) < 1e-9) return false;
    Vec2d w = q - p;
    double a = (w.x() * v.y() - w.y() * v.x()) / den;
    out = p + a * u;
    return true;
}

// The two faces of a wall are anti-parallel within this cosine, and overlap along the wall
// by at least this share of the shorter one.
constexpr double kAntiParallelCos = -0.995;
constexpr double kMinPairOverlapShare = 0.5;
// Walls meeting at a corner cross at this angle or more.
constexpr double kMinCornerAngleDeg = 20;

// Each face's partner across its wall (-1 when unpaired), and the candidate pairs in order of
// increasing gap: anti-parallel, back to back (each behind the other), overlapping.
struct Pairing {
    struct Pair {
        int a, b;
        double gap;
    };
    std::vector<Pair> pairs;
    std::vector<int> partner;
};

Pairing pair_faces(const std::vector<Face>& faces, const WallOptions& options) {
    Pairing out;
    for (int i = 0; i < static_cast<int>(faces.size()); ++i) {
        for (int j = i + 1; j < static_cast<int>(faces.size()); ++j) {
            const Face& a = faces[i];
            const Face& b = faces[j];
            if (a.normal.dot(b.normal) > kAntiParallelCos) continue;
            // b's plane behind a: a point of b lies at negative signed distance from a.
            // b's plane is n_a . p = -b.offset, so it lies this far behind a's.
            double gap = a.offset + b.offset;
            if (gap < options.min_thickness || gap > options.max_thickness) continue;
            // Both faces in a's coordinates along a's tangent (b's tangent is reversed).
            double ov = overlap(a.s_min, a.s_max, -b.s_max, -b.s_min);
            if (ov < kMinPairOverlapShare * std::min(a.length(), b.length())) continue;
            out.pairs.push_back({i, j, gap});
        }
    }
    std::sort(out.pairs.begin(), out.pairs.end(),
              [](const Pairing::Pair& x, const Pairing::Pair& y) { return x.gap < y.gap; });
    out.partner.assign(faces.size(), -1);
    for (const auto& p : out.pairs) {
        if (out.partner[p.a] < 0 && out.partner[p.b] < 0) {
            out.partner[p.a] = p.b;
            out.partner[p.b] = p.a;
        }
    }
    return out;
}

// One side of a wall between several rooms is seen by each of them, and SLAM drift sets their
// faces a centimetre or two apart, so each is a face of its own. The face across the wall pairs
// with one of them only; the others lie along the same wall: a face left unpaired that is back to
// back with a paired face, and lies within merge_distance of that face's partner (the same side),
// joins that wall instead of becoming a single-sided wall beside it. Per face the paired face
// across the wall it joins, or -1.
std::vector<int> join_drifted_faces(const std::vector<Face>& faces, const Pairing& pairing,
                                    const WallOptions& options) {
    const std::vector<int>& partner = pairing.partner;
    std::vector<int> joined_to(faces.size(), -1);
    for (const auto& p : pairing.pairs) {
        for (int k = 0; k < 2; ++k) {
            const int f = k == 0 ? p.a : p.b;
            const int across = k == 0 ? p.b : p.a;
            if (partner[f] >= 0 || joined_to[f] >= 0 || partner[across] < 0) continue;
            if (std::abs(faces[f].offset - faces[partner[across]].offset) >= options.merge_distance)
                continue;
            joined_to[f] = across;
        }
    }
    return joined_to;
}

// The wall of face i and its partner, with the faces joined to either side. Each side's offset
// (along a.normal) is the length-weighted mean of its faces, as doubled faces merge into their
// mean; the extent is that of all of them.
void paired_wall(const std::vector<Face>& faces, int i, int partner,
                 const std::vector<int>& joined_to, WallFaces& w) {
    const Face& a = faces[i];
    w.face_b = partner;
    double side_sum[2] = {0, 0}, side_length[2] = {0, 0};
    double s0 = a.s_min, s1 = a.s_max, observed = 0;
    auto add = [&](int f, int side) {
        const Face& face = faces[f];
        const double along_a = side == 0 ? face.offset : -face.offset;
        side_sum[side] += along_a * face.length();
        side_length[side] += face.length();
        const double lo = side == 0 ? face.s_min : -face.s_max;
        const double hi = side == 0 ? face.s_max : -face.s_min;
        s0 = std::min(s0, lo);
        s1 = std::max(s1, hi);
        observed += face.observed_fraction * face.length();
    };
    add(i, 0);
    add(partner, 1);
    for (int f = 0; f < static_cast<int>(faces.size()); ++f) {
        if (joined_to[f] < 0) continue;
        if (joined_to[f] == partner) {
            add(f, 0);
            w.joined.push_back(f);
        } else if (joined_to[f] == i) {
            add(f, 1);
            w.joined.push_back(f);
        }
    }
    const double offset_a = side_sum[0] / side_length[0];
    const double thickness = offset_a - side_sum[1] / side_length[1];
    const double centre = offset_a - thickness / 2;  // along a.normal
    w.wall.start = centre * a.normal + s0 * a.tangent();
    w.wall.end = centre * a.normal + s1 * a.tangent();
    w.wall.thickness_m = thickness;
    w.wall.observed_fraction = std::min(1.0, observed / std::max(1e-9, 2 * (s1 - s0)));
}

// The wall of a face seen from one side only: its centre line default_thickness/2 behind it.
void single_sided_wall(const Face& a, const WallOptions& options, WallFaces& w) {
    double centre = a.offset - options.default_thickness / 2;
    w.wall.start = centre * a.normal + a.s_min * a.tangent();
    w.wall.end = centre * a.normal + a.s_max * a.tangent();
    w.wall.observed_fraction = a.observed_fraction;
}

// The crossing of wall i's centre line with another wall's nearest to end p of wall i, within
// corner_join of p and of the other wall's extent; p itself when there is none.
Vec2d corner_of(const std::vector<model::Wall>& original, std::size_t i, const Vec2d& p,
                double join) {
    const model::Wall& wi = original[i];
    Vec2d ui = (wi.end - wi.start).normalized();
    double best = join;
    Vec2d best_point = p;
    for (std::size_t j = 0; j < original.size(); ++j) {
        if (j == i) continue;
        const model::Wall& wj = original[j];
        Vec2d uj = (wj.end - wj.start).normalized();
        if (std::abs(ui.dot(uj)) > std::cos(kMinCornerAngleDeg * M_PI / 180)) continue;
        Vec2d x;
        if (!intersect(wi.start, ui, wj.start, uj, x)) continue;
        double move = (x - p).norm();
        // The crossing must lie near wall j's extent as well.
        double sj = (x - wj.start).dot(uj);
        if (sj < -join || sj > wj.length_m() + join) continue;
        // And must not cut the wall by more than the join distance.
        if (move < best) {
            best = move;
            best_point = x;
        }
    }
    return best_point;
}

// Corner joins: each end moves to the nearest crossing with another wall's centre line when both
// are close to it (centre lines meet at the corner, faces stop short of it).
void join_corners(std::vector<WallFaces>& walls, double join) {
    std::vector<model::Wall> original;
    for (const auto& w : walls) original.push_back(w.wall);
    for (std::size_t i = 0; i < walls.size(); ++i) {
        walls[i].wall.start = corner_of(original, i, original[i].start, join);
        walls[i].wall.end = corner_of(original, i, original[i].end, join);
    }
}

}  // namespace

std::vector<WallFaces> build_walls(const std::vector<Face>& faces, double height_m,
                                   const WallOptions& options) {
    const Pairing pairing = pair_faces(faces, options);
    const std::vector<int> joined_to = join_drifted_faces(faces, pairing, options);
    std::vector<WallFaces> walls;
    for (int i = 0; i < static_cast<int>(faces.size()); ++i) {
        if (joined_to[i] >= 0) continue;
        const int partner = pairing.partner[i];
        if (partner >= 0 && partner < i) continue;
        WallFaces w;
        w.face_a = i;
        w.wall.height_m = height_m;
        if (partner >= 0) {
            paired_wall(faces, i, partner, joined_to, w);
        } else {
            single_sided_wall(faces[i], options, w);
        }
        walls.push_back(w);
    }
    join_corners(walls, options.corner_join);
    walls.erase(
        std::remove_if(walls.begin(), walls.end(),
                       [&](const WallFaces& w) { return w.wall.length_m() < options.min_length; }),
        walls.end());
    std::sort(walls.begin(), walls.end(), [](const WallFaces& x, const WallFaces& y) {
        return x.wall.length_m() > y.wall.length_m();
    });
    for (std::size_t i = 0; i < walls.size(); ++i) walls[i].wall.id = "w" + std::to_string(i + 1);
    return walls;
}

}  // namespace floorscan::walls
