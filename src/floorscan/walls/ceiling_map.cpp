#include "floorscan/walls/ceiling_map.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "floorscan/core/error.h"

namespace floorscan::walls {

void CeilingMapOptions::validate() const {
    if (!(cell_m > 0 && reach_m >= 0 && strip_m >= 0 && wall_above_m > 0 && min_height_m > 0 &&
          floor_band_m > 0)) {
        throw UsageError("walls", "", "",
                         "ceiling map: cell_m, min_height_m, floor_band_m, wall_above_m > 0; "
                         "reach_m, strip_m >= 0");
    }
}

namespace {

// Unknown cells while taking the lowest ceiling within reach.
constexpr float kNone = 1e9f;
// m, local ceilings closer than this to the storey's lowest one keep the storey's band.
constexpr double kSameCeiling = 0.1;
// m, the deepest door head (the thickest wall) and the height step within one surface.
constexpr double kHeadDepth = 0.5;
constexpr double kSameSurface = 0.05;
// Lower cells among the 5 x 5 around a lower ceiling cell for it to count.
constexpr double kLowCells = 8;

// m above the floor: a band under a low ceiling starts no lower (skirting, floor clutter).
constexpr double kLowestBand = 0.3;
// m above the floor, the top of a door, and the narrowest band above it.
constexpr double kDoorTop = 2.1;
constexpr double kMinBand = 0.15;

// The band under a local ceiling. Under a ceiling lower than the storey's lowest and too low for
// a door (a slope down to a knee wall) the band is the band height below it: the storey's guard
// against furniture (band_min_above_floor) would leave no band under a knee wall.
std::pair<double, double> local_band(double floor_z, double local, double ceiling_low_z,
                                     const WallOptions& options) {
    const double high = local - options.band_top_margin;
    // Where a door fits under a lower ceiling (a bathroom's lowered ceiling, the upper part of
    // a slope), the storey's band, above the doors, still meets the walls: it stays, so that
    // door leaves and frames stay out of the band.
    if (local >= ceiling_low_z || high >= floor_z + kDoorTop + kMinBand) {
        return wall_band(floor_z, std::max(local, ceiling_low_z), options);
    }
    return {std::max(floor_z + kLowestBand, high - options.band_height), high};
}

}  // namespace

double CeilingMap::at(const Vec2d& p, double fallback) const {
    if (top.image.empty()) return fallback;
    cv::Point px = top.pixel_of(p);
    if (!top.contains(px.y, px.x)) return fallback;
    float v = top.image.at<float>(px.y, px.x);
    return v > 0 ? v : fallback;
}

namespace {

// Per cell of the map: the highest non-vertical point, the highest vertical point and whether
// the floor was seen.
struct CellTops {
    Raster highest;
    cv::Mat wall_top, floor_seen;
};

CellTops cell_tops(const FreeSpaceInput& input, double vertical_max_nz,
                   const CeilingMapOptions& options) {
    CellTops t;
    t.highest = Raster(input.min, input.max, options.cell_m, CV_32F);
    t.wall_top = cv::Mat::zeros(t.highest.rows(), t.highest.cols(), CV_32F);
    t.floor_seen = cv::Mat::zeros(t.highest.rows(), t.highest.cols(), CV_8U);
    const PointCloud& cloud = *input.cloud;
    const double lowest = input.floor_z + options.min_height_m;
    const double limit = input.ceiling_high_z + 0.15;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        const Vec3f& p = cloud.positions[i];
        const float nz = std::abs(cloud.normals[i].z());
        cv::Point px = t.highest.pixel_of(Vec2d(p.x(), p.y()));
        if (!t.highest.contains(px.y, px.x) || p.z() > limit) continue;
        if (std::abs(p.z() - input.floor_z) < options.floor_band_m && nz >= 0.8f) {
            t.floor_seen.at<std::uint8_t>(px.y, px.x) = 255;
        } else if (nz >= vertical_max_nz && p.z() > lowest) {
            float& h = t.highest.image.at<float>(px.y, px.x);
            h = std::max(h, p.z());
        } else if (nz < vertical_max_nz) {
            float& h = t.wall_top.at<float>(px.y, px.x);
            h = std::max(h, p.z());
        }
    }
    return t;
}

// Cells of door heads and beams: low surfaces with wall rising wall_above_m above them within
// a cell, and the cells of the same surface (within 5 cm in height) joined to them up to
// kHeadDepth away: the far side of a thick door head to unscanned space has its lintel face
// only on the near side.
cv::Mat heads(const CellTops& t, const CeilingMapOptions& options) {
    const cv::Mat& h = t.highest.image;
    cv::Mat wall_near;
    cv::dilate(t.wall_top, wall_near, cv::Mat::ones(3, 3, CV_8U));
    cv::Mat head = (h > 0) & (wall_near > h + options.wall_above_m);
    const int steps = static_cast<int>(std::ceil(kHeadDepth / options.cell_m));
    for (int k = 0; k < steps; ++k) {
        cv::Mat level = cv::Mat::zeros(h.size(), CV_32F), lo, hi;
        h.copyTo(level, head);
        cv::dilate(level, hi, cv::Mat::ones(3, 3, CV_8U));
        level.setTo(1e9f, ~head);
        cv::erode(level, lo, cv::Mat::ones(3, 3, CV_8U));
        // A neighbour of a head cell whose height lies within 5 cm of the head cells beside it.
        cv::Mat joined = (h > 0) & ~head & (h > lo - kSameSurface) & (h < hi + kSameSurface);
        if (cv::countNonZero(joined) == 0) break;
        head |= joined;
    }
    return head;
}

}  // namespace

CeilingMap ceiling_map(const FreeSpaceInput& input, double vertical_max_nz,
                       const CeilingMapOptions& options) {
    options.validate();
    CeilingMap map;
    const CellTops t = cell_tops(input, vertical_max_nz, options);
    // A door head or a beam is a low surface over seen floor too, but wall rises above it (the
    // lintel, the beam's sides) where nothing rises above a ceiling.
    cv::Mat seen = t.floor_seen & (t.highest.image > 0);
    cv::Mat known = seen & ~heads(t, options);
    // A lower ceiling is a surface (a slope, a soffit's underside), not a lone cell whose
    // highest point is furniture because the ceiling above it was sampled sparsely.
    cv::Mat low = known & (t.highest.image < input.ceiling_low_z - kSameCeiling), around;
    cv::boxFilter(low, around, CV_32F, cv::Size(5, 5), cv::Point(-1, -1), false);
    known &= ~(low & (around < kLowCells * 255));
    cv::Mat ceiling = cv::Mat::zeros(t.highest.rows(), t.highest.cols(), CV_32F);
    t.highest.image.copyTo(ceiling, known);
    // Narrow low strips inside the seen ceiling (the top of an open door's leaf, thin door heads)
    // are filled from the ceiling on both sides by a closing. Unseen cells count as floor level
    // in it, so that nothing is raised near them: a slope running down to a knee wall keeps its
    // heights.
    const int g = static_cast<int>(std::lround(options.strip_m / 2 / options.cell_m));
    if (g > 0) {
        const cv::Mat disc =
            cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * g + 1, 2 * g + 1));
        cv::Mat closed;
        cv::dilate(ceiling, closed, disc);
        closed.setTo(0, ~known);
        cv::erode(closed, closed, disc);
        ceiling = cv::max(ceiling, closed);
    }
    ceiling.setTo(kNone, ~known);
    // The lowest ceiling within reach: a wall under two ceilings (a partition between a low and
    // a high room, a knee wall under a slope) reaches the lower one on both of its faces.
    const int r = static_cast<int>(std::lround(options.reach_m / options.cell_m));
    if (r > 0) {
        cv::erode(ceiling, ceiling,
                  cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * r + 1, 2 * r + 1)));
    }
    ceiling.setTo(0, ceiling >= kNone);
    map.top = t.highest.like(CV_32F);
    map.top.image = ceiling;
    return map;
}

void set_band_heights(VerticalPoints& points, const CeilingMap& map, double floor_z,
                      double ceiling_low_z, double ceiling_z, const WallOptions& options) {
    const auto band = wall_band(floor_z, ceiling_low_z, options);
    points.band_z.resize(points.z.size());
    for (std::size_t i = 0; i < points.z.size(); ++i) {
        const double local = std::min(map.at(points.xy[i], ceiling_low_z), ceiling_z);
        double z = points.z[i];
        // Ceilings a few centimetres apart (noise, a plane fitted across two) keep the band.
        if (std::abs(local - ceiling_low_z) > kSameCeiling) {
            const auto own = local_band(floor_z, local, ceiling_low_z, options);
            z = band.first +
                (z - own.first) * (band.second - band.first) / (own.second - own.first);
        }
        points.band_z[i] = static_cast<float>(z);
    }
}

double ceiling_along(const CeilingMap& map, const Vec2d& start, const Vec2d& end) {
    const double length = (end - start).norm();
    const int steps = std::max(1, static_cast<int>(std::ceil(length / map.top.cell)));
    double top = 0;
    for (int k = 0; k <= steps; ++k) {
        top = std::max(top, map.at(start + (end - start) * (static_cast<double>(k) / steps), 0));
    }
    return top;
}

}  // namespace floorscan::walls
