#pragma once

#include <string>

#include "floorscan/core/point_cloud.h"

namespace floorscan::cloud {

// Metres per unit for "m", "cm", "mm", "in", "ft"; throws UsageError for anything else.
double unit_scale(const std::string& units);

struct UnitsGuess {
    std::string units;      // "m", "cm", "mm", "in" or "ft"
    double scale_to_m = 1;  // metres per file unit
    std::string evidence;   // the measurements behind the choice
};

// Guesses the length unit of an indoor scan from its robust extent (1st to 99th percentile per
// axis: a room or building is 2-100 m across, a storey 2-4 m high) and its point spacing (a few
// mm to a few cm). `spacing` is in the file's units; <= 0 when unknown. Each candidate unit is
// scored by how far (in log terms) the extent and spacing fall outside those ranges; imperial
// units need a clearly better fit than metric ones to win, since they are rare in scan files.
UnitsGuess detect_units(const PointCloud& cloud, double spacing);

// For a scan that left (almost) no points: "; the scan spans X x Y x Z m read as <units>", and
// when that is no building, the unit that would make it one (a mm scan read as m spans
// kilometres, and voxels of 1.5 cm leave isolated points that outlier removal drops).
std::string units_hint(const PointCloud& cloud_in_m, const std::string& units);

// The 1st and 99th percentile of each coordinate (origin included), from up to 200k points.
Bounds3 robust_bounds(const PointCloud& cloud, double low_fraction = 0.01,
                      double high_fraction = 0.99);

}  // namespace floorscan::cloud
