#include "floorscan/cloud/units.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "floorscan/cloud/up_axis.h"
#include "floorscan/core/error.h"

namespace floorscan::cloud {

namespace {

struct Unit {
    const char* name;
    double scale;
    double prior;  // extra cost: imperial units are the exception in scan files
};
constexpr Unit kUnits[] = {
    {"m", 1.0, 0.0},     {"cm", 0.01, 0.05},  {"mm", 0.001, 0.05},
    {"ft", 0.3048, 0.6}, {"in", 0.0254, 0.6},
};

// How far (natural log) `value` lies outside [lo, hi]; 0 inside.
double outside(double value, double lo, double hi) {
    if (!(value > 0)) return 5.0;
    if (value < lo) return std::log(lo / value);
    if (value > hi) return std::log(value / hi);
    return 0.0;
}

// Cost of a floor-to-ceiling distance (m) in a reading: rooms are 2.1-4.5 m high; halls, gyms
// and churches reach 15 m, so taller costs half as much per log unit as lower.
double storey_cost(double storey_m) {
    return storey_m > 4.5 ? 0.5 * outside(storey_m, 2.1, 4.5) : outside(storey_m, 2.1, 4.5);
}

// A reading with at least this much doorway width (m) in its walls gains kDoorwayBonus.
constexpr double kDoorwayEvidence = 0.6, kDoorwayBonus = 0.7;
// At the right scale a floor and a ceiling a storey apart hold a good share of the surface; a
// reading whose pair holds less than kWeakPlanes of the other's gains kWeakPlanesCost (at a
// wrong scale the true floor and ceiling are too close or too far apart to be a pair, and the
// best pair left is two walls or clutter). Only where the other's pair holds kPlanesSeen of the
// surface: sparse feature clouds (SLAM points) have no planes at either scale.
constexpr double kWeakPlanes = 0.5, kWeakPlanesCost = 0.7, kPlanesSeen = 0.1;

std::string fmt(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3g", v);
    return buf;
}

}  // namespace

double unit_scale(const std::string& units) {
    for (const auto& u : kUnits) {
        if (units == u.name) return u.scale;
    }
    throw UsageError("cloud", "", "",
                     "unknown units '" + units + "' (expected m, cm, mm, in, ft or auto)");
}

Bounds3 robust_bounds(const PointCloud& cloud, double low_fraction, double high_fraction) {
    Bounds3 b;
    if (cloud.empty()) return b;
    constexpr std::size_t kMaxSamples = 200000;
    std::size_t step = std::max<std::size_t>(1, cloud.size() / kMaxSamples);
    std::vector<float> v;
    v.reserve(cloud.size() / step + 1);
    for (int axis = 0; axis < 3; ++axis) {
        v.clear();
        for (std::size_t i = 0; i < cloud.size(); i += step) {
            float c = cloud.positions[i][axis];
            if (std::isfinite(c)) v.push_back(c);
        }
        if (v.empty()) return Bounds3{};
        auto at = [&](double f) {
            auto k = static_cast<std::size_t>(std::clamp(f, 0.0, 1.0) *
                                              static_cast<double>(v.size() - 1));
            std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
            return static_cast<double>(v[k]);
        };
        b.min[axis] = at(low_fraction) + cloud.origin[axis];
        b.max[axis] = at(high_fraction) + cloud.origin[axis];
    }
    return b;
}

UnitsGuess detect_units(const PointCloud& cloud, double spacing) {
    Bounds3 rb = robust_bounds(cloud);
    if (!rb.valid()) {
        return {"m", 1.0, "no valid points: assuming metres"};
    }
    Vec3d e = rb.extent();
    double largest = e.maxCoeff();
    double smallest = e.minCoeff();
    double magnitude = std::max(rb.min.cwiseAbs().maxCoeff(), rb.max.cwiseAbs().maxCoeff());
    struct Candidate {
        const Unit* unit;
        double cost;
        double storey = -1;
        double doorways = 0;
        double planes = 0;  // share of the surface in the reading's floor and ceiling planes
    };
    std::vector<Candidate> candidates;
    for (const auto& u : kUnits) {
        // A room or building spans 2-100 m; its thinnest robust extent (usually the height) is
        // a storey, 2-4 m (more storeys cost less than a wrong unit); spacing 0.5 mm to 15 cm.
        double cost = 2.0 * outside(largest * u.scale, 2.0, 100.0) +
                      0.6 * outside(smallest * u.scale, 2.0, 4.0) + u.prior;
        if (spacing > 0) cost += outside(spacing * u.scale, 0.0005, 0.15);
        candidates.push_back({&u, cost});
    }
    auto by_cost = [](const Candidate& a, const Candidate& b) { return a.cost < b.cost; };
    std::sort(candidates.begin(), candidates.end(), by_cost);
    // Close calls (a 16 ft room is also a plausible 16 m hall) are settled by the distance
    // between the floor and ceiling peaks in each reading: a storey is 2.1-4.5 m.
    if (candidates[1].cost - candidates[0].cost < 1.0) {
        PointCloud sample;
        std::size_t step = std::max<std::size_t>(1, cloud.size() / 300000);
        for (std::size_t i = 0; i < cloud.size(); i += step)
            sample.positions.push_back(cloud.positions[i]);
        for (int c = 0; c < 2; ++c) {
            PointCloud scaled = sample;
            auto k = static_cast<float>(candidates[c].unit->scale);
            for (auto& p : scaled.positions) p *= k;
            UpGuess up = detect_up_axis(scaled);
            if (up.storey_height > 0) {
                candidates[c].storey = up.storey_height;
                candidates[c].cost += storey_cost(candidates[c].storey);
            } else {
                candidates[c].cost += 1.0;
            }
            // Doorways are the one metric feature nearly every building scan has.
            candidates[c].doorways = up.doorways_m;
            if (up.doorways_m >= kDoorwayEvidence) candidates[c].cost -= kDoorwayBonus;
            candidates[c].planes = up.peak_fraction;
        }
        for (int c = 0; c < 2; ++c) {
            const double other = candidates[1 - c].planes;
            if (other >= kPlanesSeen && candidates[c].planes < kWeakPlanes * other)
                candidates[c].cost += kWeakPlanesCost;
        }
        std::sort(candidates.begin(), candidates.begin() + 2, by_cost);
    }
    const Candidate& best = candidates[0];
    const Unit* u = best.unit;
    UnitsGuess g;
    g.units = u->name;
    g.scale_to_m = u->scale;
    g.evidence =
        "robust extent " + fmt(e.x()) + " x " + fmt(e.y()) + " x " + fmt(e.z()) + " file units";
    if (spacing > 0) g.evidence += ", spacing " + fmt(spacing);
    if (magnitude >= 250 && magnitude <= 1e4) g.evidence += ", values up to " + fmt(magnitude);
    g.evidence += std::string("; as ") + u->name + ": " + fmt(largest * u->scale) + " m across, " +
                  fmt(smallest * u->scale) + " m thinnest";
    if (spacing > 0) g.evidence += ", spacing " + fmt(spacing * u->scale) + " m";
    if (best.storey > 0) g.evidence += ", floor to ceiling " + fmt(best.storey) + " m";
    if (best.doorways > 0) g.evidence += ", doorways " + fmt(best.doorways) + " m wide";
    if (best.cost > 1.0) {
        g.evidence += " (poor fit for every unit)";
    } else if (candidates[1].cost - best.cost < 0.3) {
        g.evidence += std::string(" (close call against ") + candidates[1].unit->name + ")";
    }
    return g;
}

}  // namespace floorscan::cloud

namespace floorscan::cloud {

std::string units_hint(const PointCloud& cloud_in_m, const std::string& units) {
    const Bounds3 b = robust_bounds(cloud_in_m);
    if (!b.valid()) return "";
    const Vec3d e = b.extent();
    std::string hint = "; the scan spans " + fmt(e.x()) + " x " + fmt(e.y()) + " x " + fmt(e.z()) +
                       " m read as " + units;
    const UnitsGuess guess = detect_units(cloud_in_m, 0.0);
    if (guess.scale_to_m != 1.0) {
        hint += ", a building if its numbers were " + std::string(guess.units) +
                " of that: check --units (auto detects them)";
    }
    return hint;
}

}  // namespace floorscan::cloud
