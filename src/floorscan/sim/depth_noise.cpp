#include "floorscan/sim/depth_noise.h"

#include <cmath>
#include <limits>

#include "floorscan/core/error.h"

namespace floorscan::sim {

namespace {
// Kinect v1 inverse-depth step: dz = k z^2 per disparity unit, so 1/z moves in steps of k.
constexpr double kKinectV1InverseStep = 2.85e-3;
constexpr double kD435SubpixelPx = 0.08;
constexpr double kD435FocalPx = 424.0;
constexpr double kD435BaselineM = 0.050;

// Working range, share of missing returns, frame rate and depth image of each sensor (the noise
// formulas are in NoiseModel::sigma_m); fields in NoiseModel's order.
const NoiseModel kModels[] = {
    // kind, name, min m, max m, dropout, frames/s, width px, height px, focal px
    {SensorKind::kIdeal, "ideal", 0.0, 1e9, 0.0, 30.0, 640, 480, 580.0},
    {SensorKind::kKinectV1, "kinect_v1", 0.5, 4.5, 0.01, 30.0, 640, 480, 580.0},
    {SensorKind::kKinectV2, "kinect_v2", 0.5, 4.5, 0.005, 30.0, 512, 424, 365.0},
    {SensorKind::kRealsenseD435, "realsense_d435", 0.2, 6.0, 0.02, 30.0, 848, 480, kD435FocalPx},
    {SensorKind::kTls, "tls", 0.5, 60.0, 0.0, 1.0, 640, 480, 580.0},
    {SensorKind::kPhoneLidar, "phone_lidar", 0.25, 5.0, 0.0, 60.0, 256, 192, 212.0}};
}  // namespace

double NoiseModel::sigma_m(double z) const {
    switch (kind) {
        case SensorKind::kIdeal:
            return 0.0;
        case SensorKind::kKinectV1:
            return 0.0012 + 0.0019 * (z - 0.4) * (z - 0.4);
        case SensorKind::kKinectV2:
            return std::max(0.0005, (1.5 - 0.5 * z + 0.3 * z * z) * 1e-3);
        case SensorKind::kRealsenseD435:
            return z * z * kD435SubpixelPx / (kD435FocalPx * kD435BaselineM);
        case SensorKind::kTls:
            return 0.002;
        case SensorKind::kPhoneLidar:
            return 0.010;
    }
    return 0.0;
}

double NoiseModel::quantization_step_m(double z) const {
    switch (kind) {
        case SensorKind::kKinectV1:
            return kKinectV1InverseStep * z * z;
        case SensorKind::kKinectV2:
        case SensorKind::kRealsenseD435:
            return 0.001;  // 1 mm depth units
        default:
            return 0.0;
    }
}

double NoiseModel::quantize(double z) const {
    if (!(z > 0)) return z;
    switch (kind) {
        case SensorKind::kKinectV1: {
            double steps = std::round((1.0 / z) / kKinectV1InverseStep);
            return steps > 0 ? 1.0 / (steps * kKinectV1InverseStep) : z;
        }
        case SensorKind::kKinectV2:
        case SensorKind::kRealsenseD435:
            return std::round(z * 1000.0) / 1000.0;
        default:
            return z;
    }
}

double NoiseModel::sample(double z, std::mt19937_64& rng) const {
    constexpr double kNone = std::numeric_limits<double>::quiet_NaN();
    if (z < min_range_m || z > max_range_m) return kNone;
    if (dropout > 0 && std::uniform_real_distribution<double>(0.0, 1.0)(rng) < dropout)
        return kNone;
    // The published sigmas were measured on quantised depths, so the continuous part is reduced by
    // the quantisation variance (step^2 / 12, Sheppard's correction) to keep the output's sigma.
    double s = sigma_m(z);
    double q = quantization_step_m(z);
    s = std::sqrt(std::max(0.0, s * s - q * q / 12.0));
    double noisy = s > 0 ? z + std::normal_distribution<double>(0.0, s)(rng) : z;
    return quantize(noisy);
}

const NoiseModel& noise_model(SensorKind kind) {
    for (const auto& m : kModels) {
        if (m.kind == kind) return m;
    }
    return kModels[0];
}

const NoiseModel& noise_model(const std::string& name) {
    for (const auto& m : kModels) {
        if (m.name == name) return m;
    }
    std::string known;
    for (const auto& n : noise_model_names()) known += (known.empty() ? "" : ", ") + n;
    throw UsageError("sim", "", "", "unknown sensor model \"" + name + "\" (known: " + known + ")");
}

std::vector<std::string> noise_model_names() {
    std::vector<std::string> names;
    for (const auto& m : kModels) names.push_back(m.name);
    return names;
}

}  // namespace floorscan::sim
