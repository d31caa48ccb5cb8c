#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace floorscan::sensor {

struct CompareThresholds {
    double max_accuracy_pct = 5.0;      // worst |offset without noisy pixels| over the distances
    double max_noisy_pct = 20.0;        // mean share of noisy pixels over the distances
    double min_usable_range_mm = 3000;  // from metrics.json usable_range_mm
    void validate() const;
};

// One sensor's line of the summary table (the dissertation's Table 5.12, extended).
struct CompareRow {
    std::string sensor, source;
    int distances = 0;
    double min_distance_mm = 0, max_distance_mm = 0;
    double mean_zero_pct = 0, mean_noisy_pct = 0, mean_range_mm = 0, mean_range_clean_mm = 0;
    double worst_offset_pct = 0, worst_offset_distance_mm = 0;
    double mean_abs_offset_clean_pct = 0;
    double mean_fill_pct = 0, mean_plane_rms_pct = 0;
    double sigma_at_1m_mm = 0, sigma_at_3m_mm = 0;  // from the fitted noise model
    double usable_range_mm = 0;
    bool pass = false;
    std::vector<std::string> reasons;  // why it failed, or what it met
    int rank = 0;
};

// Reads metrics.json files (schema floorscan.sensor/1), scores them and ranks them: passing
// sensors first, then fewer failed criteria, longer usable range, smaller mean offset.
std::vector<CompareRow> compare_sensors(const std::vector<std::string>& metrics_files,
                                        const CompareThresholds& thresholds);
CompareRow summarize_metrics(const nlohmann::json& metrics, const std::string& source,
                             const CompareThresholds& thresholds);

std::string compare_markdown(const std::vector<CompareRow>& rows, const CompareThresholds& t);
nlohmann::json compare_json(const std::vector<CompareRow>& rows, const CompareThresholds& t);

}  // namespace floorscan::sensor
