#include "floorscan/model/drawing_frame.h"

#include <array>
#include <cmath>
#include <vector>

#include "floorscan/core/error.h"

namespace floorscan::model {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kBins = 90;  // 1° bins over the folded 90° range

// Angle of `d` folded into [0°, 90°).
double folded_deg(const Vec2& d) {
    double a = std::atan2(d.y(), d.x()) * 180 / kPi;
    a = std::fmod(a, 90.0);
    return a < 0 ? a + 90 : a;
}

struct Vote {
    double angle_deg;  // folded
    double weight;     // m
};

std::vector<Vote> votes_of(const Level& level) {
    std::vector<Vote> votes;
    for (const auto& w : level.walls) {
        Vec2 d = w.end - w.start;
        double length = d.norm();
        if (std::isfinite(length) && length > 1e-6) votes.push_back({folded_deg(d), length});
    }
    if (!votes.empty()) return votes;
    for (const auto& room : level.rooms) {
        for (std::size_t i = 0, n = room.polygon.size(); i < n; ++i) {
            Vec2 d = room.polygon[(i + 1) % n] - room.polygon[i];
            double length = d.norm();
            if (std::isfinite(length) && length > 1e-6) votes.push_back({folded_deg(d), length});
        }
    }
    return votes;
}

}  // namespace

double dominant_wall_direction_deg(const Level& level) {
    std::vector<Vote> votes = votes_of(level);
    if (votes.empty()) return 0;
    // A circular histogram smoothed over ±2° finds the peak; the weighted circular mean of the
    // votes within 4° of it refines it (on the 4θ circle, where 0° and 90° are one direction).
    std::array<double, kBins> histogram{};
    for (const auto& v : votes) {
        int bin = static_cast<int>(v.angle_deg) % kBins;
        for (int k = -2; k <= 2; ++k) histogram[(bin + k + kBins) % kBins] += v.weight;
    }
    int peak = 0;
    for (int b = 1; b < kBins; ++b) {
        if (histogram[b] > histogram[peak]) peak = b;
    }
    double centre = peak + 0.5, c = 0, s = 0;
    for (const auto& v : votes) {
        double diff = std::remainder(v.angle_deg - centre, 90.0);
        if (std::abs(diff) > 4) continue;
        double phi = v.angle_deg * 4 * kPi / 180;
        c += v.weight * std::cos(phi);
        s += v.weight * std::sin(phi);
    }
    double angle = std::atan2(s, c) * 180 / kPi / 4;  // (-45°, 45°]
    if (angle <= -45) angle += 90;
    return angle;
}

bool valid_orientation(const std::string& orientation) {
    return orientation == "building" || orientation == "scan";
}

double building_rotation_deg(const Level& level) {
    double rotation = -dominant_wall_direction_deg(level);
    return std::abs(rotation) < 0.01 ? 0.0 : rotation;
}

void set_drawing_rotations(FloorPlan& plan, const std::string& orientation) {
    if (!valid_orientation(orientation)) {
        throw UsageError(
            "model", "", "",
            "orientation must be \"building\" or \"scan\", not \"" + orientation + "\"");
    }
    for (auto& level : plan.levels) {
        level.drawing_rotation_deg = orientation == "scan" ? 0.0 : building_rotation_deg(level);
    }
}

Vec2 rotate_deg(const Vec2& p, double degrees) {
    if (degrees == 0) return p;
    double a = degrees * kPi / 180, c = std::cos(a), s = std::sin(a);
    return {c * p.x() - s * p.y(), s * p.x() + c * p.y()};
}

Level level_in_drawing_frame(const Level& level) {
    Level out = level;
    const double r = level.drawing_rotation_deg;
    out.drawing_rotation_deg = 0;
    if (r == 0) return out;
    for (auto& room : out.rooms) {
        for (auto& p : room.polygon) p = rotate_deg(p, r);
    }
    for (auto& wall : out.walls) {
        wall.start = rotate_deg(wall.start, r);
        wall.end = rotate_deg(wall.end, r);
    }
    for (auto& opening : out.openings) opening.center = rotate_deg(opening.center, r);
    return out;
}

}  // namespace floorscan::model
