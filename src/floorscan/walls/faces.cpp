#include "floorscan/walls/faces.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "floorscan/core/error.h"
#include "floorscan/walls/face_lines.h"

namespace floorscan::walls {

void WallOptions::validate() const {
    auto bad = [](const char* what) { throw UsageError("walls", "", "", what); };
    if (!(vertical_max_nz > 0 && vertical_max_nz < 1)) bad("vertical_max_nz must be in (0, 1)");
    if (!(band_height > 0.05)) bad("band_height must be > 0.05 m");
    if (!(band_top_margin >= 0)) bad("band_top_margin must be >= 0");
    if (!(band_max_above_floor_m > band_min_above_floor))
        bad("band_max_above_floor_m must be above band_min_above_floor");
    if (!(band_min_seen_share >= 0 && band_min_seen_share <= band_moved_seen_share &&
          band_moved_seen_share <= 1)) {
        bad("need 0 <= band_min_seen_share <= band_moved_seen_share <= 1");
    }
    if (!(direction_bin_deg > 0 && direction_bin_deg <= 5))
        bad("direction_bin_deg must be in (0, 5]");
    if (!(direction_tolerance_deg > 0 && direction_tolerance_deg < 45)) {
        bad("direction_tolerance_deg must be in (0, 45)");
    }
    if (max_directions < 1) bad("max_directions must be >= 1");
    if (!(offset_bin > 0 && inlier_distance > offset_bin))
        bad("need 0 < offset_bin < inlier_distance");
    if (!(along_bin > 0 && gap_bridge >= 0 && min_length > 0))
        bad("along_bin, min_length must be > 0");
    if (!(min_thickness > 0 && max_thickness > min_thickness))
        bad("need 0 < min_thickness < max_thickness");
    if (!(default_thickness > 0 && side_cell > 0 && free_probe > 0)) {
        bad("default_thickness, side_cell, free_probe must be > 0");
    }
    if (side_close_cells < 0) bad("side_close_cells must be >= 0");
    if (!(side_floor_radius_m >= 0 && side_wall_radius_m >= 0))
        bad("side_floor_radius_m and side_wall_radius_m must be >= 0");
    if (!(min_above_floor_m >= 0 && horizontal_cell_m > 0))
        bad("min_above_floor_m >= 0 and horizontal_cell_m > 0");
    if (!(point_spacing_m >= 0 && point_spacing_m < 1)) bad("point_spacing_m must be in [0, 1)");
    rays.validate();
}

WallOptions WallOptions::for_spacing(double h) const { return for_spacing({h, h, h}); }

WallOptions WallOptions::for_spacing(const SampleSpacing& spacing) const {
    WallOptions o = *this;
    const double h = spacing.band_m, horizontal = spacing.horizontal_m;
    if (h > 0) {
        // A face sampled h apart has a sample in each coverage cell only when the cell is wider
        // than h; its band gaps are bridged over 4 sample gaps, as for sparse faces.
        o.along_bin = std::max(along_bin, 1.5 * h);
        o.gap_bridge = std::max(gap_bridge, 4 * h);
    }
    // Voxel centres quantise a face's offsets uniformly over up to +-p/2 for a pitch p (sd
    // p/sqrt(12)): +-0.6 p holds about 2 sd. Irregular samples are not quantised: their pitch,
    // the nearest-neighbour distance, is below the surface each covers.
    o.inlier_distance = std::max(inlier_distance, 0.6 * spacing.pitch_m);
    if (horizontal > 2 * side_cell) {
        // Floor samples further apart than two cells leave gaps that closing over one cell
        // cannot fill, and closing over more would fill a wall's interior (10 cm walls are a
        // few cells). Each sample marks the disc it stands for instead, and the cells the band
        // points stand on are cleared: free space ends at the wall whatever the floor's
        // sampling. The probe lands beyond that footprint, inside a wall two pitches thick.
        o.side_close_cells = 0;
        o.side_floor_radius_m = 0.5 * horizontal;
        o.side_wall_radius_m = 0.5 * spacing.pitch_m;
        o.free_probe = std::max(free_probe, 0.75 * spacing.pitch_m + side_cell);
    }
    if (horizontal > 0) o.horizontal_cell_m = std::max(horizontal_cell_m, horizontal);
    return o;
}

std::pair<double, double> wall_band(double floor_z, double ceiling_low_z,
                                    const WallOptions& options) {
    // In halls and lobbies the band stays at a room's height: the walls are seen best there, and
    // it is still above the doors.
    double high =
        std::min(ceiling_low_z - options.band_top_margin, floor_z + options.band_max_above_floor_m);
    double low = std::max(high - options.band_height, floor_z + options.band_min_above_floor);
    if (low > high - 0.1) low = std::max(floor_z + 0.3, high - 0.3);
    return {low, high};
}

VerticalPoints vertical_points(const PointCloud& cloud, double z_min, double z_max, double max_nz) {
    VerticalPoints out;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        const Vec3f& p = cloud.positions[i];
        const Vec3f& n = cloud.normals[i];
        if (p.z() < z_min || p.z() > z_max || std::abs(n.z()) >= max_nz || n.squaredNorm() == 0) {
            continue;
        }
        float a = std::atan2(n.y(), n.x());
        if (a < 0) a += static_cast<float>(M_PI);
        if (a >= static_cast<float>(M_PI)) a -= static_cast<float>(M_PI);
        out.xy.emplace_back(p.x(), p.y());
        out.z.push_back(p.z());
        out.angle.push_back(a);
    }
    return out;
}

std::vector<Direction> dominant_directions(const VerticalPoints& points,
                                           const WallOptions& options) {
    const int bins = static_cast<int>(std::lround(180.0 / options.direction_bin_deg));
    const double bin_rad = M_PI / bins;
    std::vector<double> hist(bins, 0.0);
    for (float a : points.angle) hist[std::min(bins - 1, static_cast<int>(a / bin_rad))] += 1;
    const double total = static_cast<double>(points.angle.size());
    std::vector<Direction> out;
    if (total == 0) return out;
    // Circular Gaussian smoothing, sigma 1 degree.
    const double sigma = 1.0 / options.direction_bin_deg;
    const int radius = static_cast<int>(std::ceil(3 * sigma));
    std::vector<double> smooth(bins, 0.0);
    for (int i = 0; i < bins; ++i) {
        for (int k = -radius; k <= radius; ++k) {
            smooth[i] +=
                hist[((i + k) % bins + bins) % bins] * std::exp(-0.5 * k * k / (sigma * sigma));
        }
    }
    std::vector<bool> taken(bins, false);
    const int suppress = static_cast<int>(
        std::lround(2 * options.direction_tolerance_deg / options.direction_bin_deg));
    const int mass_radius = static_cast<int>(std::lround(3.0 / options.direction_bin_deg));
    while (static_cast<int>(out.size()) < options.max_directions) {
        int best = -1;
        for (int i = 0; i < bins; ++i) {
            if (!taken[i] && (best < 0 || smooth[i] > smooth[best])) best = i;
        }
        if (best < 0) break;
        double mass = 0, weighted = 0;
        for (int k = -mass_radius; k <= mass_radius; ++k) {
            int j = ((best + k) % bins + bins) % bins;
            mass += hist[j];
            weighted += hist[j] * k;
        }
        for (int k = -suppress; k <= suppress; ++k) taken[((best + k) % bins + bins) % bins] = true;
        if (mass < options.min_direction_share * total) break;
        double angle = (best + 0.5 + weighted / std::max(mass, 1.0)) * bin_rad;
        angle = std::fmod(angle + M_PI, M_PI);
        // The weighted mean over the raw angles near the peak, for sub-bin accuracy.
        double sum = 0;
        double count = 0;
        for (float a : points.angle) {
            double d = a - angle;
            if (d > M_PI / 2) d -= M_PI;
            if (d < -M_PI / 2) d += M_PI;
            if (std::abs(d) < 2.0 * M_PI / 180) {
                sum += d;
                count += 1;
            }
        }
        if (count > 0) angle = std::fmod(angle + sum / count + M_PI, M_PI);
        out.push_back({angle, mass / total});
    }
    return out;
}

namespace {

using detail::Scatter;

// One round of face detection over every direction, each on its own thread, their faces joined
// in order of the directions.
std::vector<Face> detect_once(const FaceInput& input, const WallOptions& options,
                              std::vector<Scatter>& scatter) {
    const auto band = wall_band(input.floor_z, input.ceiling_low_z, options);
    const double tolerance = options.direction_tolerance_deg * M_PI / 180;
    std::vector<std::vector<Face>> faces_of(input.directions->size());
    const long direction_count = static_cast<long>(input.directions->size());
#pragma omp parallel for schedule(dynamic, 1)
    for (long dl = 0; dl < direction_count; ++dl) {
        const auto di = static_cast<std::size_t>(dl);
        detail::DirectionFrame frame =
            detail::project_direction(*input.points, (*input.directions)[di], static_cast<int>(di),
                                      tolerance, {band.first, band.second});
        frame.floor_z = input.floor_z;
        if (frame.pts.size() < 20) continue;
        std::vector<detail::Candidate> candidates;
        const std::vector<double> peaks = detail::offset_peaks(frame, options);
        for (std::size_t i = 0; i < peaks.size(); ++i) {
            for (const auto& c : detail::free_sides(frame, peaks, i, input, options))
                candidates.push_back(c);
        }
        for (const auto& c : detail::merge_doubled(candidates, options)) {
            detail::split_along(frame, c, options, faces_of[di], scatter[di]);
        }
        detail::move_fronts_to_walls(frame, options, faces_of[di]);
    }
    std::vector<Face> faces;
    for (auto& some : faces_of) faces.insert(faces.end(), some.begin(), some.end());
    return faces;
}

}  // namespace

std::vector<Face> detect_faces(const FaceInput& input, const WallOptions& options,
                               std::vector<Direction>* refined) {
    options.validate();
    std::vector<Direction> directions = *input.directions;
    std::vector<Face> faces;
    // Normal angles give the directions to a fraction of a degree; the faces' own points, pooled
    // over every face of a direction, give them exactly. Two rounds.
    for (int round = 0; round < 2; ++round) {
        std::vector<Scatter> scatter(directions.size());
        FaceInput pass = input;
        pass.directions = &directions;
        faces = detect_once(pass, options, scatter);
        if (round == 1) break;
        for (std::size_t k = 0; k < directions.size(); ++k) {
            const Scatter& sc = scatter[k];
            if (sc.n < 50) continue;
            double theta = 0.5 * std::atan2(2 * sc.us, sc.ss - sc.uu);
            if (std::abs(theta) < 3 * M_PI / 180) {
                directions[k].angle = std::fmod(directions[k].angle - theta + 2 * M_PI, M_PI);
            }
        }
    }
    if (refined) *refined = directions;
    return faces;
}

}  // namespace floorscan::walls
