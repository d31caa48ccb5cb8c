#include "floorscan/walls/faces.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "floorscan/core/error.h"

namespace floorscan::walls {

void WallOptions::validate() const {
    auto bad = [](const char* what) { throw UsageError("walls", "", "", what); };
    if (!(vertical_max_nz > 0 && vertical_max_nz < 1)) bad("vertical_max_nz must be in (0, 1)");
    if (!(band_height > 0.05)) bad("band_height must be > 0.05 m");
    if (!(band_top_margin >= 0)) bad("band_top_margin must be >= 0");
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
    if (!(min_above_floor_m >= 0 && horizontal_cell_m > 0))
        bad("min_above_floor_m >= 0 and horizontal_cell_m > 0");
    rays.validate();
}

std::pair<double, double> wall_band(double floor_z, double ceiling_low_z,
                                    const WallOptions& options) {
    double high = ceiling_low_z - options.band_top_margin;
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

namespace {

double angle_difference(double a, double b) {  // modulo pi, in [0, pi/2]
    double d = std::fmod(std::abs(a - b), M_PI);
    return std::min(d, M_PI - d);
}

}  // namespace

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

struct Projected {
    double u, s;
    float z;
};

// Inlier range [begin, end) of points sorted by u within [lo, hi].
std::pair<std::size_t, std::size_t> range_of(const std::vector<Projected>& pts, double lo,
                                             double hi) {
    auto cmp_lo = [](const Projected& p, double v) { return p.u < v; };
    auto b = std::lower_bound(pts.begin(), pts.end(), lo, cmp_lo);
    auto e = std::lower_bound(b, pts.end(), hi, cmp_lo);
    return {static_cast<std::size_t>(b - pts.begin()), static_cast<std::size_t>(e - pts.begin())};
}

struct Candidate {
    double u = 0;
    int side = 0;
    double lo = 0, hi = 0;  // inlier offset range
    bool by_rays = false;   // free side known only from the rays of a single-position scan
};

}  // namespace

namespace {

// Scatter of face inliers about their own face's mean, pooled per direction, in the direction's
// (u, s) frame: its major axis gives the common wall direction by total least squares.
struct Scatter {
    double uu = 0, ss = 0, us = 0, n = 0;
};

std::vector<Face> detect_once(const FaceInput& input, const WallOptions& options,
                              std::vector<Scatter>& scatter) {
    const VerticalPoints& points = *input.points;
    const Raster& free = *input.free;
    const auto band = wall_band(input.floor_z, input.ceiling_low_z, options);
    const double band_lo = band.first, band_hi = band.second;
    const double tolerance = options.direction_tolerance_deg * M_PI / 180;
    const double d = options.inlier_distance;
    // Directions are independent: each on its own thread, their faces joined in order.
    std::vector<std::vector<Face>> faces_of(input.directions->size());

    auto is_free = [&](const Vec2d& p) {
        cv::Point px = free.pixel_of(p);
        return free.contains(px.y, px.x) && free.image.at<std::uint8_t>(px.y, px.x) != 0;
    };

    const long direction_count = static_cast<long>(input.directions->size());
#pragma omp parallel for schedule(dynamic, 1)
    for (long dl = 0; dl < direction_count; ++dl) {
        const auto di = static_cast<std::size_t>(dl);
        std::vector<Face>& faces = faces_of[di];
        const Direction& dir = (*input.directions)[di];
        const Vec2d n = dir.normal();
        const Vec2d t(-n.y(), n.x());
        std::vector<Projected> pts;
        for (std::size_t i = 0; i < points.xy.size(); ++i) {
            if (angle_difference(points.angle[i], dir.angle) > tolerance) continue;
            pts.push_back({n.dot(points.xy[i]), t.dot(points.xy[i]), points.z[i]});
        }
        if (pts.size() < 20) continue;
        std::sort(pts.begin(), pts.end(),
                  [](const Projected& a, const Projected& b) { return a.u < b.u; });

        // Offset histogram of the band points.
        const double u0 = pts.front().u - 5 * options.offset_bin;
        const int nbins = static_cast<int>((pts.back().u - u0) / options.offset_bin) + 6;
        std::vector<double> hist(nbins, 0.0);
        for (const auto& p : pts) {
            if (p.z >= band_lo && p.z <= band_hi)
                hist[static_cast<int>((p.u - u0) / options.offset_bin)] += 1;
        }
        const int w = std::max(1, static_cast<int>(std::lround(d / options.offset_bin)));
        std::vector<double> smooth(nbins, 0.0);
        for (int i = 0; i < nbins; ++i) {
            for (int k = -w; k <= w; ++k) {
                if (i + k >= 0 && i + k < nbins) smooth[i] += hist[i + k] * (w + 1 - std::abs(k));
            }
        }
        std::vector<Candidate> candidates;
        for (int i = 0; i < nbins; ++i) {
            bool is_max = smooth[i] >= 20;
            for (int k = -w; k <= w && is_max; ++k) {
                int j = i + k;
                if (k == 0 || j < 0 || j >= nbins) continue;
                if (smooth[j] > smooth[i] || (smooth[j] == smooth[i] && j < i)) is_max = false;
            }
            if (!is_max) continue;
            double u = u0 + (i + 0.5) * options.offset_bin;
            for (int iter = 0; iter < 2; ++iter) {
                auto [b, e] = range_of(pts, u - d, u + d);
                double sum = 0;
                std::size_t count = 0;
                for (std::size_t k = b; k < e; ++k) {
                    if (pts[k].z >= band_lo && pts[k].z <= band_hi) {
                        sum += pts[k].u;
                        ++count;
                    }
                }
                if (count > 0) u = sum / count;
            }
            // The free side: probe the free-space image just off the face, on both sides.
            auto [b, e] = range_of(pts, u - d, u + d);
            std::size_t stride = std::max<std::size_t>(1, (e - b) / 400);
            int plus = 0, minus = 0, probes = 0;
            for (std::size_t k = b; k < e; k += stride) {
                Vec2d on_face = u * n + pts[k].s * t;
                plus += is_free(on_face + options.free_probe * n);
                minus += is_free(on_face - options.free_probe * n);
                ++probes;
            }
            int side = 0;
            bool by_rays = false;
            if (plus >= 0.15 * probes && plus > 2 * minus) side = 1;
            if (minus >= 0.15 * probes && minus > 2 * plus) side = -1;
            if (side == 0 && plus + minus < 0.15 * probes && input.horizontal) {
                // Sparse scans leave the fine free-space image empty near far walls: compare the
                // floor and ceiling evidence in strips in front of and behind the face instead.
                const Raster& h = *input.horizontal;
                double front = 0, behind = 0;
                std::size_t coarse = std::max<std::size_t>(1, (e - b) / 100);
                for (std::size_t k = b; k < e; k += coarse) {
                    Vec2d on_face = u * n + pts[k].s * t;
                    for (double dist = 0.05; dist < 1.0; dist += h.cell) {
                        for (int sign : {1, -1}) {
                            cv::Point px = h.pixel_of(on_face + sign * dist * n);
                            if (!h.contains(px.y, px.x)) continue;
                            (sign > 0 ? front : behind) += h.image.at<float>(px.y, px.x);
                        }
                    }
                }
                if (front > 2 * behind && front > 5) side = 1;
                if (behind > 2 * front && behind > 5) side = -1;
            }
            if (side == 0 && input.rays) {
                // Far walls of a single-position scan: the sensor saw them through free space.
                const Raster& r = *input.rays;
                int front = 0, behind = 0;
                for (std::size_t k = b; k < e; k += stride) {
                    Vec2d on_face = u * n + pts[k].s * t;
                    for (double dist = 0.1; dist < 0.6; dist += r.cell) {
                        for (int sign : {1, -1}) {
                            cv::Point px = r.pixel_of(on_face + sign * dist * n);
                            if (!r.contains(px.y, px.x) || !r.image.at<std::uint8_t>(px.y, px.x))
                                continue;
                            ++(sign > 0 ? front : behind);
                        }
                    }
                }
                if (front > 3 * behind && front >= 3) side = 1;
                if (behind > 3 * front && behind >= 3) side = -1;
                by_rays = side != 0;
            }
            if (side != 0) candidates.push_back({u, side, u - d, u + d, by_rays});
        }

        // Doubled faces (SLAM drift): same side, a few cm apart.
        std::vector<Candidate> merged;
        for (const auto& c : candidates) {
            bool joined = false;
            for (auto& m : merged) {
                if (m.side == c.side && c.u - m.hi + d < options.merge_distance &&
                    c.u > m.lo - options.merge_distance) {
                    m.lo = std::min(m.lo, c.lo);
                    m.hi = std::max(m.hi, c.hi);
                    joined = true;
                    break;
                }
            }
            if (!joined) merged.push_back(c);
        }

        for (const auto& c : merged) {
            const auto range = range_of(pts, c.lo, c.hi);
            const std::size_t b = range.first, e = range.second;
            // Support along the line from the band points.
            double smin = std::numeric_limits<double>::infinity(), smax = -smin;
            for (std::size_t k = b; k < e; ++k) {
                smin = std::min(smin, pts[k].s);
                smax = std::max(smax, pts[k].s);
            }
            if (!(smax - smin >= options.min_length)) continue;
            const double ab = options.along_bin;
            const int sbins = static_cast<int>((smax - smin) / ab) + 1;
            const double zbin = 0.05;
            const int zbins = std::max(1, static_cast<int>(std::ceil((band_hi - band_lo) / zbin)));
            std::vector<int> band_count(sbins, 0), any_count(sbins, 0);
            std::vector<std::uint8_t> band_cells(static_cast<std::size_t>(sbins) * zbins, 0);
            for (std::size_t k = b; k < e; ++k) {
                int sb = std::min(sbins - 1, static_cast<int>((pts[k].s - smin) / ab));
                any_count[sb]++;
                if (pts[k].z >= band_lo && pts[k].z <= band_hi) {
                    band_count[sb]++;
                    int zb = std::min(zbins - 1, static_cast<int>((pts[k].z - band_lo) / zbin));
                    band_cells[static_cast<std::size_t>(sb) * zbins + zb] = 1;
                }
            }
            std::vector<int> nonzero;
            for (int v : band_count) {
                if (v > 0) nonzero.push_back(v);
            }
            if (nonzero.empty()) continue;
            std::nth_element(nonzero.begin(), nonzero.begin() + nonzero.size() / 2, nonzero.end());
            const int threshold = std::max(1, static_cast<int>(0.1 * nonzero[nonzero.size() / 2]));
            // Sparse faces (far walls of a single-position scan, sampled in scan lines) are
            // bridged over a few of their own point gaps, dense ones over gap_bridge.
            double bridge_m = options.gap_bridge;
            {
                std::vector<double> along;
                for (std::size_t k = b; k < e; ++k) {
                    if (pts[k].z >= band_lo && pts[k].z <= band_hi) along.push_back(pts[k].s);
                }
                std::sort(along.begin(), along.end());
                std::vector<double> gaps;
                for (std::size_t k = 1; k < along.size(); ++k) {
                    if (along[k] - along[k - 1] > 0.005) gaps.push_back(along[k] - along[k - 1]);
                }
                if (gaps.size() >= 4) {
                    std::nth_element(gaps.begin(), gaps.begin() + gaps.size() / 2, gaps.end());
                    bridge_m = std::max(bridge_m, std::min(1.0, 4 * gaps[gaps.size() / 2]));
                }
            }
            const int bridge = static_cast<int>(bridge_m / ab);
            int start = -1, last = -1;
            auto emit = [&](int first_bin, int last_bin) {
                double s0 = smin + first_bin * ab, s1 = smin + (last_bin + 1) * ab;
                if (s1 - s0 < options.min_length) return;
                // Least-squares offset on every inlier of the interval, trimmed at 2.5 sigma.
                double lo = c.lo, hi = c.hi, u = 0;
                double ext_lo = std::numeric_limits<double>::infinity(), ext_hi = -ext_lo;
                std::size_t count = 0;
                for (int iter = 0; iter < 3; ++iter) {
                    double sum = 0, sum2 = 0;
                    count = 0;
                    for (std::size_t k = b; k < e; ++k) {
                        const auto& p = pts[k];
                        if (p.s < s0 || p.s > s1 || p.u < lo || p.u > hi) continue;
                        sum += p.u;
                        sum2 += p.u * p.u;
                        ++count;
                        if (p.z >= band_lo && p.z <= band_hi) {
                            ext_lo = std::min(ext_lo, p.s);
                            ext_hi = std::max(ext_hi, p.s);
                        }
                    }
                    if (count < 10) return;
                    u = sum / count;
                    double sd = std::sqrt(std::max(0.0, sum2 / count - u * u));
                    double half = std::max(0.015, 2.5 * sd);
                    lo = std::max(c.lo, u - half);
                    hi = std::min(c.hi, u + half);
                }
                {
                    double su = 0, ss = 0;
                    std::size_t m = 0;
                    for (std::size_t k = b; k < e; ++k) {
                        const auto& p = pts[k];
                        if (p.s < s0 || p.s > s1 || p.u < lo || p.u > hi) continue;
                        su += p.u;
                        ss += p.s;
                        ++m;
                    }
                    if (m > 0) {
                        su /= m;
                        ss /= m;
                        Scatter& sc = scatter[di];
                        for (std::size_t k = b; k < e; ++k) {
                            const auto& p = pts[k];
                            if (p.s < s0 || p.s > s1 || p.u < lo || p.u > hi) continue;
                            sc.uu += (p.u - su) * (p.u - su);
                            sc.ss += (p.s - ss) * (p.s - ss);
                            sc.us += (p.u - su) * (p.s - ss);
                        }
                        sc.n += m;
                    }
                }
                int covered = 0, observed = 0;
                for (int sb = first_bin; sb <= last_bin; ++sb) {
                    observed += any_count[sb] > 0;
                    for (int zb = 0; zb < zbins; ++zb)
                        covered += band_cells[static_cast<std::size_t>(sb) * zbins + zb];
                }
                const int span = last_bin - first_bin + 1;
                Face f;
                f.direction = static_cast<int>(di);
                f.normal = c.side * n;
                f.offset = c.side * u;
                f.band_coverage = static_cast<double>(covered) / (span * zbins);
                f.observed_fraction = static_cast<double>(observed) / span;
                f.inliers = count;
                // A far wall seen only through the sensor's rays is sampled in a few scan lines:
                // its band coverage counts over the bins it was seen in.
                const double needed =
                    options.min_band_coverage * (c.by_rays ? f.observed_fraction : 1.0);
                if (f.band_coverage < needed) return;
                // s along the face's own tangent, which flips with the side.
                double a = c.side * std::max(s0, ext_lo), z = c.side * std::min(s1, ext_hi);
                f.s_min = std::min(a, z);
                f.s_max = std::max(a, z);
                if (f.length() >= options.min_length) faces.push_back(f);
            };
            for (int sb = 0; sb < sbins; ++sb) {
                if (band_count[sb] < threshold) continue;
                if (start < 0) {
                    start = sb;
                } else if (sb - last - 1 > bridge) {
                    emit(start, last);
                    start = sb;
                }
                last = sb;
            }
            if (start >= 0) emit(start, last);
        }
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
