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

NoiseModel make(SensorKind kind) {
    NoiseModel m;
    m.kind = kind;
    switch (kind) {
        case SensorKind::kIdeal:
            m.name = "ideal";
            break;
        case SensorKind::kKinectV1:
            m.name = "kinect_v1";
            m.min_range_m = 0.5;
            m.max_range_m = 4.5;
            m.dropout = 0.01;
            m.focal_px = 580.0;
            break;
        case SensorKind::kKinectV2:
            m.name = "kinect_v2";
            m.min_range_m = 0.5;
            m.max_range_m = 4.5;
            m.dropout = 0.005;
            m.width_px = 512;
            m.height_px = 424;
            m.focal_px = 365.0;
            break;
        case SensorKind::kRealsenseD435:
            m.name = "realsense_d435";
            m.min_range_m = 0.2;
            m.max_range_m = 6.0;
            m.dropout = 0.02;
            m.width_px = 848;
            m.focal_px = kD435FocalPx;
            break;
        case SensorKind::kTls:
            m.name = "tls";
            m.min_range_m = 0.5;
            m.max_range_m = 60.0;
            m.frame_rate_hz = 1.0;
            break;
        case SensorKind::kPhoneLidar:
            m.name = "phone_lidar";
            m.min_range_m = 0.25;
            m.max_range_m = 5.0;
            m.width_px = 256;
            m.height_px = 192;
            m.focal_px = 212.0;
            m.frame_rate_hz = 60.0;
            break;
    }
    return m;
}

const NoiseModel kModels[] = {make(SensorKind::kIdeal),    make(SensorKind::kKinectV1),
                              make(SensorKind::kKinectV2), make(SensorKind::kRealsenseD435),
                              make(SensorKind::kTls),      make(SensorKind::kPhoneLidar)};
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
