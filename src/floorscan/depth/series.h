#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "floorscan/depth/depth_frame.h"
#include "floorscan/depth/readers.h"

namespace floorscan::depth {

// The frames recorded at one tape-measured distance by one sensor.
struct SeriesSpec {
    double distance_mm = 0;
    std::string sensor;
    std::vector<std::string> files;  // frame files, or one .bag holding all frames
    // Per file: millimetres per stored unit from the manifest's depth_scale (1 = as read).
    std::vector<double> file_scales;
    std::optional<Intrinsics> intrinsics;  // from the manifest or the bag
};

struct InputOptions {
    ReadOptions read;
    // A manifest (JSON or CSV) naming file, distance_mm, sensor and optional fx, fy, cx, cy,
    // baseline_mm, depth_scale. Empty: look for manifest.json / manifest.csv in the folder, else
    // group by file name.
    std::string manifest;
    double distance_mm = 0;      // for a single file or bag without a distance in its name
    std::string sensor;          // overrides the sensor name taken from file names or the manifest
    std::size_t max_frames = 0;  // per series, 0 = all
    void validate() const;
};

// The distance in mm from a file name as the dissertation named its recordings: the second
// '_'-separated token of the stem ("kinect_1500_07.csv" -> 1500). nullopt when it is not a number.
std::optional<double> distance_from_name(const std::string& path);

// Groups INPUT (a folder, a manifest, one frame file or one .bag) into series sorted by sensor and
// distance. Throws InputError/UsageError naming the file when a distance cannot be found.
std::vector<SeriesSpec> discover_series(const std::string& input, const InputOptions& options);

// Reads the frames of one series in order and hands each to `consume`; a bag fills in the
// intrinsics of `spec` when it carries them. Every frame must have the size of the first one and
// at least one valid pixel: otherwise InputError naming the file.
void for_each_frame(SeriesSpec& spec, const InputOptions& options,
                    const std::function<void(const DepthFrame&)>& consume);

}  // namespace floorscan::depth
