#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "floorscan/sensor/verdict.h"

namespace floorscan::sensor {

// One sensor's line of the comparison: its summary against the thresholds (the dissertation's
// Table 5.12, extended with the Intel DQT tests, the usable range and the noise model).
struct CompareRow {
    std::string sensor, source;
    Method method = Method::kDefault;
    int distances = 0;
    double min_distance_mm = 0, max_distance_mm = 0;
    double sigma_at_1m_mm = 0, sigma_at_3m_mm = 0;  // robust noise model
    double sigma_ci_1m_mm = 0, sigma_ci_3m_mm = 0;  // 95 % CI half-widths (NaN: no CI)
    Summary summary;
    int rank = 0;
};

// The verdict inputs stored in a metrics.json (schema floorscan.sensor/1); FormatError naming
// `source` when they are missing.
SensorFacts facts_from_metrics(const nlohmann::json& metrics, const std::string& source);

CompareRow summarize_metrics(const nlohmann::json& metrics, const std::string& source,
                             const Thresholds& thresholds);

// Reads metrics.json files and ranks them: sensors passing every measured test first, then by the
// total miss (the sum over failed tests of |value - limit| / limit), then fewer failed tests,
// the longer usable range and the smaller sigma at 3 m.
std::vector<CompareRow> compare_sensors(const std::vector<std::string>& metrics_files,
                                        const Thresholds& thresholds);

std::string compare_markdown(const std::vector<CompareRow>& rows, const Thresholds& t);
nlohmann::json compare_json(const std::vector<CompareRow>& rows, const Thresholds& t);
// The thresholds as metrics.json and compare.json store them.
nlohmann::json thresholds_json(const Thresholds& t);

}  // namespace floorscan::sensor
