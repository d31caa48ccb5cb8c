// Fronts standing against a wall (soffits, wall cupboards, tall units) reach into the wall band
// and so give faces of their own; the wall behind them is seen only where they leave it open, in
// a kitchen between the worktop and the wall cupboards. A room is measured to its walls.

#include <algorithm>
#include <cmath>

#include "floorscan/walls/face_lines.h"

namespace floorscan::walls::detail {

namespace {

// A face in the direction's frame: its free side (+1 along the frame's normal), offset and span.
struct Span {
    int side = 1;
    double u = 0, s0 = 0, s1 = 0;
};

Span span_of(const DirectionFrame& frame, const Face& f) {
    Span sp;
    sp.side = f.normal.dot(frame.n) > 0 ? 1 : -1;
    sp.u = sp.side * f.offset;
    sp.s0 = std::min(sp.side * f.s_min, sp.side * f.s_max);
    sp.s1 = std::max(sp.side * f.s_min, sp.side * f.s_max);
    return sp;
}

// Depths behind the face (against its free side) of the points over its span, with whether
// each lies in the band.
struct Behind {
    std::vector<double> depth, s;
    std::vector<float> height;
    std::vector<bool> in_band;
};

Behind points_behind(const DirectionFrame& frame, const Span& f, const WallOptions& options) {
    Behind out;
    const double lo = f.side > 0 ? f.u - options.behind_max_m : f.u;
    const double hi = f.side > 0 ? f.u : f.u + options.behind_max_m;
    auto cmp = [](const Projected& p, double v) { return p.u < v; };
    auto b = std::lower_bound(frame.pts.begin(), frame.pts.end(), lo, cmp);
    for (auto it = b; it != frame.pts.end() && it->u <= hi; ++it) {
        const double d = f.side * (f.u - it->u);
        if (d < options.behind_min_m - options.inlier_distance || it->s < f.s0 || it->s > f.s1)
            continue;
        out.depth.push_back(d);
        out.s.push_back(it->s);
        out.height.push_back(it->height);
        out.in_band.push_back(frame.band.contains(it->z));
    }
    return out;
}

// Share of the span's along-bins holding a point within the inlier distance of depth d, below
// the band (`band` false) or in it.
double share_at(const Behind& pts, const Span& f, double d, bool band, const WallOptions& o) {
    const int bins = std::max(1, static_cast<int>((f.s1 - f.s0) / o.along_bin));
    std::vector<bool> hit(bins, false);
    for (std::size_t k = 0; k < pts.depth.size(); ++k) {
        if (pts.in_band[k] != band || std::abs(pts.depth[k] - d) > o.inlier_distance) continue;
        hit[std::min(bins - 1, static_cast<int>((pts.s[k] - f.s0) / o.along_bin))] = true;
    }
    return static_cast<double>(std::count(hit.begin(), hit.end(), true)) / bins;
}

// The mean depth of the points below the band within the inlier distance of d.
double refine_depth(const Behind& pts, double d, double inlier) {
    double sum = 0;
    int n = 0;
    for (std::size_t k = 0; k < pts.depth.size(); ++k) {
        if (!pts.in_band[k] && std::abs(pts.depth[k] - d) <= inlier) sum += pts.depth[k], ++n;
    }
    return n > 0 ? sum / n : d;
}

// Whether a face of the other side (the wall of a room behind) lies between the face and depth d.
bool blocked(const DirectionFrame& frame, const Span& f, double d, const std::vector<Face>& faces,
             double inlier) {
    for (const Face& g : faces) {
        const Span o = span_of(frame, g);
        if (o.side == f.side || o.s1 <= f.s0 || o.s0 >= f.s1) continue;
        const double dg = f.side * (f.u - o.u);
        if (dg > 0 && dg < d + inlier) return true;
    }
    return false;
}

// Share of the face's along-bins where the line at depth d is seen through it: points of the
// line at a height (10 cm steps) where the face has none. A front leaves the wall seen below or
// above it (a splashback under wall cupboards and a soffit); a wall hides what lies behind it at
// every height it was seen at, and furniture in front of it hides both.
double seen_through(const DirectionFrame& frame, const Span& f, const Behind& pts, double d,
                    const WallOptions& o) {
    const int bins = std::max(1, static_cast<int>((f.s1 - f.s0) / o.along_bin));
    constexpr int kRows = 40;  // 10 cm height cells up to 4 m above the floor
    std::vector<std::uint8_t> front(static_cast<std::size_t>(bins) * kRows, 0), rear = front;
    auto cell = [&](double s, float height) -> long {
        const int row = static_cast<int>((height - frame.floor_z) / 0.1);
        if (row < 0 || row >= kRows) return -1;
        const int bin = std::min(bins - 1, static_cast<int>((s - f.s0) / o.along_bin));
        return static_cast<long>(bin) * kRows + row;
    };
    auto cmp = [](const Projected& p, double v) { return p.u < v; };
    auto b = std::lower_bound(frame.pts.begin(), frame.pts.end(), f.u - o.inlier_distance, cmp);
    for (auto it = b; it != frame.pts.end() && it->u <= f.u + o.inlier_distance; ++it) {
        const long c = it->s < f.s0 || it->s > f.s1 ? -1 : cell(it->s, it->height);
        if (c >= 0) front[static_cast<std::size_t>(c)] = 1;
    }
    for (std::size_t k = 0; k < pts.depth.size(); ++k) {
        if (std::abs(pts.depth[k] - d) > o.inlier_distance) continue;
        const long c = cell(pts.s[k], pts.height[k]);
        if (c >= 0) rear[static_cast<std::size_t>(c)] = 1;
    }
    int through = 0;
    for (int bin = 0; bin < bins; ++bin) {
        for (int row = 0; row < kRows; ++row) {
            const std::size_t c = static_cast<std::size_t>(bin) * kRows + row;
            if (rear[c] && !front[c]) {
                ++through;
                break;
            }
        }
    }
    return static_cast<double>(through) / bins;
}

// Whether a face of the same side lies at depth d behind the face, beside or along it.
bool face_at(const DirectionFrame& frame, const Span& f, double d, const std::vector<Face>& faces,
             double inlier) {
    for (const Face& g : faces) {
        const Span o = span_of(frame, g);
        if (o.side != f.side || o.s1 <= f.s0 || o.s0 >= f.s1) continue;
        if (std::abs(f.side * (f.u - o.u) - d) <= inlier) return true;
    }
    return false;
}

// The depth of the wall seen behind a face, or 0: the farthest line of points below the band
// along behind_share of the face, not seen in the band (a wall's other face is) unless as a face
// of this side, and not behind a face of the other side.
double wall_depth(const DirectionFrame& frame, const Span& f, const std::vector<Face>& faces,
                  const WallOptions& o) {
    const Behind pts = points_behind(frame, f, o);
    if (pts.depth.size() < 20) return 0;
    for (double d = o.behind_max_m; d >= o.behind_min_m; d -= o.offset_bin) {
        if (share_at(pts, f, d, false, o) < o.behind_share) continue;
        const double depth = refine_depth(pts, d, o.inlier_distance);
        if (share_at(pts, f, depth, false, o) < o.behind_share) continue;
        if (seen_through(frame, f, pts, depth, o) < o.behind_share) return 0;
        // Seen in the band too: the other face of a wall, unless it is a face of this side (the
        // wall seen above or beside the front).
        if (share_at(pts, f, depth, true, o) >= 0.2 &&
            !face_at(frame, f, depth, faces, o.inlier_distance))
            return 0;
        return blocked(frame, f, depth, faces, o.inlier_distance) ? 0 : depth;
    }
    return 0;
}

// Faces of one side that overlap along the line within the merge distance: one face.
void merge_coincident(const DirectionFrame& frame, const WallOptions& options,
                      std::vector<Face>& faces) {
    for (std::size_t i = 0; i < faces.size(); ++i) {
        for (std::size_t j = i + 1; j < faces.size(); ++j) {
            const Span a = span_of(frame, faces[i]), b = span_of(frame, faces[j]);
            if (a.side != b.side || std::abs(a.u - b.u) > options.merge_distance) continue;
            if (b.s0 > a.s1 + options.gap_bridge || a.s0 > b.s1 + options.gap_bridge) continue;
            Face& f = faces[i];
            const double wa = f.length(), wb = faces[j].length();
            f.offset = (f.offset * wa + faces[j].offset * wb) / (wa + wb);
            f.s_min = std::min(f.s_min, faces[j].s_min);
            f.s_max = std::max(f.s_max, faces[j].s_max);
            f.inliers += faces[j].inliers;
            faces.erase(faces.begin() + static_cast<long>(j));
            j = i;
        }
    }
}

}  // namespace

void move_fronts_to_walls(const DirectionFrame& frame, const WallOptions& options,
                          std::vector<Face>& faces) {
    bool moved = false;
    const std::vector<Face> seen = faces;
    for (Face& f : faces) {
        const Span sp = span_of(frame, f);
        const double depth = wall_depth(frame, sp, seen, options);
        if (depth <= 0) continue;
        f.offset -= depth;  // the offset grows along the free side: the wall is behind
        moved = true;
    }
    if (moved) merge_coincident(frame, options, faces);
}

}  // namespace floorscan::walls::detail
