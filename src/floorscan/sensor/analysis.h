#pragma once

#include <optional>
#include <string>
#include <vector>

#include "floorscan/depth/series.h"
#include "floorscan/sensor/metrics.h"
#include "floorscan/sensor/resolution.h"
#include "floorscan/sensor/room.h"
#include "floorscan/sensor/verdict.h"

namespace floorscan::sensor {

// The distance-resolution test of one sensor: its scene recording and the measured offsets.
struct ResolutionRun {
    std::string scene, regions_file, sensor;
    double distance_mm = 0;  // the scene's wall distance (tape)
    int frames = 0;
    ResolutionResult result;
};

// Everything measured for one sensor across its distances.
struct SensorReport {
    std::string sensor;
    Method method = Method::kDefault;
    std::vector<DistanceMetrics> distances;  // sorted by distance
    depth::Intrinsics intrinsics;
    std::string intrinsics_source;  // "bag", "manifest", or "default (...)"
    // sigma_mm = a + b z + c z^2 and bias_mm = a + b z + c z^2, z in metres, fitted to
    // random_error_mm (flying pixels left out) and systematic_error_mm per distance.
    Polynomial noise_model, bias_model;
    double usable_min_mm = 0, usable_range_mm = 0;  // 0 when no distance passes
    std::vector<std::string> warnings;
    double seconds = 0;  // analysis time (reading included)
    std::optional<ResolutionRun> resolution;
    std::optional<RoomResult> room;
    Thresholds thresholds;
    Summary summary;  // verdicts per distance and the sensor's tests (update_summary)
};

// Default intrinsics when the input carries none: the sim noise model of that name when there is
// one (its focal length, scaled to the image width), else a Kinect-v1-like 58 degree horizontal
// field of view; principal point at the centre. The RealSense D435 and Kinect v1 models also get
// their stereo baselines (50 mm, 75 mm).
depth::Intrinsics default_intrinsics(const std::string& sensor, int width, int height,
                                     std::string* source);

// Analyses every series of INPUT (see depth::discover_series), one report per sensor. A series
// of fewer than 2 frames is an InputError naming its first file; fewer than 60 frames (the
// dissertation's protocol), frames without a valid pixel and depths far from the stated distance
// (wrong units) are warned about.
std::vector<SensorReport> analyze_input(const std::string& input,
                                        const depth::InputOptions& input_options,
                                        const AnalysisOptions& options,
                                        const Thresholds& thresholds = {}, bool keep_images = true);

// Fits the models and computes the summary over the distances of `report` (analyze_input calls
// it; call update_summary after attaching a resolution or room result).
void summarize(SensorReport& report, const AnalysisOptions& options);
void update_summary(SensorReport& report);

// The values the verdicts use, by the report's method.
SensorFacts facts_of(const SensorReport& report);

// The resolution scene: frames of one sensor at one distance and the labelled regions
// (read_resolution_spec). The wall distance comes from the file names or the regions file.
ResolutionRun analyze_resolution(const std::string& scene, const std::string& regions_file,
                                 depth::InputOptions input_options);

}  // namespace floorscan::sensor
