#pragma once

#include <optional>
#include <string>
#include <vector>

#include "floorscan/depth/depth_frame.h"

namespace floorscan::sensor {

// A labelled image region (a point is a region of one pixel) standing out from the wall by a
// tape-measured offset (mm, towards the sensor).
struct Region {
    std::string label;
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // pixel bounds, x1/y1 exclusive
    double offset_mm = 0;
};

struct ResolutionSpec {
    std::string source;  // the regions file, for error messages
    double wall_distance_mm = 0;
    std::optional<Region> wall;  // where the bare wall is seen; else the tape distance is used
    std::vector<Region> regions;
};

// Reads {"wall_distance_mm", "wall": {x0,y0,x1,y1}, "regions": [{"label", x0, y0, x1, y1 | x, y,
// "offset_mm"}]}; throws FormatError naming the file and the entry.
ResolutionSpec read_resolution_spec(const std::string& path);

struct RegionResult {
    std::string label;
    double true_offset_mm = 0, measured_offset_mm = 0, error_mm = 0;
    double true_distance_mm = 0;  // of the object from the sensor: wall distance - offset
    double error_pct = 0;         // error_mm / true_distance_mm x 100
    double valid_pct = 0;         // of the region's pixels with a temporal mean
    bool seen() const { return valid_pct > 0; }  // else the offsets are NaN ("NA")
};

struct ResolutionResult {
    double wall_depth_mm = 0;  // reference: median of the wall region, else the tape distance
    bool wall_from_region = false;
    std::vector<RegionResult> regions;
    double mean_abs_error_mm = 0, mean_error_mm = 0;  // over the regions seen
    double mean_abs_error_pct = 0;                    // |error| as % of the object's distance
    int missing = 0;                                  // regions without a valid pixel
};

// Measured offset of a region = wall reference depth - median of its per-pixel temporal means
// (the dissertation's Tables 5.7-5.9, with medians so that edge pixels do not pull the figure).
ResolutionResult measure_resolution(const std::vector<float>& mean_image, int width, int height,
                                    const ResolutionSpec& spec);

}  // namespace floorscan::sensor
