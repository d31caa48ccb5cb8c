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
    // baseline_mm, depth_scale. Empty: look for manifest.json / manifest.csv in the folder, then
    // distances.csv, else take the distance from each file name (distance_rule()).
    std::string manifest;
    double distance_mm = 0;      // for a single file or bag without a distance in its name
    std::string sensor;          // overrides the sensor name taken from file names or the manifest
    std::size_t max_frames = 0;  // per series, 0 = all
    void validate() const;
};

// How a file name gives its distance, with examples (for --help and error messages).
const char* distance_rule();

// The distance in mm from a file name as the dissertation named its recordings,
// <sensor>_<distance mm>[_<frame>].<ext>: the first '_'-separated token of the stem is the sensor
// (it starts with a letter), the second the distance, digits with at least two of them and no
// leading zero, optionally a fraction and "mm" ("kinect_1500_07.csv" -> 1500). nullopt otherwise
// ("depth_005.csv": a frame number, not a distance).
std::optional<double> distance_from_name(const std::string& path);

// Groups INPUT (a folder, a manifest, one frame file or one .bag) into series sorted by sensor and
// distance. A folder may hold distances.csv (columns file, distance_mm and optionally sensor;
// `file` may be a pattern with * and ?): each frame file takes the distance of the first row it
// matches. Throws InputError naming the file (and the line of a manifest) when a distance cannot
// be found.
std::vector<SeriesSpec> discover_series(const std::string& input, const InputOptions& options);

// Reads the frames of one series in order and hands each to `consume`, its values snapped to
// their depth unit (snap_to_depth_unit); a bag fills in the intrinsics of `spec` when it carries
// them. Frames without a valid pixel are handed on (they count as 0 % fill). Every frame must
// have the size of the first one: otherwise InputError naming the file.
void for_each_frame(SeriesSpec& spec, const InputOptions& options,
                    const std::function<void(const DepthFrame&)>& consume);

}  // namespace floorscan::depth
