#pragma once

// The parts of a sensor report (an internal header of report*.cpp): plots, tables, CSV files.

#include <string>
#include <vector>

#include "floorscan/sensor/analysis.h"
#include "floorscan/sensor/report_doc.h"

namespace floorscan::sensor {

struct Figure {
    std::string caption, svg, name;  // name: plots/<name>.png and .svg
};

// Writes plots/*.svg and *.png; returns the figures the page shows.
std::vector<Figure> write_plots(const SensorReport& r, const AnalysisOptions& o,
                                const std::string& plots_dir);

// Writes accuracy.csv, noise.csv, bins.csv.
void write_csv_tables(const SensorReport& r, const std::string& out_dir);

// The report's sections, in the order report.md and report.html show them.
void add_summary_section(doc::Document& d, const SensorReport& r);
void add_default_tables(doc::Document& d, const SensorReport& r, const AnalysisOptions& o);
void add_dissertation_tables(doc::Document& d, const SensorReport& r, const AnalysisOptions& o);
void add_definitions(doc::Document& d, const SensorReport& r, const AnalysisOptions& o);
// Distance resolution and room modelling: one table each, or (split, the dissertation's layout)
// Tables 5.7-5.9 and the two room tables.
void add_resolution_tables(doc::Document& d, const ResolutionRun& run, bool split);
void add_room_tables(doc::Document& d, const RoomResult& room, bool split);

}  // namespace floorscan::sensor
