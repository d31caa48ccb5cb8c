#include "floorscan/cloud/up_axis.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "floorscan/core/error.h"

namespace floorscan::cloud {

namespace {

constexpr double kBin = 0.02;          // m
constexpr std::size_t kMaxSamples = 400000;

struct AxisScore {
    double score = 0;
    double low_peak = 0, high_peak = 0;    // fraction of points in the end peaks above background
    double beyond = 0;                     // fraction of points outside the two peaks
    double normal_fraction = 0;            // fraction of normals within ~18 degrees of the axis
    double floor_at = 0, ceiling_at = 0;   // peak positions (m)
    double below_mid = 0, above_mid = 0;   // points between the peaks, lower and upper half
    double normal_sign = 0;                // mean normal along the axis: low peak minus high peak
};

std::string fmt(double v, const char* f = "%.2f") {
    char buf[32];
    std::snprintf(buf, sizeof buf, f, v);
    return buf;
}

AxisScore score_axis(const PointCloud& cloud, int axis, std::size_t step) {
    AxisScore s;
    std::vector<float> v;
    v.reserve(cloud.size() / step + 1);
    for (std::size_t i = 0; i < cloud.size(); i += step) {
        float c = cloud.positions[i][axis];
        if (std::isfinite(c)) v.push_back(c);
    }
    if (v.size() < 10) return s;
    std::vector<float> sorted = v;
    auto at = [&](double f) {
        auto k = static_cast<std::size_t>(f * static_cast<double>(sorted.size() - 1));
        std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(k), sorted.end());
        return static_cast<double>(sorted[k]);
    };
    double lo = at(0.005), hi = at(0.995);
    double extent = hi - lo;
    if (!(extent > 0.3)) return s;
    double bin = std::max(kBin, extent / 5000.0);
    double start = lo - 0.1;
    auto nbins = static_cast<std::size_t>((extent + 0.2) / bin) + 1;
    std::vector<double> hist(nbins, 0.0);
    for (float c : v) {
        double b = (c - start) / bin;
        if (b >= 0 && b < static_cast<double>(nbins)) hist[static_cast<std::size_t>(b)] += 1;
    }
    const double n = static_cast<double>(v.size());
    auto window = [&](std::size_t i) {
        double sum = hist[i];
        if (i > 0) sum += hist[i - 1];
        if (i + 1 < nbins) sum += hist[i + 1];
        return sum;
    };
    // Mean count per bin 15-40 cm to the inner side of a peak.
    auto background = [&](std::size_t i, int dir) {
        auto near = static_cast<std::ptrdiff_t>(0.15 / bin);
        auto far = static_cast<std::ptrdiff_t>(0.40 / bin);
        double sum = 0;
        int count = 0;
        for (std::ptrdiff_t d = near; d <= far; ++d) {
            std::ptrdiff_t j = static_cast<std::ptrdiff_t>(i) + dir * d;
            if (j < 0 || j >= static_cast<std::ptrdiff_t>(nbins)) break;
            sum += hist[static_cast<std::size_t>(j)];
            ++count;
        }
        return count ? sum / count : 0.0;
    };
    auto region = static_cast<std::size_t>((0.1 + extent / 3.0) / bin);
    region = std::min(region, nbins - 1);
    auto best_in = [&](std::size_t from, std::size_t to, int dir, double& strength) {
        std::size_t best = from;
        strength = -1;
        for (std::size_t i = from; i <= to; ++i) {
            double st = window(i) - 3.0 * background(i, dir);
            if (st > strength) {
                strength = st;
                best = i;
            }
        }
        strength = std::max(0.0, strength) / n;
        return best;
    };
    std::size_t low = best_in(0, region, +1, s.low_peak);
    std::size_t high = best_in(nbins - 1 - region, nbins - 1, -1, s.high_peak);
    s.floor_at = start + (static_cast<double>(low) + 0.5) * bin;
    s.ceiling_at = start + (static_cast<double>(high) + 0.5) * bin;
    double lo_cut = s.floor_at - 2 * bin, hi_cut = s.ceiling_at + 2 * bin;
    double mid = 0.5 * (s.floor_at + s.ceiling_at);
    double inner_lo = s.floor_at + 0.15, inner_hi = s.ceiling_at - 0.15;
    double beyond = 0, below = 0, above = 0;
    for (float c : v) {
        if (c < lo_cut || c > hi_cut) beyond += 1;
        else if (c > inner_lo && c < mid) below += 1;
        else if (c >= mid && c < inner_hi) above += 1;
    }
    s.beyond = beyond / n;
    s.below_mid = below / n;
    s.above_mid = above / n;
    if (cloud.has_normals()) {
        double along = 0, low_sum = 0, high_sum = 0;
        double low_n = 0, high_n = 0, total = 0;
        for (std::size_t i = 0; i < cloud.size(); i += step) {
            const Vec3f& nrm = cloud.normals[i];
            float len = nrm.norm();
            if (!(len > 0.5f)) continue;
            total += 1;
            double comp = nrm[axis] / len;
            if (std::abs(comp) > 0.95) along += 1;
            double c = cloud.positions[i][axis];
            if (std::abs(c - s.floor_at) < 3 * bin) {
                low_sum += comp;
                low_n += 1;
            } else if (std::abs(c - s.ceiling_at) < 3 * bin) {
                high_sum += comp;
                high_n += 1;
            }
        }
        if (total > 0) s.normal_fraction = along / total;
        if (low_n > 0 && high_n > 0) s.normal_sign = 0.5 * (low_sum / low_n - high_sum / high_n);
        else if (low_n > 0) s.normal_sign = low_sum / low_n;
        else if (high_n > 0) s.normal_sign = -high_sum / high_n;
    }
    double ends = s.low_peak + s.high_peak + std::min(s.low_peak, s.high_peak);
    s.score = ends * (1.0 - std::min(0.9, 3.0 * s.beyond));
    if (cloud.has_normals()) s.score *= 0.25 + s.normal_fraction;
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
        throw UsageError("cloud", "", "", "unknown up axis '" + axis +
                                              "' (expected +x, -x, +y, -y, +z, -z or auto)");
    }
    return r;
}

UpGuess detect_up_axis(const PointCloud& cloud) {
    UpGuess g;
    if (cloud.size() < 10) {
        g.evidence = "too few points: assuming +z";
        return g;
    }
    std::size_t step = std::max<std::size_t>(1, cloud.size() / kMaxSamples);
    AxisScore scores[3];
    int best = 2;
    for (int a = 0; a < 3; ++a) {
        scores[a] = score_axis(cloud, a, step);
        if (scores[a].score > scores[best].score) best = a;
    }
    const AxisScore& s = scores[best];
    const char* names = "xyz";
    bool positive = true;
    std::string sign_why;
    if (std::abs(s.normal_sign) > 0.3) {
        positive = s.normal_sign > 0;
        sign_why = "normals at the end peaks face " + std::string(positive ? "+" : "-") + names[best];
    } else {
        double total = s.below_mid + s.above_mid;
        double lean = total > 0 ? (s.below_mid - s.above_mid) / total : 0.0;
        if (std::abs(lean) < 0.05) {
            sign_why = "points between the peaks are balanced: assuming the positive direction";
        } else {
            positive = lean > 0;
            sign_why = fmt(100 * std::max(s.below_mid, s.above_mid) / total, "%.0f") +
                       "% of the points between the peaks lie in the " +
                       (positive ? "lower" : "upper") + " half";
        }
    }
    g.axis = std::string(positive ? "+" : "-") + names[best];
    g.rotation = up_rotation(g.axis);
    double floor_at = positive ? s.floor_at : s.ceiling_at;
    double ceiling_at = positive ? s.ceiling_at : s.floor_at;
    g.evidence = std::string("floor/ceiling peaks along ") + names[best] + " at " +
                 fmt(floor_at) + " and " + fmt(ceiling_at) + " m holding " +
                 fmt(100 * (s.low_peak + s.high_peak), "%.1f") + "% of the points";
    g.evidence += " (scores x " + fmt(scores[0].score, "%.3f") + ", y " +
                  fmt(scores[1].score, "%.3f") + ", z " + fmt(scores[2].score, "%.3f") + "); ";
    g.evidence += sign_why;
    return g;
}

}  // namespace floorscan::cloud
