#include "floorscan/walls/ceiling_map.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "floorscan/core/error.h"

namespace floorscan::walls {

void CeilingMapOptions::validate() const {
    if (!(cell_m > 0 && reach_m >= 0 && strip_m >= 0 && min_height_m > 0 && floor_band_m > 0)) {
        throw UsageError(
            "walls", "", "",
            "ceiling map: cell_m, min_height_m, floor_band_m > 0; reach_m, strip_m >= 0");
    }
}

namespace {

// Unknown cells while taking the lowest ceiling within reach.
constexpr float kNone = 1e9f;
// m, local ceilings closer than this to the storey's lowest one keep the storey's band.
constexpr double kSameCeiling = 0.1;

// m above the floor: a band under a low ceiling starts no lower (skirting, floor clutter).
constexpr double kLowestBand = 0.3;

// The band under a local ceiling. Under a ceiling lower than the storey's lowest (a slope down
// to a knee wall) the band is the band height below it: the storey's guard against furniture
// (band_min_above_floor) would leave no band under a knee wall.
std::pair<double, double> local_band(double floor_z, double local, double ceiling_low_z,
                                     const WallOptions& options) {
    if (local >= ceiling_low_z) return wall_band(floor_z, local, options);
    const double high = local - options.band_top_margin;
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

CeilingMap ceiling_map(const FreeSpaceInput& input, double vertical_max_nz,
                       const CeilingMapOptions& options) {
    options.validate();
    CeilingMap map;
    Raster highest(input.min, input.max, options.cell_m, CV_32F);
    cv::Mat floor_seen = cv::Mat::zeros(highest.rows(), highest.cols(), CV_8U);
    const PointCloud& cloud = *input.cloud;
    const double lowest = input.floor_z + options.min_height_m;
    const double limit = input.ceiling_high_z + 0.15;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        const Vec3f& p = cloud.positions[i];
        const float nz = std::abs(cloud.normals[i].z());
        cv::Point px = highest.pixel_of(Vec2d(p.x(), p.y()));
        if (!highest.contains(px.y, px.x)) continue;
        if (std::abs(p.z() - input.floor_z) < options.floor_band_m && nz >= 0.8f) {
            floor_seen.at<std::uint8_t>(px.y, px.x) = 255;
        } else if (nz >= vertical_max_nz && p.z() > lowest && p.z() <= limit) {
            float& h = highest.image.at<float>(px.y, px.x);
            h = std::max(h, p.z());
        }
    }
    cv::Mat known = floor_seen & (highest.image > 0);
    cv::Mat ceiling = cv::Mat::zeros(highest.rows(), highest.cols(), CV_32F);
    highest.image.copyTo(ceiling, known);
    // The undersides of door heads and beams are low strips over seen floor; a closing fills
    // such narrow valleys from the ceiling on both sides (unknown cells take no part).
    const int g = static_cast<int>(std::lround(options.strip_m / 2 / options.cell_m));
    if (g > 0) {
        const cv::Mat disc =
            cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * g + 1, 2 * g + 1));
        cv::dilate(ceiling, ceiling, disc);
        ceiling.setTo(kNone, ~known);
        cv::erode(ceiling, ceiling, disc);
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
    map.top = highest.like(CV_32F);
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
