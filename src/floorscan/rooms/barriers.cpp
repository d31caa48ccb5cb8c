#include "floorscan/rooms/barriers.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <optional>

namespace floorscan::rooms {

using walls::Face;
using walls::Raster;

namespace {

// A face's end moves this far at most to close a doorway: along its line to the next face on the
// same line (a wall with a doorway, an opening without a lintel), or across to a face it points
// at (a doorway between a wall's end and the wall across). Farther gaps are open plan.
constexpr double kMaxCollinearGap = 1.6;  // m
constexpr double kMaxCrossingGap = 1.1;   // m
constexpr double kSameLine = 0.13;        // m, offsets of one wall line (both faces of a wall)
// A longer gap closes when along at most this share of it the floor is seen on both sides.
constexpr double kMaxOpenShare = 0.2;

bool is_free(const Raster& free, const Vec2d& p) {
    const cv::Point px = free.pixel_of(p);
    return free.contains(px.y, px.x) && free.image.at<std::uint8_t>(px.y, px.x) != 0;
}
// How far face `f` may be drawn past its end: into walls and outside (convex corners, faces
// stopping short of the corner), but not on into open floor (reflex corners, open ends).
double extension(const Face& f, double s_end, double sign, const Raster& free,
                 const RoomOptions& options) {
    const double probe = 1.5 * free.cell, step = 0.5 * free.cell;
    double e = 0;
    for (; e < options.wall_extension; e += step) {
        const Vec2d q = f.at(s_end + sign * (e + step));
        if (is_free(free, q + probe * f.normal) && is_free(free, q - probe * f.normal)) break;
    }
    return e;
}

// The nearest doorway-sized gap ahead of face f's end at `s_end` (outward `sign`): the point the
// gap closes onto, or nothing.
std::optional<Vec2d> doorway_from(const Face& f, double s_end, double sign,
                                  const std::vector<Face>& faces) {
    const Vec2d end = f.at(s_end), out = sign * f.tangent();
    double best = std::numeric_limits<double>::infinity();
    std::optional<Vec2d> target;
    for (const Face& g : faces) {
        if (&g == &f) continue;
        const double along = std::abs(f.normal.dot(g.normal));
        if (along > std::cos(5 * M_PI / 180)) {
            // On the same wall line: the gap to g's nearer end.
            if (std::abs(f.normal.dot(g.start()) - f.offset) > kSameLine) continue;
            const double a = out.dot(g.start() - end), b = out.dot(g.end() - end);
            const double gap = std::min(a, b);
            if (gap > 0.05 && gap <= kMaxCollinearGap && gap < best) {
                best = gap;
                target = end + gap * out;
            }
        } else if (along < std::cos(30 * M_PI / 180)) {
            // Across: where the line ahead of the end meets g within its extent.
            const double den = g.normal.dot(out);
            if (std::abs(den) < 1e-9) continue;
            const double t = (g.offset - g.normal.dot(end)) / den;
            const Vec2d hit = end + t * out;
            const double s = g.s_of(hit);
            if (t > 0.05 && t <= kMaxCrossingGap && t < best && s >= g.s_min - 0.1 &&
                s <= g.s_max + 0.1) {
                best = t;
                target = hit;
            }
        }
    }
    return target;
}

// The free run (m) through `p` along `dir` until a wall on either side, counted up to `cap`.
double free_run(const Vec2d& p, const Vec2d& dir, const cv::Mat& walls, const Raster& raster,
                double cap) {
    const double step = 0.5 * raster.cell;
    double run = 0;
    for (double sign : {-1.0, 1.0}) {
        for (double t = step; run < cap; t += step) {
            const cv::Point px = raster.pixel_of(p + sign * t * dir);
            if (!raster.contains(px.y, px.x) || walls.at<std::uint8_t>(px.y, px.x)) break;
            run += step;
        }
    }
    return run;
}

// A doorway narrows the floor: beside it the space is wider than the gap on both sides. Where one
// side is no wider (the arm of an L-shaped corridor past a wall's end), the gap is the passage
// going on, not a doorway between two rooms.
bool narrows(const Vec2d& a, const Vec2d& b, const cv::Mat& walls, const Raster& raster) {
    constexpr double kBeside = 0.5, kWider = 0.15;  // m
    const double gap = (b - a).norm();
    if (!(gap > 0)) return false;
    const Vec2d dir = (b - a) / gap, normal(-dir.y(), dir.x()), mid = 0.5 * (a + b);
    for (double side : {-1.0, 1.0}) {
        const double cap = gap + 2 * kWider;
        if (free_run(mid + side * kBeside * normal, dir, walls, raster, cap) <= gap + kWider)
            return false;
    }
    return true;
}

// The share of points along the path through `points` where the floor is seen on both sides
// (free within 1.5 cells either way across the path): 0 where the path runs along a wall's
// unseen back or outside, near 1 across open floor.
double both_sides_free(const std::vector<Vec2d>& points, const Raster& free) {
    const double probe = 1.5 * free.cell, step = 0.5 * free.cell;
    int samples = 0, both = 0;
    for (std::size_t i = 0; i + 1 < points.size(); ++i) {
        const Vec2d d = points[i + 1] - points[i];
        const double length = d.norm();
        if (!(length > 0)) continue;
        const Vec2d normal(-d.y() / length, d.x() / length);
        for (double t = 0; t <= length; t += step) {
            const Vec2d q = points[i] + (t / length) * d;
            both += is_free(free, q + probe * normal) && is_free(free, q - probe * normal);
            ++samples;
        }
    }
    return samples ? static_cast<double>(both) / samples : 1.0;
}

// The shortest gap ahead of face f's end at `s_end` (outward `sign`) to another face, up to
// `reach`: along the line to the next face on it, across to the face it points at, or round a
// convex corner (each face on the other's free side) to the face whose line it meets beyond that
// face's end. The path from the end to the face, or empty.
std::vector<Vec2d> gap_from(const Face& f, double s_end, double sign,
                            const std::vector<Face>& faces, double reach) {
    const Vec2d end = f.at(s_end), out = sign * f.tangent();
    double best = std::numeric_limits<double>::infinity();
    std::vector<Vec2d> path;
    for (const Face& g : faces) {
        if (&g == &f) continue;
        const double along = std::abs(f.normal.dot(g.normal));
        if (along > std::cos(5 * M_PI / 180)) {
            if (std::abs(f.normal.dot(g.start()) - f.offset) > kSameLine) continue;
            const double gap = std::min(out.dot(g.start() - end), out.dot(g.end() - end));
            if (gap > 0.05 && gap <= reach && gap < best) {
                best = gap;
                path = {end, end + gap * out};
            }
            continue;
        }
        if (along > std::cos(30 * M_PI / 180)) continue;
        const double den = g.normal.dot(out);
        if (std::abs(den) < 1e-9) continue;
        const double t = (g.offset - g.normal.dot(end)) / den;
        if (!(t > 0.05 && t <= reach)) continue;
        const Vec2d hit = end + t * out;
        const double s = g.s_of(hit);
        const double beyond = std::max({0.0, g.s_min - s, s - g.s_max});
        if (beyond <= 0.1) {
            if (t < best) {
                best = t;
                path = {end, hit};
            }
            continue;
        }
        const Vec2d g_end = s < g.s_min ? g.start() : g.end();
        const bool convex =
            f.normal.dot(g_end) - f.offset > -0.05 && g.normal.dot(end) - g.offset > -0.05;
        if (convex && beyond <= reach && t + beyond < best) {
            best = t + beyond;
            path = {end, hit, g_end};
        }
    }
    return path;
}

// Gaps longer than a doorway where the floor is not seen on both sides (the wall's face was
// missed there: windows, a coarse mesh, a sparse far wall), closed along the faces' lines.
void close_unseen_gaps(const std::vector<Face>& faces, const Raster& free,
                       const RoomOptions& options, cv::Mat& closures) {
    for (const Face& f : faces) {
        for (double sign : {-1.0, 1.0}) {
            const double s_end = sign < 0 ? f.s_min : f.s_max;
            const auto path = gap_from(f, s_end, sign, faces, options.max_unseen_gap_m);
            if (path.empty() || both_sides_free(path, free) > kMaxOpenShare) continue;
            for (std::size_t i = 0; i + 1 < path.size(); ++i) {
                cv::line(closures, free.pixel_of(path[i]), free.pixel_of(path[i + 1]),
                         cv::Scalar(255), options.wall_pixels, cv::LINE_8);
            }
        }
    }
}

}  // namespace

// The faces drawn over their supported length and extensions (CV_8U, 255 on walls).
cv::Mat draw_faces(const std::vector<Face>& faces, const Raster& free, const RoomOptions& options) {
    cv::Mat walls = cv::Mat::zeros(free.rows(), free.cols(), CV_8U);
    for (const auto& f : faces) {
        const Vec2d a = f.at(f.s_min - extension(f, f.s_min, -1, free, options));
        const Vec2d b = f.at(f.s_max + extension(f, f.s_max, 1, free, options));
        cv::line(walls, free.pixel_of(a), free.pixel_of(b), cv::Scalar(255), options.wall_pixels,
                 cv::LINE_8);
    }
    return walls;
}

// Doorway closures (CV_8U, 255): segments across the doorway-sized gaps ahead of the faces'
// ends, so that rooms joined by a doorway without a seen lintel stay apart.
cv::Mat draw_closures(const std::vector<Face>& faces, const cv::Mat& walls, const Raster& free,
                      const RoomOptions& options) {
    cv::Mat closures = cv::Mat::zeros(free.rows(), free.cols(), CV_8U);
    close_unseen_gaps(faces, free, options, closures);
    for (const Face& f : faces) {
        for (double sign : {-1.0, 1.0}) {
            const double s_end = sign < 0 ? f.s_min : f.s_max;
            const auto target = doorway_from(f, s_end, sign, faces);
            if (!target || !narrows(f.at(s_end), *target, walls, free)) continue;
            cv::line(closures, free.pixel_of(f.at(s_end)), free.pixel_of(*target), cv::Scalar(255),
                     options.wall_pixels, cv::LINE_8);
        }
    }
    return closures;
}

}  // namespace floorscan::rooms
