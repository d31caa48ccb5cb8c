#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "floorscan/sensor/analysis.h"

namespace floorscan::sensor {

// metrics.json (schema "floorscan.sensor/1"); NaN values become null.
nlohmann::json report_json(const SensorReport& report, const AnalysisOptions& options);

// The summary, the resolution and the room result as metrics.json holds them.
nlohmann::json summary_json(const Summary& summary);
nlohmann::json resolution_json(const ResolutionRun& run);

// Writes into out_dir: metrics.json, report.md, report.html (self-contained, plots inlined as SVG),
// accuracy.csv, noise.csv, bins.csv, and plots/*.svg + *.png: range vs distance, accuracy vs
// distance with and without noisy pixels, range bins per distance, fitted noise and bias curves,
// fill rate, and heat maps of mean depth, range and validity per distance.
void write_report(const SensorReport& report, const AnalysisOptions& options,
                  const std::string& out_dir);

}  // namespace floorscan::sensor
