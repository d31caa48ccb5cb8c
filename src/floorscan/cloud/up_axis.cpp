#include "floorscan/cloud/up_axis.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "floorscan/cloud/voxel.h"
#include "floorscan/core/error.h"

namespace floorscan::cloud {

namespace {

constexpr double kBin = 0.02;             // histogram bin (m)
constexpr double kVoxel = 0.05;           // area weighting: one point per 5 cm voxel
constexpr double kPeakHalfWidth = 0.06;   // a floor or ceiling is thinner than +-6 cm
constexpr double kMinStorey = 1.5;        // floor and ceiling are at least this far apart (m)
constexpr double kTypicalStorey = 2.8;    // m
constexpr double kStoreyTolerance = 1.3;  // factor either way without penalty
constexpr double kLowStoreyPenalty = 4.0;
constexpr double kZUpPrior = 1.25;
// How far the points between the peaks must lean to one half to decide the sign: 5 %, but 15 %
// to turn a z axis upside down (a sloped ceiling puts a whole surface into the upper half, and
// scanners write z up).
constexpr double kMinLean = 0.05;
constexpr double kMinLeanAgainstZUp = 0.15;
// Thin surfaces between the peaks decide first when they hold this share of the surface and
// lean this much to one half.
constexpr double kMinThin = 0.02;
constexpr double kMinThinLean = 0.25;
// Points kept (every n-th) before the 5 cm voxels. On the 10 M-point demo (2.57 M points after
// the plan's 1.5 cm grid) every third point occupies 233 k of the 301 k voxels that all of them
// do, with the same axis and peaks, in 0.08 s instead of 0.13 s.
constexpr std::size_t kMaxInput = 1000000;

struct AxisScore {
    double score = 0;
    double low_peak = 0, high_peak = 0;     // fraction of points in the end peaks above background
    double beyond = 0;                      // fraction of points outside the two peaks
    double normal_fraction = 0;             // fraction of normals within ~18 degrees of the axis
    double floor_at = 0, ceiling_at = 0;    // peak positions (m)
    double below_mid = 0, above_mid = 0;    // points between the peaks, lower and upper half
    double normal_sign = 0;                 // mean sign of horizontal normals between the peaks
    double thin_below = 0, thin_above = 0;  // thin-peak strength between the peaks, per half
};

std::string fmt(double v, const char* f = "%.2f") {
    char buf[32];
    std::snprintf(buf, sizeof buf, f, v);
    return buf;
}

AxisScore score_axis(const PointCloud& cloud, int axis) {
    AxisScore s;
    std::vector<float> v;
    v.reserve(cloud.size());
    for (const auto& p : cloud.positions) {
        if (std::isfinite(p[axis])) v.push_back(p[axis]);
    }
    if (v.size() < 10) return s;
    std::vector<float> sorted = v;
    auto at = [&](double f) {
        auto k = static_cast<std::size_t>(f * static_cast<double>(sorted.size() - 1));
        std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(k),
                         sorted.end());
        return static_cast<double>(sorted[k]);
    };
    double lo = at(0.01), hi = at(0.99);
    double extent = hi - lo;
    if (!(extent > 0.3)) return s;
    double bin = std::max(kBin, (extent + 1.0) / 20000.0);
    double start = lo - 0.5;
    auto nbins = static_cast<std::size_t>((extent + 1.0) / bin) + 1;
    std::vector<double> hist(nbins, 0.0);
    for (float c : v) {
        double b = (c - start) / bin;
        if (b >= 0 && b < static_cast<double>(nbins)) hist[static_cast<std::size_t>(b)] += 1;
    }
    const double n = static_cast<double>(v.size());
    const auto half = static_cast<std::ptrdiff_t>(std::lround(kPeakHalfWidth / bin));
    const auto near = static_cast<std::ptrdiff_t>(std::lround(0.2 / bin));
    const auto far = static_cast<std::ptrdiff_t>(std::lround(0.5 / bin));
    const auto size = static_cast<std::ptrdiff_t>(nbins);
    std::vector<double> prefix(nbins + 1, 0.0);
    for (std::size_t i = 0; i < nbins; ++i) prefix[i + 1] = prefix[i] + hist[i];
    auto sum = [&](std::ptrdiff_t a, std::ptrdiff_t b) {  // bins [a, b]
        a = std::clamp<std::ptrdiff_t>(a, 0, size);
        b = std::clamp<std::ptrdiff_t>(b + 1, 0, size);
        return b > a ? prefix[static_cast<std::size_t>(b)] - prefix[static_cast<std::size_t>(a)]
                     : 0.0;
    };
    // A thin peak stands out from the bins 20-50 cm to either side; the emptier side is the
    // reference, so a floor with nothing below it is not penalised for furniture above it.
    // How far bin i's window stands out over the mean density of the bins near..far to its sides:
    // over the emptier side, or with `both_sides` over the fuller one.
    auto stands_out = [&](std::ptrdiff_t i, bool both_sides) {
        const double window = sum(i - half, i + half);
        const double width = static_cast<double>(2 * half + 1);
        const double below = sum(i - far, i - near) / static_cast<double>(far - near + 1);
        const double above = sum(i + near, i + far) / static_cast<double>(far - near + 1);
        const double reference = both_sides ? std::max(below, above) : std::min(below, above);
        return std::max(0.0, window - width * reference);
    };
    std::vector<double> strength(nbins, 0.0);
    for (std::ptrdiff_t i = 0; i < size; ++i) {
        strength[static_cast<std::size_t>(i)] = stands_out(i, false);
    }
    auto first = static_cast<std::size_t>(std::max_element(strength.begin(), strength.end()) -
                                          strength.begin());
    const auto gap = static_cast<std::ptrdiff_t>(std::lround(kMinStorey / bin));
    std::size_t second = first;
    double best = -1;
    for (std::ptrdiff_t i = 0; i < size; ++i) {
        if (std::abs(i - static_cast<std::ptrdiff_t>(first)) < gap) continue;
        if (strength[static_cast<std::size_t>(i)] > best) {
            best = strength[static_cast<std::size_t>(i)];
            second = static_cast<std::size_t>(i);
        }
    }
    if (best < 0) second = first;
    std::size_t low = std::min(first, second), high = std::max(first, second);
    s.low_peak = strength[low] / n;
    s.high_peak = high != low ? strength[high] / n : 0.0;
    // The peak's position is the mean of its window (flat-topped windows make argmax coarse).
    auto centre = [&](std::size_t i) {
        double weight = 0, moment = 0;
        for (std::ptrdiff_t j = static_cast<std::ptrdiff_t>(i) - half;
             j <= static_cast<std::ptrdiff_t>(i) + half; ++j) {
            if (j < 0 || j >= size) continue;
            double h = hist[static_cast<std::size_t>(j)];
            weight += h;
            moment += h * (static_cast<double>(j) + 0.5);
        }
        return start + (weight > 0 ? moment / weight : static_cast<double>(i) + 0.5) * bin;
    };
    s.floor_at = centre(low);
    s.ceiling_at = centre(high);
    double mid = 0.5 * (s.floor_at + s.ceiling_at);
    double inner_lo = s.floor_at + 0.2, inner_hi = s.ceiling_at - 0.2;
    double below = 0, above = 0;
    for (float c : v) {
        if (c > inner_lo && c < mid)
            below += 1;
        else if (c >= mid && c < inner_hi)
            above += 1;
    }
    s.below_mid = below / n;
    s.above_mid = above / n;
    // Thin horizontal surfaces between the peaks (local maxima of the peak strength): table tops
    // and seats, seen from above, lie in the lower half; walls and sloped ceilings spread over
    // the heights and make no thin peaks.
    // A thin surface stands out from both sides (a step in the walls' density, at a window's head
    // or a door's lintel, stands out from one side only).
    std::vector<double> thin(nbins, 0.0);
    for (std::ptrdiff_t i = 0; i < size; ++i) {
        thin[static_cast<std::size_t>(i)] = stands_out(i, true);
    }
    for (std::ptrdiff_t i = 0; i < size; ++i) {
        double at = start + (static_cast<double>(i) + 0.5) * bin;
        if (at <= inner_lo || at >= inner_hi) continue;
        double value = thin[static_cast<std::size_t>(i)];
        bool is_max = value > 0;
        for (std::ptrdiff_t j = i - half; j <= i + half && is_max; ++j) {
            if (j >= 0 && j < size && j != i && thin[static_cast<std::size_t>(j)] > value)
                is_max = false;
        }
        if (!is_max) continue;
        (at < mid ? s.thin_below : s.thin_above) += value / n;
    }
    if (cloud.has_normals()) {
        // Floors and ceilings both face into the room, so their normals say nothing about up;
        // horizontal surfaces between them (table tops, seats, shelves) are seen from above
        // and face up.
        double along = 0, interior = 0, interior_sum = 0, total = 0;
        for (std::size_t i = 0; i < cloud.size(); ++i) {
            const Vec3f& nrm = cloud.normals[i];
            float len = nrm.norm();
            if (!(len > 0.5f)) continue;
            total += 1;
            double comp = nrm[axis] / len;
            if (std::abs(comp) < 0.95) continue;
            along += 1;
            double c = cloud.positions[i][axis];
            if (c > inner_lo && c < inner_hi) {
                interior += 1;
                interior_sum += comp > 0 ? 1.0 : -1.0;
            }
        }
        if (total > 0) s.normal_fraction = along / total;
        if (interior >= 0.01 * total) s.normal_sign = interior_sum / interior;
    }
    s.score = s.low_peak + s.high_peak;
    // Storeys are 2.2-3.6 m high: a pair of peaks much further apart is more likely two walls.
    double separation = s.ceiling_at - s.floor_at;
    if (high != low) {
        double off = std::abs(std::log(separation / kTypicalStorey)) - std::log(kStoreyTolerance);
        // Below ~2.15 m no storey is that low, but a corridor's two long walls are: penalise
        // short separations much harder than tall ones (halls and atria are tall).
        if (separation < kTypicalStorey) off *= kLowStoreyPenalty;
        s.score *= std::exp(-std::max(0.0, off));
    }
    if (cloud.has_normals()) s.score *= 0.25 + s.normal_fraction;
    // Scanners, SLAM exports (PCL, RTAB-Map) and LAS write z up; y up (graphics, ARKit) must
    // win clearly, so that a room whose two long walls outweigh its floor stays upright.
    if (axis == 2) s.score *= kZUpPrior;
    return s;
}

}  // namespace

Eigen::Matrix3d up_rotation(const std::string& axis) {
    Eigen::Matrix3d r;
    if (axis == "+z") {
        r.setIdentity();
    } else if (axis == "-z") {
        r << 1, 0, 0, 0, -1, 0, 0, 0, -1;
    } else if (axis == "+y") {
        r << 1, 0, 0, 0, 0, -1, 0, 1, 0;
    } else if (axis == "-y") {
        r << 1, 0, 0, 0, 0, 1, 0, -1, 0;
    } else if (axis == "+x") {
        r << 0, 0, -1, 0, 1, 0, 1, 0, 0;
    } else if (axis == "-x") {
        r << 0, 0, 1, 0, 1, 0, -1, 0, 0;
    } else {
        throw UsageError(
            "cloud", "", "",
            "unknown up axis '" + axis + "' (expected +x, -x, +y, -y, +z, -z or auto)");
    }
    return r;
}

UpGuess detect_up_axis(const PointCloud& cloud) {
    UpGuess g;
    if (cloud.size() < 10) {
        g.evidence = "too few points: assuming +z";
        return g;
    }
    // Counting voxels instead of points weighs surfaces by area, not by how close they were
    // to the sensor (a wall beside a scanner gets more points than the whole floor).
    PointCloud sample;
    if (cloud.size() > kMaxInput) {
        std::size_t step = cloud.size() / kMaxInput + 1;
        sample.origin = cloud.origin;
        for (std::size_t i = 0; i < cloud.size(); i += step) sample.push_back_from(cloud, i);
        sample = voxel_downsample(sample, kVoxel);
    } else {
        sample = voxel_downsample(cloud, kVoxel);
    }
    AxisScore scores[3];
#pragma omp parallel for schedule(dynamic, 1)
    for (int a = 0; a < 3; ++a) scores[a] = score_axis(sample, a);
    int best = 2;
    for (int a = 0; a < 3; ++a) {
        if (scores[a].score > scores[best].score) best = a;
    }
    const AxisScore& s = scores[best];
    const char* names = "xyz";
    bool positive = true;
    std::string sign_why;
    if (std::abs(s.normal_sign) > 0.3) {
        positive = s.normal_sign > 0;
        sign_why = "horizontal surfaces between floor and ceiling face " +
                   std::string(positive ? "+" : "-") + names[best];
    } else if (double thin = s.thin_below + s.thin_above;
               thin >= kMinThin && std::abs(s.thin_below - s.thin_above) >= kMinThinLean * thin) {
        positive = s.thin_below > s.thin_above;
        sign_why =
            "thin horizontal surfaces between floor and ceiling (tables, seats) lie in the " +
            std::string(positive ? "lower" : "upper") + " half";
    } else {
        double total = s.below_mid + s.above_mid;
        double lean = total > 0 ? (s.below_mid - s.above_mid) / total : 0.0;
        if (std::abs(lean) < kMinLean || (best == 2 && lean < 0 && -lean < kMinLeanAgainstZUp)) {
            sign_why = "points between the peaks lean " + fmt(100 * std::abs(lean), "%.0f") +
                       "% to one half, too little: assuming the positive direction";
        } else {
            positive = lean > 0;
            sign_why = fmt(100 * std::max(s.below_mid, s.above_mid) / total, "%.0f") +
                       "% of the points between the peaks lie in the " +
                       (positive ? "lower" : "upper") + " half";
        }
    }
    g.axis = std::string(positive ? "+" : "-") + names[best];
    g.rotation = up_rotation(g.axis);
    double floor_at = (positive ? s.floor_at : s.ceiling_at) + sample.origin[best];
    double ceiling_at = (positive ? s.ceiling_at : s.floor_at) + sample.origin[best];
    g.floor_at = floor_at;
    g.ceiling_at = ceiling_at;
    g.peak_fraction = s.high_peak > 0 ? s.low_peak + s.high_peak : 0.0;
    g.evidence = std::string("floor/ceiling peaks along ") + names[best] + " at " + fmt(floor_at) +
                 " and " + fmt(ceiling_at) + " m holding " +
                 fmt(100 * (s.low_peak + s.high_peak), "%.1f") + "% of the surface";
    g.evidence += " (scores x " + fmt(scores[0].score, "%.3f") + ", y " +
                  fmt(scores[1].score, "%.3f") + ", z " + fmt(scores[2].score, "%.3f") + "); ";
    g.evidence += sign_why;
    return g;
}

}  // namespace floorscan::cloud
