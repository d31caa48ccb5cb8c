#include "floorscan/rooms/outline.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace floorscan::rooms {

using walls::Face;
using walls::Raster;

namespace {

struct Line {
    Vec2d point = Vec2d::Zero();
    Vec2d dir = Vec2d::UnitX();  // unit
    int face = -1;               // the face it comes from, or -1 (outline edge)
};

bool intersect(const Line& a, const Line& b, Vec2d& out) {
    double den = a.dir.x() * b.dir.y() - a.dir.y() * b.dir.x();
    if (std::abs(den) < 1e-9) return false;
    Vec2d w = b.point - a.point;
    double t = (w.x() * b.dir.y() - w.y() * b.dir.x()) / den;
    out = a.point + t * a.dir;
    return true;
}

Vec2d project(const Line& line, const Vec2d& p) {
    return line.point + (p - line.point).dot(line.dir) * line.dir;
}

double cross2(const Vec2d& a, const Vec2d& b) { return a.x() * b.y() - a.y() * b.x(); }

std::vector<Vec2d> clean_polygon(std::vector<Vec2d> poly) {
    bool changed = true;
    while (changed && poly.size() >= 3) {
        changed = false;
        for (std::size_t i = 0; i < poly.size() && poly.size() >= 3; ++i) {
            const Vec2d& prev = poly[(i + poly.size() - 1) % poly.size()];
            const Vec2d& cur = poly[i];
            const Vec2d& next = poly[(i + 1) % poly.size()];
            double a = (cur - prev).norm(), b = (next - cur).norm();
            bool duplicate = a < 0.01;
            bool collinear = a > 0 && b > 0 &&
                             std::abs(cross2(cur - prev, next - cur)) < 0.01 * a * b &&
                             (cur - prev).dot(next - cur) > 0;
            if (duplicate || collinear) {
                poly.erase(poly.begin() + static_cast<long>(i));
                changed = true;
            }
        }
    }
    return poly;
}

// A face within this of the far face is that wall's other face (m); one this far inside the
// seen floor's edge still bounds it (m).
constexpr double kBlockMargin = 0.05;
constexpr double kNearSide = 0.3;

// How much of [lo, hi] along `face` the faces on its line (same side, within 5 cm: one wall's
// face found in pieces between windows or gaps of a coarse mesh) cover, each reaching 0.3 m past
// its ends.
double line_overlap(const std::vector<Face>& faces, const Face& face, double lo, double hi) {
    std::vector<std::pair<double, double>> spans;
    for (const Face& g : faces) {
        if (g.normal.dot(face.normal) < 0.999 || std::abs(g.offset - face.offset) > 0.05) continue;
        const double a = std::max(lo, g.s_min - 0.3), b = std::min(hi, g.s_max + 0.3);
        if (b > a) spans.emplace_back(a, b);
    }
    std::sort(spans.begin(), spans.end());
    double covered = 0, reach = lo;
    for (const auto& [a, b] : spans) {
        covered += std::max(0.0, b - std::max(a, reach));
        reach = std::max(reach, b);
    }
    return covered;
}

// The line one raster edge a -> b (the room on its left) snaps to: the nearest face within the
// snap distance that faces into the room and overlaps the edge, else a wall direction within 5°,
// else the edge itself.
Line snap_edge(const Vec2d& a, const Vec2d& b, const std::vector<Face>& faces,
               const std::vector<walls::Direction>& directions, const RoomOptions& options) {
    const double snap_sin = std::sin(options.snap_angle_deg * M_PI / 180);
    Vec2d dir = (b - a).normalized();
    Vec2d left(-dir.y(), dir.x());
    Vec2d mid = 0.5 * (a + b);
    Line line;
    line.point = mid;
    line.dir = dir;
    // A face that runs along half of the edge by itself first; else one of the faces of a wall
    // line found in pieces that together do (not a short doubled face beside a long one).
    for (const bool pieces : {false, true}) {
        double best = options.snap_distance;
        for (std::size_t f = 0; f < faces.size(); ++f) {
            const Face& face = faces[f];
            if (std::abs(dir.dot(face.normal)) > snap_sin || face.normal.dot(left) < 0.9) continue;
            double dist = face.normal.dot(mid) - face.offset;  // > 0: ahead of the face, inside
            if (dist < -0.05 || dist > best) continue;
            double sa = face.s_of(a), sb = face.s_of(b);
            double lo = std::min(sa, sb), hi = std::max(sa, sb);
            const double ov = pieces
                                  ? line_overlap(faces, face, lo, hi)
                                  : std::min(hi, face.s_max + 0.3) - std::max(lo, face.s_min - 0.3);
            if (ov < 0.5 * (hi - lo)) continue;
            best = dist;
            line.face = static_cast<int>(f);
        }
        if (line.face >= 0) break;
    }
    if (line.face >= 0) {
        const Face& face = faces[static_cast<std::size_t>(line.face)];
        line.point = face.offset * face.normal;
        line.dir = face.tangent() * (face.tangent().dot(dir) >= 0 ? 1.0 : -1.0);
        return line;
    }
    for (const auto& d : directions) {
        Vec2d t(-std::sin(d.angle), std::cos(d.angle));
        if (std::abs(cross2(t, dir)) < std::sin(5 * M_PI / 180)) {
            line.dir = t * (t.dot(dir) >= 0 ? 1.0 : -1.0);
            break;
        }
    }
    return line;
}

// A snapped line and the span of the raster outline it covers.
struct SnappedEdge {
    Line line;
    Vec2d start, end;
};

// One merge of neighbouring edges, if any applies at i: two edges on one face; a raster corner
// chamfer (a short unsnapped edge between two snapped lines that cross near it); a short
// unsnapped edge parallel to its unsnapped neighbour.
bool merge_at(std::vector<SnappedEdge>& edges, std::size_t i) {
    const std::size_t n = edges.size();
    SnappedEdge& cur = edges[i];
    SnappedEdge& next = edges[(i + 1) % n];
    SnappedEdge& prev = edges[(i + n - 1) % n];
    auto erase = [&](std::size_t k) { edges.erase(edges.begin() + static_cast<long>(k)); };
    if (cur.line.face >= 0 && cur.line.face == next.line.face) {
        cur.end = next.end;
        erase((i + 1) % n);
        return true;
    }
    const double length = (cur.end - cur.start).norm();
    Vec2d corner;
    if (cur.line.face < 0 && length < 0.7 && prev.line.face >= 0 && next.line.face >= 0 &&
        std::abs(cross2(prev.line.dir, next.line.dir)) > std::sin(20 * M_PI / 180) &&
        intersect(prev.line, next.line, corner) && (corner - cur.start).norm() < 0.5 &&
        (corner - cur.end).norm() < 0.5) {
        prev.end = cur.end;
        erase(i);
        return true;
    }
    if (cur.line.face < 0 && length < 0.2 && next.line.face < 0 &&
        std::abs(cross2(cur.line.dir, next.line.dir)) < 0.05) {
        cur.end = next.end;
        cur.line.point = 0.5 * (cur.start + cur.end);
        erase((i + 1) % n);
        return true;
    }
    return false;
}

// The polygon of the snapped edges: neighbours meet where their lines cross near the raster
// vertex between them, else each is closed at that vertex's projection.
std::vector<Vec2d> corners_of(const std::vector<SnappedEdge>& edges) {
    std::vector<Vec2d> poly;
    for (std::size_t i = 0; i < edges.size(); ++i) {
        const SnappedEdge& cur = edges[i];
        const SnappedEdge& next = edges[(i + 1) % edges.size()];
        const Vec2d v = cur.end;
        Vec2d x;
        if (std::abs(cross2(cur.line.dir, next.line.dir)) > std::sin(20 * M_PI / 180) &&
            intersect(cur.line, next.line, x) && (x - v).norm() < 0.6) {
            poly.push_back(x);
        } else {
            poly.push_back(project(cur.line, v));
            poly.push_back(project(next.line, v));
        }
    }
    return poly;
}

}  // namespace

// Snaps a raster outline (CCW) to the face lines; returns the regularised polygon.
std::vector<Vec2d> regularise(const std::vector<Vec2d>& outline, const std::vector<Face>& faces,
                              const std::vector<walls::Direction>& directions,
                              const RoomOptions& options) {
    std::vector<SnappedEdge> edges;
    for (std::size_t i = 0; i < outline.size(); ++i) {
        const Vec2d& a = outline[i];
        const Vec2d& b = outline[(i + 1) % outline.size()];
        if ((b - a).norm() < 1e-9) continue;
        edges.push_back({snap_edge(a, b, faces, directions, options), a, b});
    }
    bool changed = true;
    while (changed && edges.size() > 3) {
        changed = false;
        for (std::size_t i = 0; i < edges.size() && edges.size() > 3 && !changed; ++i) {
            changed = merge_at(edges, i);
        }
    }
    return clean_polygon(corners_of(edges));
}

std::vector<Vec2d> observed_rectangle(const cv::Mat& mask, const Raster& raster,
                                      const std::vector<walls::Direction>& directions,
                                      const std::vector<Face>& faces, const RoomOptions& options) {
    const Vec2d n(std::cos(directions[0].angle), std::sin(directions[0].angle));
    const Vec2d t(-n.y(), n.x());
    std::vector<double> us, vs;
    for (int r = 0; r < mask.rows; ++r) {
        for (int c = 0; c < mask.cols; ++c) {
            if (!mask.at<std::uint8_t>(r, c)) continue;
            Vec2d p = raster.center_of(r, c);
            us.push_back(n.dot(p));
            vs.push_back(t.dot(p));
        }
    }
    if (us.size() < 3) return {};
    auto quantile = [](std::vector<double> v, double q) {  // a copy: us[i], vs[i] stay paired
        auto it = v.begin() + static_cast<long>(q * static_cast<double>(v.size() - 1));
        std::nth_element(v.begin(), it, v.end());
        return *it;
    };
    const double half = 0.5 * raster.cell;
    double u0 = quantile(us, 0.01) - half, u1 = quantile(us, 0.99) + half;
    double v0 = quantile(vs, 0.01) - half, v1 = quantile(vs, 0.99) + half;
    // The seen floor of an open space may pass a wall through its gaps (the floor beyond a wall
    // seen through its openings, or past its unseen end) or stop short of a far wall that was
    // seen sparsely: each side moves onto the parallel face, free side in, that runs along half
    // of it (or open_side_clip) inside the rectangle (the longest such), else onto one that runs
    // along a quarter of it (or 1 m) a little outside.
    struct Side {
        double* at;
        Vec2d inward;  // unit, into the rectangle
    };
    Side sides[4] = {{&u0, n}, {&u1, -n}, {&v0, t}, {&v1, -t}};
    for (const Side& side : sides) {
        const bool on_u = std::abs(side.inward.dot(n)) > 0.5;
        const double lo = on_u ? v0 : u0, hi = on_u ? v1 : u1;
        const double centre = on_u ? 0.5 * (u0 + u1) : 0.5 * (v0 + v1);
        const double sign = side.inward.dot(on_u ? n : t);  // +1: the low side
        double clip = std::numeric_limits<double>::quiet_NaN(), extend = clip, clip_overlap = 0;
        for (const Face& f : faces) {
            if (f.normal.dot(side.inward) < 0.99) continue;
            const Vec2d axis = on_u ? t : n;
            const double a = axis.dot(f.start()), b = axis.dot(f.end());
            const double ov =
                std::max(0.0, std::min(hi, std::max(a, b)) - std::max(lo, std::min(a, b)));
            const double at = f.offset * sign;            // the face line in u (or v)
            const double depth = sign * (at - *side.at);  // > 0: inside the rectangle
            // Or a shorter face when the floor beyond it is a side lobe: it fills less than
            // lobe_fill of the rectangle beyond the face (a hall glimpsed through a corridor's
            // side opening, fans of floor through a gap).
            auto lobe = [&] {
                const std::vector<double>& across = on_u ? us : vs;
                const std::vector<double>& along = on_u ? vs : us;
                double beyond = 0;
                for (std::size_t i = 0; i < across.size(); ++i) {
                    if (sign * (across[i] - at) < 0 && along[i] >= lo && along[i] <= hi)
                        beyond += 1;
                }
                const double cell_area = raster.cell * raster.cell;
                return beyond * cell_area < options.lobe_fill * depth * (hi - lo);
            };
            if (depth > 0 && sign * (centre - at) > 0 &&
                (ov >= std::min(options.open_side_clip, 0.5 * (hi - lo)) ||
                 (ov >= options.min_lobe_face && lobe()))) {
                if (std::isnan(clip) || ov > clip_overlap) {
                    clip = at;
                    clip_overlap = ov;
                }
            } else if (depth <= 0 && -depth < options.open_side_reach &&
                       ov >= std::min(1.0, 0.25 * (hi - lo))) {
                if (std::isnan(extend) || sign * (at - extend) > 0) extend = at;
            }
        }
        // Never out through a wall: a long face (either way round) between the side, or just
        // inside it, and the far face means the floor stops at that wall, whose face was too
        // short to clip to (a doorway in it, or one face seen only in part).
        if (std::isnan(clip) && !std::isnan(extend)) {
            for (const Face& f : faces) {
                if (std::abs(f.normal.dot(side.inward)) < 0.99) continue;
                const Vec2d axis = on_u ? t : n;
                const double a = axis.dot(f.start()), b = axis.dot(f.end());
                const double ov =
                    std::max(0.0, std::min(hi, std::max(a, b)) - std::max(lo, std::min(a, b)));
                const double at = f.offset * (f.normal.dot(side.inward) > 0 ? sign : -sign);
                const bool between =
                    sign * (at - extend) > kBlockMargin && sign * (at - *side.at) < kNearSide;
                if (between && ov >= std::min(1.0, 0.25 * (hi - lo))) {
                    extend = std::numeric_limits<double>::quiet_NaN();
                    break;
                }
            }
        }
        if (!std::isnan(clip)) {
            *side.at = clip;
        } else if (!std::isnan(extend)) {
            *side.at = extend;
        }
    }
    std::vector<Vec2d> rect = {u0 * n + v0 * t, u1 * n + v0 * t, u1 * n + v1 * t, u0 * n + v1 * t};
    if (model::polygon_area(rect) < 0) std::reverse(rect.begin(), rect.end());
    return rect;
}

}  // namespace floorscan::rooms
