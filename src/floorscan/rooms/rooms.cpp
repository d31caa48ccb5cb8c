#include "floorscan/rooms/rooms.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "floorscan/core/error.h"

namespace floorscan::rooms {

using walls::Face;
using walls::Raster;

void RoomOptions::validate() const {
    auto bad = [](const char* what) { throw UsageError("rooms", "", "", what); };
    if (!(cell >= 0.01 && cell <= 0.2)) bad("cell must be in [0.01, 0.2] m");
    if (free_close_cells < 0 || wall_pixels < 1) bad("free_close_cells >= 0, wall_pixels >= 1");
    if (!(wall_extension >= 0 && min_area >= 0 && snap_distance > 0)) {
        bad("wall_extension, min_area >= 0 and snap_distance > 0");
    }
    if (!(min_wall_contact >= 0 && min_wall_contact <= 1))
        bad("min_wall_contact must be in [0, 1]");
    if (!(min_free_share >= 0 && min_free_share <= 1)) bad("min_free_share must be in [0, 1]");
    if (!(snap_angle_deg > 0 && snap_angle_deg < 45)) bad("snap_angle_deg must be in (0, 45)");
    if (!(open_side_reach >= 0 && open_side_clip > 0))
        bad("open_side_reach >= 0 and open_side_clip > 0");
    if (!(ceiling_search_above_m >= 0)) bad("ceiling_search_above_m must be >= 0");
}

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

// Snaps a raster outline (CCW) to the face lines; returns the regularised polygon.
std::vector<Vec2d> regularise(const std::vector<Vec2d>& outline, const std::vector<Face>& faces,
                              const std::vector<walls::Direction>& directions,
                              const RoomOptions& options) {
    const std::size_t n = outline.size();
    const double snap_sin = std::sin(options.snap_angle_deg * M_PI / 180);
    std::vector<Line> lines;
    for (std::size_t i = 0; i < n; ++i) {
        Vec2d a = outline[i], b = outline[(i + 1) % n];
        Vec2d dir = b - a;
        double length = dir.norm();
        if (length < 1e-9) continue;
        dir /= length;
        Vec2d left(-dir.y(), dir.x());
        Vec2d mid = 0.5 * (a + b);
        Line line;
        line.point = mid;
        line.dir = dir;
        double best = options.snap_distance;
        for (std::size_t f = 0; f < faces.size(); ++f) {
            const Face& face = faces[f];
            if (std::abs(dir.dot(face.normal)) > snap_sin || face.normal.dot(left) < 0.9) continue;
            double dist = face.normal.dot(mid) - face.offset;  // > 0: ahead of the face, inside
            if (dist < -0.05 || dist > best) continue;
            double sa = face.s_of(a), sb = face.s_of(b);
            double lo = std::min(sa, sb), hi = std::max(sa, sb);
            double ov = std::min(hi, face.s_max + 0.3) - std::max(lo, face.s_min - 0.3);
            if (ov < 0.5 * (hi - lo)) continue;
            best = dist;
            line.face = static_cast<int>(f);
        }
        if (line.face >= 0) {
            const Face& face = faces[line.face];
            line.point = face.offset * face.normal;
            line.dir = face.tangent() * (face.tangent().dot(dir) >= 0 ? 1.0 : -1.0);
        } else {
            for (const auto& d : directions) {
                Vec2d t(-std::sin(d.angle), std::cos(d.angle));
                if (std::abs(cross2(t, dir)) < std::sin(5 * M_PI / 180)) {
                    line.dir = t * (t.dot(dir) >= 0 ? 1.0 : -1.0);
                    break;
                }
            }
        }
        lines.push_back(line);
    }
    // The raster vertex between line i and i+1 is outline[i+1] in the original order; keep it
    // beside each line to resolve near-parallel neighbours.
    struct Item {
        Line line;
        Vec2d start, end;  // outline span it covers
    };
    std::vector<Item> items;
    for (std::size_t i = 0, k = 0; i < n; ++i) {
        Vec2d a = outline[i], b = outline[(i + 1) % n];
        if ((b - a).norm() < 1e-9) continue;
        items.push_back({lines[k++], a, b});
    }
    bool changed = true;
    while (changed && items.size() > 3) {
        changed = false;
        for (std::size_t i = 0; i < items.size() && items.size() > 3; ++i) {
            Item& cur = items[i];
            Item& next = items[(i + 1) % items.size()];
            if (cur.line.face >= 0 && cur.line.face == next.line.face) {
                cur.end = next.end;
                items.erase(items.begin() + static_cast<long>((i + 1) % items.size()));
                changed = true;
                break;
            }
            // Corner chamfers of the raster: short unsnapped edges between two snapped lines
            // that cross.
            Item& prev = items[(i + items.size() - 1) % items.size()];
            double length = (cur.end - cur.start).norm();
            Vec2d corner;
            if (cur.line.face < 0 && length < 0.7 && prev.line.face >= 0 && next.line.face >= 0 &&
                std::abs(cross2(prev.line.dir, next.line.dir)) > std::sin(20 * M_PI / 180) &&
                intersect(prev.line, next.line, corner) && (corner - cur.start).norm() < 0.5 &&
                (corner - cur.end).norm() < 0.5) {
                prev.end = cur.end;
                items.erase(items.begin() + static_cast<long>(i));
                changed = true;
                break;
            }
            // Unsnapped short edges parallel to a neighbour on the same line: fold them in.
            if (cur.line.face < 0 && length < 0.2 && next.line.face < 0 &&
                std::abs(cross2(cur.line.dir, next.line.dir)) < 0.05) {
                cur.end = next.end;
                cur.line.point = 0.5 * (cur.start + cur.end);
                items.erase(items.begin() + static_cast<long>((i + 1) % items.size()));
                changed = true;
                break;
            }
        }
    }
    std::vector<Vec2d> poly;
    for (std::size_t i = 0; i < items.size(); ++i) {
        const Item& cur = items[i];
        const Item& next = items[(i + 1) % items.size()];
        const Vec2d v = cur.end;  // raster vertex between them
        Vec2d x;
        if (std::abs(cross2(cur.line.dir, next.line.dir)) > std::sin(20 * M_PI / 180) &&
            intersect(cur.line, next.line, x) && (x - v).norm() < 0.6) {
            poly.push_back(x);
        } else {
            poly.push_back(project(cur.line, v));
            poly.push_back(project(next.line, v));
        }
    }
    return clean_polygon(poly);
}

// The outline of a space the walls do not close: the rectangle along the first dominant direction
// over the robust extent (1 to 99 %) of its observed cells, so that partial scans still give a
// room whose open sides run along the edge of the seen floor; regularise() then moves the sides
// that have walls onto them.
// A face within this of the far face is that wall's other face (m); one this far inside the
// seen floor's edge still bounds it (m).
constexpr double kBlockMargin = 0.05;
constexpr double kNearSide = 0.3;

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

}  // namespace

RoomSegmentation segment_rooms(const std::vector<Face>& faces,
                               const std::vector<walls::Direction>& directions,
                               const Raster& free_space, const RoomOptions& options,
                               const Vec2d* viewpoint) {
    options.validate();
    RoomSegmentation out;
    out.free = free_space;
    out.walls = free_space.like(CV_8U);
    auto is_free = [&](const Vec2d& p) {
        cv::Point px = free_space.pixel_of(p);
        return free_space.contains(px.y, px.x) &&
               free_space.image.at<std::uint8_t>(px.y, px.x) != 0;
    };
    // How far a face may be drawn past its end: into walls and outside (convex corners, faces
    // stopping short of the corner), but not on into open floor (reflex corners, open ends).
    auto extension = [&](const Face& f, double s_end, double sign) {
        const double probe = 1.5 * free_space.cell;
        double step = 0.5 * free_space.cell, e = 0;
        for (; e < options.wall_extension; e += step) {
            Vec2d q = f.at(s_end + sign * (e + step));
            if (is_free(q + probe * f.normal) && is_free(q - probe * f.normal)) break;
        }
        return e;
    };
    for (const auto& f : faces) {
        Vec2d a = f.at(f.s_min - extension(f, f.s_min, -1)),
              b = f.at(f.s_max + extension(f, f.s_max, 1));
        cv::line(out.walls.image, out.walls.pixel_of(a), out.walls.pixel_of(b), cv::Scalar(255),
                 options.wall_pixels, cv::LINE_8);
    }
    // Spaces the walls enclose are rooms when enough of them was seen as floor or ceiling (sparse
    // scans see little floor far from the sensor); spaces open to the outside keep only their
    // observed part.
    cv::Mat rooms_mask = cv::Mat::zeros(free_space.rows(), free_space.cols(), CV_8U);
    // Real single-position scans also see floor beyond the walls (through openings, at grazing
    // angles), as sparse scan rings that join the room to the outside. Open spaces keep only the
    // solidly observed floor: cells near a 0.5 m neighbourhood that is nearly all free.
    cv::Mat solid;
    {
        const int window = std::max(3, static_cast<int>(std::lround(0.5 / free_space.cell)) | 1);
        cv::Mat share;
        cv::boxFilter(free_space.image, share, CV_32F, cv::Size(window, window), cv::Point(-1, -1),
                      true, cv::BORDER_CONSTANT);
        solid = (share >= 0.9f * 255) & (free_space.image != 0);
        // The window shrinks the solid floor near walls; grow it back over the free cells.
        cv::Mat square = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(window, window));
        cv::dilate(solid, solid, square);
        solid &= free_space.image != 0;
    }
    {
        cv::Mat open = out.walls.image == 0;
        cv::Mat enclosed;
        int n = cv::connectedComponents(open, enclosed, 4, CV_32S);
        std::vector<int> area(n, 0), seen(n, 0);
        std::vector<bool> border(n, false);
        for (int r = 0; r < enclosed.rows; ++r) {
            for (int c = 0; c < enclosed.cols; ++c) {
                int k = enclosed.at<int>(r, c);
                ++area[k];
                seen[k] += free_space.image.at<std::uint8_t>(r, c) != 0;
                if (r == 0 || c == 0 || r == enclosed.rows - 1 || c == enclosed.cols - 1)
                    border[k] = true;
            }
        }
        for (int r = 0; r < enclosed.rows; ++r) {
            for (int c = 0; c < enclosed.cols; ++c) {
                int k = enclosed.at<int>(r, c);
                if (out.walls.image.at<std::uint8_t>(r, c)) continue;
                bool whole = !border[k] && seen[k] >= options.min_free_share * area[k];
                if (whole) {
                    rooms_mask.at<std::uint8_t>(r, c) = 255;
                } else if (solid.at<std::uint8_t>(r, c)) {
                    rooms_mask.at<std::uint8_t>(r, c) = 128;
                }
            }
        }
    }
    cv::Mat labels, stats, centroids;
    int count = cv::connectedComponentsWithStats(rooms_mask, labels, stats, centroids, 4, CV_32S);
    out.labels = free_space.like(CV_32S);
    const double cell_area = free_space.cell * free_space.cell;
    struct Found {
        model::Room room;
        int label;
    };
    std::vector<Found> found;
    for (int k = 1; k < count; ++k) {
        if (stats.at<int>(k, cv::CC_STAT_AREA) * cell_area < options.min_area) continue;
        int x = stats.at<int>(k, cv::CC_STAT_LEFT), y = stats.at<int>(k, cv::CC_STAT_TOP);
        int w = stats.at<int>(k, cv::CC_STAT_WIDTH), h = stats.at<int>(k, cv::CC_STAT_HEIGHT);
        if (x == 0 || y == 0 || x + w >= labels.cols || y + h >= labels.rows) continue;
        cv::Mat mask = (labels == k);
        std::vector<std::vector<cv::Point>> contours;
        cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
        if (contours.empty()) continue;
        auto& contour =
            *std::max_element(contours.begin(), contours.end(),
                              [](const auto& a, const auto& b) { return a.size() < b.size(); });
        // Outside spaces seen through openings are not bounded by walls.
        int touching = 0;
        for (const auto& p : contour) {
            bool near = false;
            for (int dy = -2; dy <= 2 && !near; ++dy) {
                for (int dx = -2; dx <= 2 && !near; ++dx) {
                    int r = p.y + dy, c = p.x + dx;
                    near = out.walls.contains(r, c) && out.walls.image.at<std::uint8_t>(r, c) != 0;
                }
            }
            touching += near;
        }
        // A partial scan's room is bounded by walls on some sides only; the rest is the edge of
        // the seen floor.
        const bool open = !directions.empty() &&
                          cv::countNonZero(mask & (rooms_mask == 128)) > cv::countNonZero(mask) / 2;
        const double contact = open ? 0.3 * options.min_wall_contact : options.min_wall_contact;
        if (touching < contact * static_cast<double>(contour.size())) continue;
        // With so little wall, small open pieces are mostly scraps of floor beside the room.
        if (open && stats.at<int>(k, cv::CC_STAT_AREA) * cell_area < 2 * options.min_area) continue;
        std::vector<Vec2d> outline;
        if (open) {
            // Arms reaching through doorways into neighbouring space are narrower than a room.
            const int side = static_cast<int>(std::lround(1.0 / free_space.cell)) | 1;
            cv::Mat body;
            cv::morphologyEx(mask, body, cv::MORPH_OPEN,
                             cv::getStructuringElement(cv::MORPH_RECT, cv::Size(side, side)));
            outline = observed_rectangle(cv::countNonZero(body) > 0 ? body : mask, free_space,
                                         directions, faces, options);
        } else {
            std::vector<cv::Point> approx;
            cv::approxPolyDP(contour, approx, 1.5, true);
            for (const auto& p : approx) outline.push_back(free_space.center_of(p.y, p.x));
        }
        if (outline.size() < 3) continue;
        if (model::polygon_area(outline) < 0) std::reverse(outline.begin(), outline.end());
        double raster_area = stats.at<int>(k, cv::CC_STAT_AREA) * cell_area;
        std::vector<Vec2d> polygon = regularise(outline, faces, directions, options);
        double area = polygon.size() >= 3 ? model::polygon_area(polygon) : 0;
        if (!(area > 0.7 * raster_area && area < 1.6 * raster_area + 1.0)) polygon = outline;
        // A single-position scan sees open spaces other than its own only through openings: a
        // glimpse of floor whose far sides were never seen, not a room to measure.
        // (A half-space scan stands at the edge of what it saw.)
        if (open && viewpoint && !model::point_in_polygon(*viewpoint, polygon)) {
            double nearest = std::numeric_limits<double>::infinity();
            for (std::size_t i = 0; i < polygon.size(); ++i) {
                nearest = std::min(nearest,
                                   model::distance_to_segment(*viewpoint, polygon[i],
                                                              polygon[(i + 1) % polygon.size()]));
            }
            if (nearest > 1.0) continue;
        }
        Found f;
        f.room.polygon = polygon;
        f.label = k;
        model::finish_room_geometry(f.room);
        found.push_back(f);
    }
    std::sort(found.begin(), found.end(),
              [](const Found& a, const Found& b) { return a.room.area_m2 > b.room.area_m2; });
    int room_number = 0, corridor_number = 0;
    for (std::size_t i = 0; i < found.size(); ++i) {
        model::Room& room = found[i].room;
        room.id = "r" + std::to_string(i + 1);
        bool corridor = room.width_m < options.corridor_max_width &&
                        room.length_m >= options.corridor_min_aspect * room.width_m;
        room.name = corridor ? (corridor_number++ ? "Corridor " + std::to_string(corridor_number)
                                                  : "Corridor")
                             : "Room " + std::to_string(++room_number);
        out.labels.image.setTo(static_cast<int>(i + 1), labels == found[i].label);
        out.rooms.push_back(room);
    }
    return out;
}

void assign_ceilings(RoomSegmentation& segmentation, const PointCloud& levelled, double floor_z,
                     double z_from, double z_to) {
    std::vector<std::vector<float>> heights(segmentation.rooms.size());
    const Raster& labels = segmentation.labels;
    for (std::size_t i = 0; i < levelled.size(); ++i) {
        const Vec3f& p = levelled.positions[i];
        if (p.z() < z_from || p.z() > z_to || std::abs(levelled.normals[i].z()) < 0.7f) continue;
        cv::Point px = labels.pixel_of(Vec2d(p.x(), p.y()));
        if (!labels.contains(px.y, px.x)) continue;
        int label = labels.image.at<int>(px.y, px.x);
        if (label > 0) heights[label - 1].push_back(p.z());
    }
    for (std::size_t r = 0; r < heights.size(); ++r) {
        auto& h = heights[r];
        model::Room& room = segmentation.rooms[r];
        if (h.empty()) {
            room.ceiling_height_m = room.ceiling_min_m = room.ceiling_max_m = z_to - floor_z;
            continue;
        }
        std::sort(h.begin(), h.end());
        auto q = [&](double f) {
            return h[static_cast<std::size_t>(f * (h.size() - 1))] - floor_z;
        };
        room.ceiling_height_m = q(0.5);
        room.ceiling_min_m = q(0.05);
        room.ceiling_max_m = q(0.95);
    }
}

}  // namespace floorscan::rooms
