#pragma once

#include <random>
#include <string>
#include <vector>

namespace floorscan::sim {

// Depth-sensor error models with published coefficients, shared by `floorscan simulate` (scans)
// and `floorscan sensor simulate` (wall recordings). Ranges z in metres along the optical axis.
enum class SensorKind { kIdeal, kKinectV1, kKinectV2, kRealsenseD435, kTls, kPhoneLidar };

struct NoiseModel {
    SensorKind kind = SensorKind::kIdeal;
    std::string name;
    double min_range_m = 0.0;
    double max_range_m = 1e9;
    double dropout = 0.0;  // share of returns randomly missing (0 = invalid pixel)
    // Real-time sensors of this kind see at these rates (used for frame timing), frames per second.
    double frame_rate_hz = 30.0;
    // Field of view and resolution of the simulated depth image.
    int width_px = 640;
    int height_px = 480;
    double focal_px = 580.0;

    // Axial (along-ray) standard deviation at range z, metres.
    double sigma_m(double z) const;
    // Distance between neighbouring representable depths at range z, metres (0 = continuous).
    double quantization_step_m(double z) const;
    double quantize(double z) const;
    // A measured range for true range z: noise, then quantisation; NaN when the sensor returns
    // nothing (out of range or dropout). The output's standard deviation is sigma_m(z) including
    // the quantisation (the published figures were measured on quantised depths).
    double sample(double z, std::mt19937_64& rng) const;
};

// Kinect v1: sigma = 0.0012 + 0.0019 (z - 0.4)^2 m (Nguyen, Izadi & Lovell 2012); disparity
// quantisation, step 2.85e-3 z^2 m (Khoshelham & Elberink 2012); 0.5 to 4.5 m.
// RealSense D435: RMS = z^2 sigma_sub / (f B) with sigma_sub = 0.08 px, f = 424 px (848 px wide),
// B = 50 mm (Intel, "Tuning depth cameras for best performance", Grunnet-Jepsen et al.).
// Kinect v2: sigma = 1.5 - 0.5 z + 0.3 z^2 mm, time of flight, 0.5 to 4.5 m, flying pixels at
// depth edges (handled by the scan simulator, which knows the edges).
// tls: 2 mm, 0.5 to 60 m. phone_lidar: 1 cm, up to 5 m. ideal: exact.
const NoiseModel& noise_model(SensorKind kind);
// Throws UsageError naming the known models when `name` is not one of them.
const NoiseModel& noise_model(const std::string& name);
std::vector<std::string> noise_model_names();

}  // namespace floorscan::sim
