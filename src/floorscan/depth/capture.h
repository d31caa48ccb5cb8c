#pragma once

#include <string>
#include <vector>

namespace floorscan::depth {

struct CaptureOptions {
    int frames = 60;                // the dissertation's 60 frames per distance
    double rate_hz = 4.0;           // frames kept per second (4 per second for 15 s)
    double distance_mm = 0;         // tape-measured distance, written into the file names
    std::string sensor = "kinect";  // first token of the file names (no '_')
    std::string out_dir;
    int device_index = 0;
    double timeout_s = 0;  // 0 = frames / rate + 10 s
    void validate() const;
};

// True when floorscan was built with libfreenect.
bool capture_available();

// Records `frames` depth frames from a Kinect v1 through libfreenect (11-bit raw disparity,
// converted with kinect_disparity_to_mm) and writes <sensor>_<distance>_<NN>.csv into out_dir.
// Works without hardware under libfreenect's fakenect (FAKENECT_PATH + its libfreenect.so).
// Throws InputError when no device opens or frames stop coming. Returns the files written.
std::vector<std::string> capture_kinect(const CaptureOptions& options);

}  // namespace floorscan::depth
