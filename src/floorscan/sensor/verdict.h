#pragma once

#include <optional>
#include <string>
#include <vector>

#include "floorscan/sensor/metrics.h"

namespace floorscan::sensor {

// The thresholds a sensor fit for room modelling meets; docs/sensor-metrics.md gives the sources.
struct Thresholds {
    double max_noisy_pct = 20.0;      // noise: share of pixels whose range exceeds noisy_range_mm
    double max_accuracy_pct = 2.0;    // |Z accuracy| (dissertation method: |offset|), % of GT
    double min_fill_pct = 80.0;       // ROI fill rate
    double max_plane_rms_pct = 2.0;   // plane-fit RMS, % of GT
    double min_range_mm = 3000.0;     // the usable range needed; also the summary's working range
    double max_resolution_mm = 5.0;   // distance resolution: mean |offset error| of the objects
    double max_room_error_pct = 1.0;  // room modelling: largest |dimension error|, % of tape
    void validate() const;
};

// One test against one threshold. `measured` is false when the input has nothing to test (NA).
struct TestResult {
    std::string key;   // noise, accuracy, fill, plane_rms, usable_range, resolution, room
    std::string name;  // as the tables head it
    double value = 0, limit = 0;
    bool upper = true;  // value must stay <= limit (else >= limit)
    std::string unit;   // "%", "mm"
    bool measured = false, pass = false;
    double miss = 0;     // how far it misses: |value - limit| / limit when failing, else 0
    std::string detail;  // where (the worst distance) or why
};

// The per-distance values the verdicts need, from a SensorReport or back from metrics.json.
struct DistanceFacts {
    double distance_mm = 0;
    double noisy_pct = 0, accuracy_pct = 0, fill_pct = 0, plane_rms_pct = 0;
};
struct ResolutionFacts {
    double distance_mm = 0;  // the scene's wall distance
    double mean_abs_error_mm = 0, mean_abs_error_pct = 0;
    int regions = 0, missing = 0;  // missing: regions without a valid pixel
};
struct RoomFacts {
    std::string room;
    double max_abs_error_pct = 0, max_abs_error_m = 0;
};
struct SensorFacts {
    std::string sensor;
    Method method = Method::kDefault;
    std::vector<DistanceFacts> distances;  // sorted by distance
    Polynomial noise_model;                // random error (mm) against z (m)
    std::optional<ResolutionFacts> resolution;
    std::optional<RoomFacts> room;
};

struct DistanceVerdict {
    double distance_mm = 0;
    std::vector<TestResult> tests;  // noise, accuracy, fill, plane_rms
    bool pass = false;
};

// One sensor's summary across all tests (the dissertation's Table 5.12 for one sensor).
struct Summary {
    std::vector<DistanceVerdict> distances;
    std::vector<TestResult> tests;  // noise, accuracy, fill, plane_rms, usable_range, resolution,
                                    // room
    double usable_min_mm = 0, usable_max_mm = 0;  // 0 when no distance passes
    bool pass = false;  // every measured test passes (and at least the wall tests were measured)
    int failed = 0, not_measured = 0;
    double total_miss = 0;    // sum of the misses: the ranking key
    std::string explanation;  // one line: what fails and by how much, or "meets every threshold"
};

DistanceVerdict judge_distance(const DistanceFacts& d, const Thresholds& t);

// Per-distance verdicts; the usable range = the longest run of consecutive distances passing all
// four wall tests (ties go to the nearer run); the sensor tests over the working range (distances
// up to min_range_mm: the worst value of each wall test), the usable range, resolution and room.
Summary summarize_sensor(const SensorFacts& facts, const Thresholds& t);

}  // namespace floorscan::sensor
