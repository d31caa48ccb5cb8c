#pragma once

#include <string>
#include <vector>

#include "floorscan/depth/series.h"
#include "floorscan/sensor/metrics.h"

namespace floorscan::sensor {

// Everything measured for one sensor across its distances.
struct SensorReport {
    std::string sensor;
    std::vector<DistanceMetrics> distances;  // sorted by distance
    depth::Intrinsics intrinsics;
    std::string intrinsics_source;  // "bag", "manifest", or "default (...)"
    // sigma_mm = a + b z + c z^2 and bias_mm = a + b z + c z^2, z in metres, fitted to
    // random_error_mm and systematic_error_mm per distance.
    Polynomial noise_model, bias_model;
    double usable_min_mm = 0, usable_range_mm = 0;  // 0 when no distance passes
    std::vector<std::string> warnings;
    double seconds = 0;  // analysis time (reading included)
};

// Default intrinsics when the input carries none: the sim noise model of that name when there is
// one (its focal length, scaled to the image width), else a Kinect-v1-like 58 degree horizontal
// field of view; principal point at the centre. The RealSense D435 and Kinect v1 models also get
// their stereo baselines (50 mm, 75 mm).
depth::Intrinsics default_intrinsics(const std::string& sensor, int width, int height,
                                     std::string* source);

// Analyses every series of INPUT (see depth::discover_series), one report per sensor.
std::vector<SensorReport> analyze_input(const std::string& input,
                                        const depth::InputOptions& input_options,
                                        const AnalysisOptions& options, bool keep_images = true);

// Fits the models and the usable range over the distances of `report` (called by analyze_input).
void summarize(SensorReport& report, const AnalysisOptions& options);

}  // namespace floorscan::sensor
