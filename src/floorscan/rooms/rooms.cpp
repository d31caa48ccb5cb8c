#include "floorscan/rooms/rooms.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <optional>

#include "floorscan/core/error.h"
#include "floorscan/rooms/barriers.h"
#include "floorscan/rooms/outline.h"

namespace floorscan::rooms {

using walls::Face;
using walls::Raster;

RoomOptions RoomOptions::for_spacing(const walls::SampleSpacing& spacing) const {
    RoomOptions o = *this;
    if (spacing.horizontal_m > 0) {
        // Closing by r cells fills gaps up to 2 r cells: the common gaps of random samples
        // reach 1.5 spacings.
        const int cells = static_cast<int>(std::ceil(0.75 * spacing.horizontal_m / cell));
        o.free_close_cells = std::max(free_close_cells, cells);
    }
    o.wall_extension = std::max(wall_extension, 2.5 * spacing.band_m);
    return o;
}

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
    if (!(max_unseen_gap_m >= 0 && max_unseen_gap_m <= 10))
        bad("max_unseen_gap_m must be in [0, 10] m");
}

namespace {

// Leftover floor smaller than this (m2, or this share of the room beside it) joins that room.
constexpr double kMaxSliver = 1.5;
constexpr double kMaxSliverShare = 0.15;
// m, floor open to a room over more than this (wider than a doorway) is part of its space.
constexpr double kMinPassage = 1.6;

// Cells near a 0.5 m neighbourhood that is nearly all free: real single-position scans also
// see floor beyond the walls (through openings, at grazing angles) as sparse scan rings, and
// open spaces keep only this solidly seen floor.
cv::Mat solid_floor(const Raster& free) {
    const int window = std::max(3, static_cast<int>(std::lround(0.5 / free.cell)) | 1);
    cv::Mat share;
    cv::boxFilter(free.image, share, CV_32F, cv::Size(window, window), cv::Point(-1, -1), true,
                  cv::BORDER_CONSTANT);
    cv::Mat solid = (share >= 0.9f * 255) & (free.image != 0);
    // The window shrinks the solid floor near walls; grow it back over the free cells.
    cv::dilate(solid, solid, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(window, window)));
    return solid & (free.image != 0);
}

// The spaces the barriers divide the plan into: 255 where a space is enclosed and seen enough
// to be a room whole, 128 on the solid floor of spaces open to the outside.
cv::Mat candidate_space(const cv::Mat& barriers, const Raster& free, const RoomOptions& options) {
    const cv::Mat solid = solid_floor(free);
    cv::Mat enclosed;
    const int n = cv::connectedComponents(barriers == 0, enclosed, 4, CV_32S);
    std::vector<int> area(n, 0), seen(n, 0);
    std::vector<bool> border(n, false);
    for (int r = 0; r < enclosed.rows; ++r) {
        for (int c = 0; c < enclosed.cols; ++c) {
            const int k = enclosed.at<int>(r, c);
            ++area[k];
            seen[k] += free.image.at<std::uint8_t>(r, c) != 0;
            if (r == 0 || c == 0 || r == enclosed.rows - 1 || c == enclosed.cols - 1)
                border[k] = true;
        }
    }
    cv::Mat space = cv::Mat::zeros(free.rows(), free.cols(), CV_8U);
    for (int r = 0; r < enclosed.rows; ++r) {
        for (int c = 0; c < enclosed.cols; ++c) {
            if (barriers.at<std::uint8_t>(r, c)) continue;
            const int k = enclosed.at<int>(r, c);
            if (!border[k] && seen[k] >= options.min_free_share * area[k]) {
                space.at<std::uint8_t>(r, c) = 255;
            } else if (solid.at<std::uint8_t>(r, c)) {
                space.at<std::uint8_t>(r, c) = 128;
            }
        }
    }
    return space;
}

// The share of a contour's points within two cells of a wall.
double wall_contact(const std::vector<cv::Point>& contour, const cv::Mat& walls) {
    int touching = 0;
    for (const auto& p : contour) {
        bool near = false;
        for (int dy = -2; dy <= 2 && !near; ++dy) {
            for (int dx = -2; dx <= 2 && !near; ++dx) {
                const int r = p.y + dy, c = p.x + dx;
                near = r >= 0 && c >= 0 && r < walls.rows && c < walls.cols &&
                       walls.at<std::uint8_t>(r, c) != 0;
            }
        }
        touching += near;
    }
    return contour.empty() ? 0.0 : touching / static_cast<double>(contour.size());
}

std::vector<cv::Point> largest_contour(const cv::Mat& mask) {
    std::vector<std::vector<cv::Point>> contours;
    cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
    if (contours.empty()) return {};
    return *std::max_element(contours.begin(), contours.end(),
                             [](const auto& a, const auto& b) { return a.size() < b.size(); });
}

// The raster outline of a mask, approximated to 1.5 cells, counter-clockwise in plan.
std::vector<Vec2d> raster_outline(const cv::Mat& mask, const Raster& raster) {
    std::vector<cv::Point> approx;
    const auto contour = largest_contour(mask);
    if (contour.empty()) return {};
    cv::approxPolyDP(contour, approx, 1.5, true);
    std::vector<Vec2d> outline;
    outline.reserve(approx.size());
    for (const auto& p : approx) outline.push_back(raster.center_of(p.y, p.x));
    if (outline.size() >= 3 && model::polygon_area(outline) < 0)
        std::reverse(outline.begin(), outline.end());
    return outline;
}

// The cells inside a polygon (CV_8U, 255), at the raster's cell centres.
cv::Mat polygon_cells(const std::vector<Vec2d>& polygon, const Raster& raster) {
    constexpr int kShift = 4;
    std::vector<cv::Point> points;
    for (const auto& p : polygon) {
        const Vec2d u = (p - raster.origin) / raster.cell - Vec2d(0.5, 0.5);
        points.emplace_back(static_cast<int>(std::lround(u.x() * (1 << kShift))),
                            static_cast<int>(std::lround(u.y() * (1 << kShift))));
    }
    cv::Mat mask = cv::Mat::zeros(raster.rows(), raster.cols(), CV_8U);
    std::vector<std::vector<cv::Point>> polys = {points};
    cv::fillPoly(mask, polys, cv::Scalar(255), cv::LINE_8, kShift);
    return mask;
}

// Whether a polygon holds at least `share` of a space's cells.
bool covers(const std::vector<Vec2d>& polygon, const cv::Mat& mask, const Raster& raster,
            double share) {
    const int cells = cv::countNonZero(mask);
    return cells == 0 || cv::countNonZero(polygon_cells(polygon, raster) & mask) >= share * cells;
}

// A candidate room: its polygon and the raster cells it claims.
struct Candidate {
    std::vector<Vec2d> polygon;
    cv::Mat mask;  // CV_8U, 255 inside
    bool open = false;
    double raster_area = 0;  // m2 of the component it came from
};

// The polygon of one space: enclosed spaces follow their raster outline, open ones the
// rectangle of their seen floor; both are then snapped to the faces (regularise), unless that
// changes the area implausibly.
std::vector<Vec2d> polygon_of(const cv::Mat& mask, bool open, double raster_area,
                              const Raster& free, const std::vector<Face>& faces,
                              const std::vector<walls::Direction>& directions,
                              const RoomOptions& options) {
    std::vector<Vec2d> outline;
    if (open) {
        // Arms reaching through doorways into neighbouring space are narrower than a room.
        const int side = static_cast<int>(std::lround(1.0 / free.cell)) | 1;
        cv::Mat body;
        cv::morphologyEx(mask, body, cv::MORPH_OPEN,
                         cv::getStructuringElement(cv::MORPH_RECT, cv::Size(side, side)));
        outline = observed_rectangle(cv::countNonZero(body) > 0 ? body : mask, free, directions,
                                     faces, options);
        if (outline.size() >= 3 && model::polygon_area(outline) < 0)
            std::reverse(outline.begin(), outline.end());
        // An open space's rectangle is that of its main body (arms and glimpses left out); one
        // holding less than a third of its floor was snapped to another room's faces.
        if (outline.size() < 3 || !covers(outline, mask, free, 1.0 / 3)) {
            return polygon_of(mask, false, raster_area, free, faces, directions, options);
        }
    } else {
        outline = raster_outline(mask, free);
    }
    if (outline.size() < 3) return {};
    std::vector<Vec2d> polygon = regularise(outline, faces, directions, options);
    const double area = polygon.size() >= 3 ? model::polygon_area(polygon) : 0;
    if (!(area > 0.7 * raster_area && area < 1.6 * raster_area + 1.0) ||
        !covers(polygon, mask, free, 0.6))
        polygon = outline;
    return polygon;
}

// A single-position scan sees open spaces other than its own only through openings: a glimpse of
// floor whose far sides were never seen, not a room to measure (a half-space scan stands at the
// edge of what it saw).
bool glimpse(const std::vector<Vec2d>& polygon, const Vec2d& viewpoint) {
    if (model::point_in_polygon(viewpoint, polygon)) return false;
    double nearest = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < polygon.size(); ++i) {
        nearest = std::min(nearest, model::distance_to_segment(viewpoint, polygon[i],
                                                               polygon[(i + 1) % polygon.size()]));
    }
    return nearest > 1.0;
}

// The candidate rooms of the spaces: components large enough, inside the image, along walls.
std::vector<Candidate> candidates_of(const cv::Mat& space, const cv::Mat& walls, const Raster& free,
                                     const std::vector<Face>& faces,
                                     const std::vector<walls::Direction>& directions,
                                     const RoomOptions& options, const Vec2d* viewpoint) {
    cv::Mat labels, stats, centroids;
    const int count = cv::connectedComponentsWithStats(space, labels, stats, centroids, 4, CV_32S);
    const double cell_area = free.cell * free.cell;
    std::vector<Candidate> out;
    for (int k = 1; k < count; ++k) {
        const double area = stats.at<int>(k, cv::CC_STAT_AREA) * cell_area;
        const int x = stats.at<int>(k, cv::CC_STAT_LEFT), y = stats.at<int>(k, cv::CC_STAT_TOP);
        const int w = stats.at<int>(k, cv::CC_STAT_WIDTH), h = stats.at<int>(k, cv::CC_STAT_HEIGHT);
        if (area < options.min_area || x == 0 || y == 0 || x + w >= labels.cols ||
            y + h >= labels.rows)
            continue;
        Candidate c;
        c.mask = labels == k;
        c.raster_area = area;
        // A partial scan's room is bounded by walls on some sides only; the rest is the edge
        // of the seen floor.
        c.open = !directions.empty() &&
                 cv::countNonZero(c.mask & (space == 128)) > cv::countNonZero(c.mask) / 2;
        const double contact = c.open ? 0.3 * options.min_wall_contact : options.min_wall_contact;
        if (wall_contact(largest_contour(c.mask), walls) < contact) continue;
        // With so little wall, small open pieces are mostly scraps of floor beside the room.
        if (c.open && area < 2 * options.min_area) continue;
        c.polygon = polygon_of(c.mask, c.open, area, free, faces, directions, options);
        if (c.polygon.size() < 3) continue;
        if (c.open && viewpoint && glimpse(c.polygon, *viewpoint)) continue;
        out.push_back(std::move(c));
    }
    return out;
}

// One label image of the candidates' polygons, enclosed rooms first and larger first, so that
// no cell belongs to two rooms; wall cells stay unlabelled. Sorts the candidates that way.
cv::Mat claim_cells(std::vector<Candidate>& rooms, const Raster& free, const cv::Mat& walls) {
    std::stable_sort(rooms.begin(), rooms.end(), [](const Candidate& a, const Candidate& b) {
        if (a.open != b.open) return !a.open;
        return a.raster_area > b.raster_area;
    });
    cv::Mat labels = cv::Mat::zeros(free.rows(), free.cols(), CV_32S);
    for (std::size_t i = 0; i < rooms.size(); ++i) {
        const cv::Mat cells = polygon_cells(rooms[i].polygon, free) & (walls == 0) & (labels == 0);
        labels.setTo(static_cast<int>(i + 1), cells);
    }
    return labels;
}

// Seen floor that no room claims (slivers along walls, corners a rectangle cut off) joins the
// room it touches most when it is small beside it; larger pieces stay out (a space glimpsed
// past a wall's end is not part of the room).
void complete_coverage(cv::Mat& labels, const cv::Mat& floor, std::size_t rooms, double cell_area) {
    std::vector<double> room_area(rooms + 1, 0.0);
    for (int r = 0; r < labels.rows; ++r) {
        for (int c = 0; c < labels.cols; ++c) room_area[labels.at<int>(r, c)] += cell_area;
    }
    cv::Mat pieces;
    const int n = cv::connectedComponents(floor & (labels == 0), pieces, 8, CV_32S);
    std::vector<std::vector<int>> contact(n, std::vector<int>(rooms + 1, 0));
    std::vector<double> area(n, 0.0);
    for (int r = 1; r + 1 < labels.rows; ++r) {
        for (int c = 1; c + 1 < labels.cols; ++c) {
            const int k = pieces.at<int>(r, c);
            if (k == 0) continue;
            area[k] += cell_area;
            for (const auto& d :
                 {cv::Point(1, 0), cv::Point(-1, 0), cv::Point(0, 1), cv::Point(0, -1)})
                ++contact[k][labels.at<int>(r + d.y, c + d.x)];
        }
    }
    std::vector<int> target(n, 0);
    for (int k = 1; k < n; ++k) {
        std::size_t best = 0;
        for (std::size_t l = 1; l <= rooms; ++l) {
            if (contact[k][l] > contact[k][best]) best = l;
        }
        if (best > 0 && area[k] <= std::max(kMaxSliver, kMaxSliverShare * room_area[best]))
            target[k] = static_cast<int>(best);
    }
    for (int r = 0; r < labels.rows; ++r) {
        for (int c = 0; c < labels.cols; ++c) {
            const int k = pieces.at<int>(r, c);
            if (k > 0 && target[k] > 0) labels.at<int>(r, c) = target[k];
        }
    }
}

// The share of a contour's points just in front of a face (on its free side, within three cells):
// the walls that face into the space it outlines, not those it lies behind.
double facing_contact(const std::vector<cv::Point>& contour, const std::vector<Face>& faces,
                      const Raster& raster) {
    int facing = 0;
    for (const auto& px : contour) {
        const Vec2d p = raster.center_of(px.y, px.x);
        for (const Face& f : faces) {
            const double d = f.normal.dot(p) - f.offset, s = f.s_of(p);
            if (d >= -0.5 * raster.cell && d <= 3 * raster.cell && s >= f.s_min - 0.2 &&
                s <= f.s_max + 0.2) {
                ++facing;
                break;
            }
        }
    }
    return contour.empty() ? 0.0 : facing / static_cast<double>(contour.size());
}

// Per leftover piece of `pieces` (labels 1..n - 1), the number of its cells beside each room.
std::vector<std::vector<int>> piece_contact(const cv::Mat& pieces, int n, const cv::Mat& labels,
                                            std::size_t rooms) {
    std::vector<std::vector<int>> contact(n, std::vector<int>(rooms + 1, 0));
    for (int r = 1; r + 1 < labels.rows; ++r) {
        for (int c = 1; c + 1 < labels.cols; ++c) {
            const int k = pieces.at<int>(r, c);
            if (k == 0) continue;
            int beside = 0;
            for (const auto& d :
                 {cv::Point(1, 0), cv::Point(-1, 0), cv::Point(0, 1), cv::Point(0, -1)}) {
                const int l = labels.at<int>(r + d.y, c + d.x);
                if (l > 0) beside = l;
            }
            if (beside > 0) ++contact[k][static_cast<std::size_t>(beside)];
        }
    }
    return contact;
}

// Solidly seen floor (solid_floor) still in no room after complete_coverage: a piece open to a
// room over more than a doorway's width is part of that room's space (an open space's rectangle
// stopped at a stub or at the edge of its main body), which then follows its cells; a piece that
// is not, and is large enough, is a room of its own (its walls seen in part only). Floor seen
// only sparsely (through a doorway, a void's far ceiling) stays out, and so does a
// single-position scan's leftover floor: what it glimpsed through openings.
void absorb_leftover(std::vector<Candidate>& rooms, cv::Mat& labels, const cv::Mat& barriers,
                     const Raster& free, const std::vector<Face>& faces,
                     const std::vector<walls::Direction>& directions, const RoomOptions& options) {
    const double cell_area = free.cell * free.cell;
    cv::Mat pieces;
    const int n = cv::connectedComponents(solid_floor(free) & (barriers == 0) & (labels == 0),
                                          pieces, 4, CV_32S);
    const auto contact = piece_contact(pieces, n, labels, rooms.size());
    // Three faces or more: walls around some space, not a single wall beside a floor.
    const bool alone = rooms.empty() && faces.size() >= 3;
    for (int k = 1; k < n; ++k) {
        const cv::Mat piece = pieces == k;
        const double area = cv::countNonZero(piece) * cell_area;
        if (area < options.min_area) continue;
        const auto& beside = contact[static_cast<std::size_t>(k)];
        const auto best = std::max_element(beside.begin() + 1, beside.end());
        if (best != beside.end() && *best * free.cell > kMinPassage) {
            const auto room = static_cast<std::size_t>(best - beside.begin());
            labels.setTo(static_cast<int>(room), piece);
            rooms[room - 1].open = false;  // its polygon follows its cells (fit_polygons)
            continue;
        }
        if (area < 2 * options.min_area) continue;
        // On its own it needs walls along a good part of its outline, unless the walls closed no
        // room at all (a hall whose walls were seen in fragments): then the seen floor is the room.
        if (!alone &&
            facing_contact(largest_contour(piece), faces, free) < 0.5 * options.min_wall_contact)
            continue;
        Candidate c;
        c.mask = piece;
        c.raster_area = area;
        c.open = true;
        c.polygon = polygon_of(piece, true, area, free, faces, directions, options);
        if (c.polygon.size() < 3) continue;
        rooms.push_back(std::move(c));
        const int label = static_cast<int>(rooms.size());
        labels.setTo(label, piece);
        labels.setTo(label, polygon_cells(rooms.back().polygon, free) & (barriers == 0) &
                                (labels == 0) & (free.image != 0));
    }
}

// Whether two cell masks share more than a cell's width of rounding.
bool overlaps(const cv::Mat& a, const cv::Mat& b) {
    cv::Mat shared = a & b;
    cv::erode(shared, shared, cv::Mat());
    return cv::countNonZero(shared) > 0;
}

// Each room's polygon again from its claimed cells where they differ from it (a neighbour took
// part of it, slivers joined it), then any polygon that still overlaps an earlier one by more
// than a cell's width replaced by its cells' raster outline.
void fit_polygons(std::vector<Candidate>& rooms, const cv::Mat& labels, const Raster& free,
                  const std::vector<Face>& faces, const std::vector<walls::Direction>& directions,
                  const RoomOptions& options) {
    const double cell_area = free.cell * free.cell;
    cv::Mat covered = cv::Mat::zeros(free.rows(), free.cols(), CV_8U);
    for (std::size_t i = 0; i < rooms.size(); ++i) {
        Candidate& room = rooms[i];
        room.mask = labels == static_cast<int>(i + 1);
        // Nothing left once the rooms before it claimed theirs: the same room seen twice.
        if (cv::countNonZero(room.mask) * cell_area < options.min_area) {
            room.polygon.clear();
            continue;
        }
        cv::Mat drawn = polygon_cells(room.polygon, free);
        const double lost = cv::countNonZero(drawn & (labels != 0) & ~room.mask) * cell_area;
        const double gained = cv::countNonZero(room.mask & ~drawn) * cell_area;
        const double limit = std::max(0.3, 0.03 * cv::countNonZero(drawn) * cell_area);
        // An open room keeps the rectangle of its seen floor unless a neighbour took part of it.
        if (lost > limit || (!room.open && gained > limit)) {
            const double cells = cv::countNonZero(room.mask) * cell_area;
            std::vector<Vec2d> polygon =
                polygon_of(room.mask, room.open, cells, free, faces, directions, options);
            if (polygon.size() >= 3) {
                room.polygon = polygon;
                drawn = polygon_cells(room.polygon, free);
            }
        }
        cv::Mat mine = drawn;
        // Still overlapping after the raster outline (its approximation cuts corners by up to
        // 1.5 cells where two rooms' cells meet without a wall between): the outline of the cells
        // two cells clear of the rooms before it.
        for (int attempt = 0; attempt < 2 && overlaps(mine, covered); ++attempt) {
            cv::Mat cells = room.mask;
            if (attempt == 1) {
                cv::Mat near;
                cv::dilate(covered, near, cv::Mat(), cv::Point(-1, -1), 2);
                cells = room.mask & ~near;
            }
            std::vector<Vec2d> outline = raster_outline(cells, free);
            if (outline.size() >= 3) room.polygon = outline;
            mine = polygon_cells(room.polygon, free);
        }
        covered |= mine;
    }
}

void name_rooms(std::vector<model::Room>& rooms, const RoomOptions& options) {
    int room_number = 0, corridor_number = 0;
    for (std::size_t i = 0; i < rooms.size(); ++i) {
        model::Room& room = rooms[i];
        room.id = "r" + std::to_string(i + 1);
        const bool corridor = room.width_m < options.corridor_max_width &&
                              room.length_m >= options.corridor_min_aspect * room.width_m;
        room.name = corridor ? (corridor_number++ ? "Corridor " + std::to_string(corridor_number)
                                                  : "Corridor")
                             : "Room " + std::to_string(++room_number);
    }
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
    const cv::Mat walls = draw_faces(faces, free_space, options);
    const cv::Mat barriers = walls | draw_closures(faces, walls, free_space, options);
    out.walls.image = barriers;
    const cv::Mat space = candidate_space(barriers, free_space, options);
    std::vector<Candidate> rooms =
        candidates_of(space, walls, free_space, faces, directions, options, viewpoint);
    cv::Mat labels = claim_cells(rooms, free_space, walls);
    const double cell_area = free_space.cell * free_space.cell;
    const cv::Mat floor = (free_space.image != 0) & (walls == 0);
    complete_coverage(labels, floor, rooms.size(), cell_area);
    if (!viewpoint) {
        absorb_leftover(rooms, labels, barriers, free_space, faces, directions, options);
        complete_coverage(labels, floor, rooms.size(), cell_area);
    }
    fit_polygons(rooms, labels, free_space, faces, directions, options);

    std::vector<std::pair<model::Room, int>> found;
    for (std::size_t i = 0; i < rooms.size(); ++i) {
        if (rooms[i].polygon.size() < 3) continue;
        model::Room room;
        room.polygon = rooms[i].polygon;
        model::finish_room_geometry(room);
        if (room.area_m2 >= options.min_area) found.emplace_back(room, static_cast<int>(i + 1));
    }
    std::stable_sort(found.begin(), found.end(), [](const auto& a, const auto& b) {
        return a.first.area_m2 > b.first.area_m2;
    });
    out.labels = free_space.like(CV_32S);
    for (std::size_t i = 0; i < found.size(); ++i) {
        out.labels.image.setTo(static_cast<int>(i + 1), labels == found[i].second);
        out.rooms.push_back(found[i].first);
    }
    name_rooms(out.rooms, options);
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
