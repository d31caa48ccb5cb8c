#include "floorscan/cloud/up_profile.h"

#include <algorithm>
#include <cmath>

namespace floorscan::cloud {

namespace {

constexpr double kBin = 0.02;            // m
constexpr double kHorizontalCos = 0.96;  // normals within ~16 degrees of the direction
constexpr double kHalfWindow = 0.06;     // m, a floor or ceiling is thinner than +-6 cm
constexpr double kNear = 0.2;            // m, the reference level lies 20-50 cm to the side
constexpr double kFar = 0.5;
constexpr double kMinPlaneGap = 0.12;  // m, between two planes of the profile

std::vector<double> prefix_of(const std::vector<double>& hist) {
    std::vector<double> prefix(hist.size() + 1, 0.0);
    for (std::size_t i = 0; i < hist.size(); ++i) prefix[i + 1] = prefix[i] + hist[i];
    return prefix;
}

std::ptrdiff_t bins(double metres) {
    return static_cast<std::ptrdiff_t>(std::lround(metres / kBin));
}

// How far the window of bin i stands out over the mean density 20-50 cm to its sides: over the
// emptier side, or with `both_sides` over the fuller one (a thin surface in the open stands out
// from both sides; a step in the walls' density, at a window's head or a lintel, from one).
double stands_out(const std::vector<double>& prefix, std::ptrdiff_t i, bool both_sides) {
    const std::ptrdiff_t half = bins(kHalfWindow), near = bins(kNear), far = bins(kFar);
    const double window = HeightProfile::sum(prefix, i - half, i + half);
    const double width = static_cast<double>(2 * half + 1);
    const double side = static_cast<double>(far - near + 1);
    const double below = HeightProfile::sum(prefix, i - far, i - near) / side;
    const double above = HeightProfile::sum(prefix, i + near, i + far) / side;
    const double reference = both_sides ? std::max(below, above) : std::min(below, above);
    return std::max(0.0, window - width * reference);
}

// The mean t of the histogram within the window around bin i (flat-topped windows make the
// argmax coarse).
double window_centre(const HeightProfile& p, std::ptrdiff_t i) {
    const std::ptrdiff_t half = bins(kHalfWindow);
    double weight = 0, moment = 0;
    for (std::ptrdiff_t j = std::max<std::ptrdiff_t>(0, i - half);
         j <= std::min(p.size() - 1, i + half); ++j) {
        weight += p.horizontal[static_cast<std::size_t>(j)];
        moment += p.horizontal[static_cast<std::size_t>(j)] * p.at(j);
    }
    return weight > 0 ? moment / weight : p.at(i);
}

// Local maxima of `values` over +-`reach` bins, strongest first.
std::vector<std::ptrdiff_t> local_maxima(const std::vector<double>& values, std::ptrdiff_t reach) {
    std::vector<std::ptrdiff_t> out;
    const auto n = static_cast<std::ptrdiff_t>(values.size());
    for (std::ptrdiff_t i = 0; i < n; ++i) {
        const double v = values[static_cast<std::size_t>(i)];
        if (!(v > 0)) continue;
        bool is_max = true;
        for (std::ptrdiff_t j = std::max<std::ptrdiff_t>(0, i - reach);
             j <= std::min(n - 1, i + reach) && is_max; ++j) {
            const double w = values[static_cast<std::size_t>(j)];
            if (w > v || (w == v && j < i)) is_max = false;
        }
        if (is_max) out.push_back(i);
    }
    std::sort(out.begin(), out.end(), [&](std::ptrdiff_t a, std::ptrdiff_t b) {
        return values[static_cast<std::size_t>(a)] > values[static_cast<std::size_t>(b)];
    });
    return out;
}

}  // namespace

std::ptrdiff_t HeightProfile::index(double t) const {
    return static_cast<std::ptrdiff_t>(std::floor((t - start) / bin));
}

double HeightProfile::sum(const std::vector<double>& prefix, std::ptrdiff_t a, std::ptrdiff_t b) {
    const auto size = static_cast<std::ptrdiff_t>(prefix.size()) - 1;
    a = std::clamp<std::ptrdiff_t>(a, 0, size);
    b = std::clamp<std::ptrdiff_t>(b + 1, 0, size);
    return b > a ? prefix[static_cast<std::size_t>(b)] - prefix[static_cast<std::size_t>(a)] : 0.0;
}

HeightProfile height_profile(const PointCloud& cloud, const Vec3d& direction) {
    HeightProfile p;
    const Vec3f d = direction.cast<float>();
    std::vector<float> t;
    t.reserve(cloud.size());
    for (const auto& pos : cloud.positions) {
        const float v = pos.dot(d);
        if (std::isfinite(v)) t.push_back(v);
    }
    if (t.size() < 10) return p;
    std::vector<float> sorted = t;
    auto quantile = [&](double q) {
        auto k = static_cast<std::ptrdiff_t>(q * static_cast<double>(sorted.size() - 1));
        std::nth_element(sorted.begin(), sorted.begin() + k, sorted.end());
        return static_cast<double>(sorted[static_cast<std::size_t>(k)]);
    };
    const double lo = quantile(0.01), hi = quantile(0.99);
    if (!(hi - lo > 0.3)) return p;
    // Coarser bins for absurd extents keep the histogram bounded (20,000 bins).
    p.bin = std::max(kBin, (hi - lo + 1.0) / 20000.0);
    p.start = lo - 0.5;
    const auto n = static_cast<std::size_t>((hi - lo + 1.0) / p.bin) + 1;
    p.horizontal.assign(n, 0.0);
    p.all.assign(n, 0.0);
    const bool normals = cloud.has_normals();
    for (std::size_t i = 0, k = 0; i < cloud.size(); ++i) {
        const float v = cloud.positions[i].dot(d);
        if (!std::isfinite(v)) continue;
        ++k;
        const double b = (v - p.start) / p.bin;
        if (!(b >= 0 && b < static_cast<double>(n))) continue;
        const auto bin = static_cast<std::size_t>(b);
        p.all[bin] += 1;
        if (normals && std::abs(cloud.normals[i].dot(d)) >= kHorizontalCos) p.horizontal[bin] += 1;
    }
    if (!normals) p.horizontal = p.all;
    for (double v : p.all) p.all_total += v;
    for (double v : p.horizontal) p.horizontal_total += v;
    return p;
}

std::vector<Plane> profile_planes(const HeightProfile& profile) {
    std::vector<Plane> planes;
    if (profile.size() == 0 || profile.all_total <= 0) return planes;
    const std::vector<double> prefix = prefix_of(profile.horizontal);
    std::vector<double> strength(profile.horizontal.size(), 0.0);
    for (std::ptrdiff_t i = 0; i < profile.size(); ++i) {
        strength[static_cast<std::size_t>(i)] = stands_out(prefix, i, false);
    }
    for (std::ptrdiff_t i : local_maxima(strength, bins(kMinPlaneGap))) {
        planes.push_back(
            {window_centre(profile, i), strength[static_cast<std::size_t>(i)] / profile.all_total});
    }
    return planes;
}

PlanePair floor_ceiling_pair(const std::vector<Plane>& planes, double min_separation_m) {
    PlanePair pair;
    if (planes.size() < 2) return pair;
    const Plane& first = planes.front();
    const Plane* second = nullptr;
    for (std::size_t i = 1; i < planes.size() && !second; ++i) {
        if (std::abs(planes[i].t - first.t) >= min_separation_m) second = &planes[i];
    }
    if (!second) return pair;
    pair.found = true;
    pair.low = first.t < second->t ? first : *second;
    pair.high = first.t < second->t ? *second : first;
    return pair;
}

double storey_likelihood(double separation_m) {
    // Storeys are 2.2-3.6 m high: a pair much further apart is more likely two walls, and one
    // much closer a corridor's two walls (penalised harder: halls and atria are tall).
    constexpr double kTypical = 2.8, kTolerance = 1.3, kLowPenalty = 4.0;
    if (!(separation_m > 0)) return 0;
    double off = std::abs(std::log(separation_m / kTypical)) - std::log(kTolerance);
    if (separation_m < kTypical) off *= kLowPenalty;
    return std::exp(-std::max(0.0, off));
}

double profile_extent(const HeightProfile& profile) {
    if (profile.all_total <= 0) return 0;
    double seen = 0, lo = 0, hi = 0;
    bool have_lo = false;
    for (std::ptrdiff_t i = 0; i < profile.size(); ++i) {
        seen += profile.all[static_cast<std::size_t>(i)];
        if (!have_lo && seen >= 0.02 * profile.all_total) lo = profile.at(i), have_lo = true;
        if (seen <= 0.98 * profile.all_total) hi = profile.at(i);
    }
    return hi - lo;
}

ThinSurfaces thin_surfaces(const HeightProfile& profile, double low_t, double high_t,
                           double near_m) {
    ThinSurfaces out;
    if (profile.size() == 0 || profile.all_total <= 0) return out;
    const std::vector<double> prefix = prefix_of(profile.horizontal);
    const double margin = 0.25;  // m, off the planes themselves
    const double mid = 0.5 * (low_t + high_t);
    std::vector<double> thin(profile.horizontal.size(), 0.0);
    for (std::ptrdiff_t i = profile.index(low_t + margin); i <= profile.index(high_t - margin);
         ++i) {
        if (i >= 0 && i < profile.size())
            thin[static_cast<std::size_t>(i)] = stands_out(prefix, i, true);
    }
    for (std::ptrdiff_t i : local_maxima(thin, bins(kHalfWindow))) {
        const double t = profile.at(i);
        const double value = thin[static_cast<std::size_t>(i)] / profile.all_total;
        if (t < mid && t - low_t <= near_m) out.near_low += value;
        if (t >= mid && high_t - t <= near_m) out.near_high += value;
    }
    return out;
}

Clutter clutter_near(const HeightProfile& profile, double low_t, double high_t, double gap_m,
                     double depth_m) {
    Clutter out;
    if (profile.size() == 0 || profile.all_total <= 0) return out;
    const std::vector<double> prefix = prefix_of(profile.all);
    depth_m = std::min(depth_m, 0.5 * (high_t - low_t) - gap_m);
    if (depth_m <= 0) return out;
    out.near_low = HeightProfile::sum(prefix, profile.index(low_t + gap_m),
                                      profile.index(low_t + gap_m + depth_m)) /
                   profile.all_total;
    out.near_high = HeightProfile::sum(prefix, profile.index(high_t - gap_m - depth_m),
                                       profile.index(high_t - gap_m)) /
                    profile.all_total;
    return out;
}

}  // namespace floorscan::cloud
