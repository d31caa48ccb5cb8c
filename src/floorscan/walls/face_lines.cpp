#include "floorscan/walls/face_lines.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace floorscan::walls::detail {

namespace {

double angle_difference(double a, double b) {  // modulo pi, in [0, pi/2]
    double d = std::fmod(std::abs(a - b), M_PI);
    return std::min(d, M_PI - d);
}

// Inlier range [begin, end) of points sorted by u within [lo, hi].
std::pair<std::size_t, std::size_t> range_of(const std::vector<Projected>& pts, double lo,
                                             double hi) {
    auto cmp_lo = [](const Projected& p, double v) { return p.u < v; };
    auto b = std::lower_bound(pts.begin(), pts.end(), lo, cmp_lo);
    auto e = std::lower_bound(b, pts.end(), hi, cmp_lo);
    return {static_cast<std::size_t>(b - pts.begin()), static_cast<std::size_t>(e - pts.begin())};
}

bool free_at(const Raster& raster, const Vec2d& p) {
    cv::Point px = raster.pixel_of(p);
    return raster.contains(px.y, px.x) && raster.image.at<std::uint8_t>(px.y, px.x) != 0;
}

// The mean offset of the band points within the inlier distance of u, twice.
double refine_peak(const DirectionFrame& frame, double u, double d) {
    for (int iter = 0; iter < 2; ++iter) {
        auto [b, e] = range_of(frame.pts, u - d, u + d);
        double sum = 0;
        std::size_t count = 0;
        for (std::size_t k = b; k < e; ++k) {
            if (frame.band.contains(frame.pts[k].z)) {
                sum += frame.pts[k].u;
                ++count;
            }
        }
        if (count > 0) u = sum / count;
    }
    return u;
}

// side_from_counts' answer when both sides hold about as much floor or ceiling.
constexpr int kBothSides = 3;

// Free-space cells just off the face, on both sides, at up to 400 of its points: +1 or -1, 0 when
// hardly anything is seen, 2 when neither side wins.
int side_from_image(const DirectionFrame& frame, double u, std::size_t b, std::size_t e,
                    const Raster& free, const WallOptions& options) {
    const std::size_t stride = std::max<std::size_t>(1, (e - b) / 400);
    int plus = 0, minus = 0, probes = 0;
    for (std::size_t k = b; k < e; k += stride) {
        Vec2d on_face = u * frame.n + frame.pts[k].s * frame.t;
        plus += free_at(free, on_face + options.free_probe * frame.n);
        minus += free_at(free, on_face - options.free_probe * frame.n);
        ++probes;
    }
    if (plus >= 0.15 * probes && plus > 2 * minus) return 1;
    if (minus >= 0.15 * probes && minus > 2 * plus) return -1;
    // Neither side seen well enough to tell: 0, and how much was seen at all.
    return plus + minus < 0.15 * probes ? 0 : 2;
}

// Sparse scans leave the fine free-space image empty near far walls: the floor and ceiling
// evidence in strips in front of and behind the face instead.
int side_from_counts(const DirectionFrame& frame, double u, std::size_t b, std::size_t e,
                     const Raster& h) {
    double front = 0, behind = 0;
    const std::size_t coarse = std::max<std::size_t>(1, (e - b) / 100);
    for (std::size_t k = b; k < e; k += coarse) {
        Vec2d on_face = u * frame.n + frame.pts[k].s * frame.t;
        for (double dist = 0.05; dist < 1.0; dist += h.cell) {
            for (int sign : {1, -1}) {
                cv::Point px = h.pixel_of(on_face + sign * dist * frame.n);
                if (!h.contains(px.y, px.x)) continue;
                (sign > 0 ? front : behind) += h.image.at<float>(px.y, px.x);
            }
        }
    }
    if (front > 2 * behind && front > 5) return 1;
    if (behind > 2 * front && behind > 5) return -1;
    if (std::min(front, behind) > 5 && std::min(front, behind) >= 0.5 * std::max(front, behind))
        return kBothSides;
    return 0;
}

// Far walls of a single-position scan: the sensor saw them through free space.
int side_from_rays(const DirectionFrame& frame, double u, std::size_t b, std::size_t e,
                   const Raster& r) {
    const std::size_t stride = std::max<std::size_t>(1, (e - b) / 400);
    int front = 0, behind = 0;
    for (std::size_t k = b; k < e; k += stride) {
        Vec2d on_face = u * frame.n + frame.pts[k].s * frame.t;
        for (double dist = 0.1; dist < 0.6; dist += r.cell) {
            for (int sign : {1, -1}) {
                if (free_at(r, on_face + sign * dist * frame.n)) ++(sign > 0 ? front : behind);
            }
        }
    }
    if (front > 3 * behind && front >= 3) return 1;
    if (behind > 3 * front && behind >= 3) return -1;
    return 0;
}

// Band support of a candidate line along its length, in bins of along_bin (square cells of the
// band's coverage).
struct Support {
    double smin = 0;
    int sbins = 0, zbins = 0;
    std::vector<int> band_count, any_count;
    std::vector<std::uint8_t> band_cells;  // sbins x zbins, 1 where the band has points
};

Support support_of(const DirectionFrame& frame, std::size_t b, std::size_t e, double smin,
                   double smax, const WallOptions& options) {
    Support sup;
    sup.smin = smin;
    sup.sbins = static_cast<int>((smax - smin) / options.along_bin) + 1;
    const double zbin = options.along_bin;
    sup.zbins = std::max(1, static_cast<int>(std::ceil((frame.band.hi - frame.band.lo) / zbin)));
    sup.band_count.assign(sup.sbins, 0);
    sup.any_count.assign(sup.sbins, 0);
    sup.band_cells.assign(static_cast<std::size_t>(sup.sbins) * sup.zbins, 0);
    for (std::size_t k = b; k < e; ++k) {
        const Projected& p = frame.pts[k];
        int sb = std::min(sup.sbins - 1, static_cast<int>((p.s - smin) / options.along_bin));
        sup.any_count[sb]++;
        if (!frame.band.contains(p.z)) continue;
        sup.band_count[sb]++;
        int zb = std::min(sup.zbins - 1, static_cast<int>((p.z - frame.band.lo) / zbin));
        sup.band_cells[static_cast<std::size_t>(sb) * sup.zbins + zb] = 1;
    }
    return sup;
}

// Sparse faces (far walls of a single-position scan, sampled in scan lines) are bridged over a
// few of their own point gaps, dense ones over gap_bridge.
double bridge_length(const DirectionFrame& frame, std::size_t b, std::size_t e,
                     const WallOptions& options) {
    std::vector<double> along;
    for (std::size_t k = b; k < e; ++k) {
        if (frame.band.contains(frame.pts[k].z)) along.push_back(frame.pts[k].s);
    }
    std::sort(along.begin(), along.end());
    std::vector<double> gaps;
    for (std::size_t k = 1; k < along.size(); ++k) {
        if (along[k] - along[k - 1] > 0.005) gaps.push_back(along[k] - along[k - 1]);
    }
    if (gaps.size() < 4) return options.gap_bridge;
    std::nth_element(gaps.begin(), gaps.begin() + gaps.size() / 2, gaps.end());
    return std::max(options.gap_bridge, std::min(1.0, 4 * gaps[gaps.size() / 2]));
}

// The inliers of one interval [s0, s1] of a line, fitted by least squares.
struct IntervalFit {
    double u = 0, lo = 0, hi = 0;   // offset and trimmed inlier range
    double ext_lo = 0, ext_hi = 0;  // extent of the band inliers along the line
    std::size_t count = 0;
};

bool in_interval(const Projected& p, double s0, double s1, double lo, double hi) {
    return !(p.s < s0 || p.s > s1 || p.u < lo || p.u > hi);
}

// Least-squares offset on every inlier of the interval, trimmed at 2.5 sigma; false when fewer
// than ten inliers.
bool fit_interval(const DirectionFrame& frame, std::size_t b, std::size_t e, const Candidate& c,
                  double s0, double s1, IntervalFit& fit) {
    fit.lo = c.lo;
    fit.hi = c.hi;
    fit.ext_lo = std::numeric_limits<double>::infinity();
    fit.ext_hi = -fit.ext_lo;
    for (int iter = 0; iter < 3; ++iter) {
        double sum = 0, sum2 = 0;
        fit.count = 0;
        for (std::size_t k = b; k < e; ++k) {
            const Projected& p = frame.pts[k];
            if (!in_interval(p, s0, s1, fit.lo, fit.hi)) continue;
            sum += p.u;
            sum2 += p.u * p.u;
            ++fit.count;
            if (frame.band.contains(p.z)) {
                fit.ext_lo = std::min(fit.ext_lo, p.s);
                fit.ext_hi = std::max(fit.ext_hi, p.s);
            }
        }
        if (fit.count < 10) return false;
        fit.u = sum / fit.count;
        double sd = std::sqrt(std::max(0.0, sum2 / fit.count - fit.u * fit.u));
        double half = std::max(0.015, 2.5 * sd);
        fit.lo = std::max(c.lo, fit.u - half);
        fit.hi = std::min(c.hi, fit.u + half);
    }
    return true;
}

// The scatter of the fit's inliers about their mean, into the direction's pool.
void add_scatter(const DirectionFrame& frame, std::size_t b, std::size_t e, double s0, double s1,
                 const IntervalFit& fit, Scatter& sc) {
    double su = 0, ss = 0;
    std::size_t m = 0;
    for (std::size_t k = b; k < e; ++k) {
        const Projected& p = frame.pts[k];
        if (!in_interval(p, s0, s1, fit.lo, fit.hi)) continue;
        su += p.u;
        ss += p.s;
        ++m;
    }
    if (m == 0) return;
    su /= m;
    ss /= m;
    for (std::size_t k = b; k < e; ++k) {
        const Projected& p = frame.pts[k];
        if (!in_interval(p, s0, s1, fit.lo, fit.hi)) continue;
        sc.uu += (p.u - su) * (p.u - su);
        sc.ss += (p.s - ss) * (p.s - ss);
        sc.us += (p.u - su) * (p.s - ss);
    }
    sc.n += m;
}

// The face of the support bins [first_bin, last_bin] of a candidate, if it is long and covered
// enough.
void emit_face(const DirectionFrame& frame, const Candidate& c, std::size_t b, std::size_t e,
               const Support& sup, int first_bin, int last_bin, const WallOptions& options,
               std::vector<Face>& faces, Scatter& scatter) {
    const double s0 = sup.smin + first_bin * options.along_bin;
    const double s1 = sup.smin + (last_bin + 1) * options.along_bin;
    if (s1 - s0 < options.min_length) return;
    IntervalFit fit;
    if (!fit_interval(frame, b, e, c, s0, s1, fit)) return;
    add_scatter(frame, b, e, s0, s1, fit, scatter);
    int covered = 0, observed = 0;
    for (int sb = first_bin; sb <= last_bin; ++sb) {
        observed += sup.any_count[sb] > 0;
        for (int zb = 0; zb < sup.zbins; ++zb)
            covered += sup.band_cells[static_cast<std::size_t>(sb) * sup.zbins + zb];
    }
    const int span = last_bin - first_bin + 1;
    Face f;
    f.direction = frame.index;
    f.normal = c.side * frame.n;
    f.offset = c.side * fit.u + c.shift;
    f.band_coverage = static_cast<double>(covered) / (span * sup.zbins);
    f.observed_fraction = static_cast<double>(observed) / span;
    f.inliers = fit.count;
    // A far wall seen only through the sensor's rays is sampled in a few scan lines: its band
    // coverage counts over the bins it was seen in.
    const double needed = options.min_band_coverage * (c.by_rays ? f.observed_fraction : 1.0);
    if (f.band_coverage < needed) return;
    // s along the face's own tangent, which flips with the side.
    double a = c.side * std::max(s0, fit.ext_lo), z = c.side * std::min(s1, fit.ext_hi);
    f.s_min = std::min(a, z);
    f.s_max = std::max(a, z);
    if (f.length() >= options.min_length) faces.push_back(f);
}

}  // namespace

DirectionFrame project_direction(const VerticalPoints& points, const Direction& direction,
                                 int index, double tolerance_rad, const Band& band) {
    DirectionFrame frame;
    frame.index = index;
    frame.n = direction.normal();
    frame.t = Vec2d(-frame.n.y(), frame.n.x());
    frame.band = band;
    const std::vector<float>& z = points.band_z.empty() ? points.z : points.band_z;
    for (std::size_t i = 0; i < points.xy.size(); ++i) {
        if (angle_difference(points.angle[i], direction.angle) > tolerance_rad) continue;
        frame.pts.push_back(
            {frame.n.dot(points.xy[i]), frame.t.dot(points.xy[i]), z[i], points.z[i]});
    }
    std::sort(frame.pts.begin(), frame.pts.end(),
              [](const Projected& a, const Projected& b) { return a.u < b.u; });
    return frame;
}

std::vector<double> offset_peaks(const DirectionFrame& frame, const WallOptions& options) {
    const auto& pts = frame.pts;
    const double d = options.inlier_distance;
    const double u0 = pts.front().u - 5 * options.offset_bin;
    const int nbins = static_cast<int>((pts.back().u - u0) / options.offset_bin) + 6;
    std::vector<double> hist(nbins, 0.0);
    for (const auto& p : pts) {
        if (frame.band.contains(p.z)) hist[static_cast<int>((p.u - u0) / options.offset_bin)] += 1;
    }
    // Triangular smoothing over the inlier distance.
    const int w = std::max(1, static_cast<int>(std::lround(d / options.offset_bin)));
    std::vector<double> smooth(nbins, 0.0);
    for (int i = 0; i < nbins; ++i) {
        for (int k = -w; k <= w; ++k) {
            if (i + k >= 0 && i + k < nbins) smooth[i] += hist[i + k] * (w + 1 - std::abs(k));
        }
    }
    std::vector<double> peaks;
    for (int i = 0; i < nbins; ++i) {
        bool is_max = smooth[i] >= 20;
        for (int k = -w; k <= w && is_max; ++k) {
            int j = i + k;
            if (k == 0 || j < 0 || j >= nbins) continue;
            if (smooth[j] > smooth[i] || (smooth[j] == smooth[i] && j < i)) is_max = false;
        }
        if (is_max) peaks.push_back(refine_peak(frame, u0 + (i + 0.5) * options.offset_bin, d));
    }
    return peaks;
}

Candidate free_side(const DirectionFrame& frame, double u, const FaceInput& input,
                    const WallOptions& options) {
    const double d = options.inlier_distance;
    Candidate c{u, 0, u - d, u + d, false};
    auto [b, e] = range_of(frame.pts, u - d, u + d);
    int side = side_from_image(frame, u, b, e, *input.free, options);
    if (side == 0 && input.horizontal) side = side_from_counts(frame, u, b, e, *input.horizontal);
    if (side == 2 || side == kBothSides) side = 0;
    if (side == 0 && input.rays) {
        side = side_from_rays(frame, u, b, e, *input.rays);
        c.by_rays = side != 0;
    }
    c.side = side;
    return c;
}

std::vector<Candidate> free_sides(const DirectionFrame& frame, const std::vector<double>& peaks,
                                  std::size_t i, const FaceInput& input,
                                  const WallOptions& options) {
    const double u = peaks[i], d = options.inlier_distance;
    const auto [b, e] = range_of(frame.pts, u - d, u + d);
    // A face of a resolved wall has its other face's line within max_thickness.
    bool alone = true;
    for (std::size_t k = 0; k < peaks.size(); ++k) {
        if (k != i && std::abs(peaks[k] - u) <= options.max_thickness) alone = false;
    }
    // The floor, not the ceiling, tells: the ceiling is seen over built-ins too.
    if (alone && input.floor) {
        const int seen = side_from_image(frame, u, b, e, *input.free, options);
        if (seen != 1 && seen != -1 &&
            side_from_counts(frame, u, b, e, *input.floor) == kBothSides) {
            const double shift = 0.5 * options.default_thickness;
            return {{u, 1, u - d, u + d, false, shift}, {u, -1, u - d, u + d, false, shift}};
        }
    }
    const Candidate c = free_side(frame, u, input, options);
    if (c.side == 0) return {};
    return {c};
}

std::vector<Candidate> merge_doubled(const std::vector<Candidate>& candidates,
                                     const WallOptions& options) {
    const double d = options.inlier_distance;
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
    return merged;
}

void split_along(const DirectionFrame& frame, const Candidate& c, const WallOptions& options,
                 std::vector<Face>& faces, Scatter& scatter) {
    const auto [b, e] = range_of(frame.pts, c.lo, c.hi);
    double smin = std::numeric_limits<double>::infinity(), smax = -smin;
    for (std::size_t k = b; k < e; ++k) {
        smin = std::min(smin, frame.pts[k].s);
        smax = std::max(smax, frame.pts[k].s);
    }
    if (!(smax - smin >= options.min_length)) return;
    const Support sup = support_of(frame, b, e, smin, smax, options);
    std::vector<int> nonzero;
    for (int v : sup.band_count) {
        if (v > 0) nonzero.push_back(v);
    }
    if (nonzero.empty()) return;
    std::nth_element(nonzero.begin(), nonzero.begin() + nonzero.size() / 2, nonzero.end());
    const int threshold = std::max(1, static_cast<int>(0.1 * nonzero[nonzero.size() / 2]));
    const int bridge = static_cast<int>(bridge_length(frame, b, e, options) / options.along_bin);
    int start = -1, last = -1;
    for (int sb = 0; sb < sup.sbins; ++sb) {
        if (sup.band_count[sb] < threshold) continue;
        if (start < 0) {
            start = sb;
        } else if (sb - last - 1 > bridge) {
            emit_face(frame, c, b, e, sup, start, last, options, faces, scatter);
            start = sb;
        }
        last = sb;
    }
    if (start >= 0) emit_face(frame, c, b, e, sup, start, last, options, faces, scatter);
}

}  // namespace floorscan::walls::detail
