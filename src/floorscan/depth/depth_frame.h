#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace floorscan::depth {

// One depth image in millimetres along the optical axis; 0 marks an invalid pixel in every format.
// Row-major, width x height. Millimetres as float keep sub-millimetre simulated or scaled values.
struct DepthFrame {
    int width = 0;
    int height = 0;
    std::vector<float> mm;
    std::string source;  // the file it came from (for error messages)
    double timestamp_s = 0.0;

    float at(int x, int y) const { return mm[static_cast<std::size_t>(y) * width + x]; }
    std::size_t pixels() const { return mm.size(); }
    std::size_t valid_pixels() const;
};

// Pinhole intrinsics of the depth image (pixels), the stereo baseline (mm, 0 = unknown) and the
// scale that turned raw units into millimetres. `known` is false for model defaults.
struct Intrinsics {
    double fx = 0, fy = 0, cx = 0, cy = 0;
    double baseline_mm = 0;
    double depth_scale_mm = 1.0;  // millimetres per raw unit
    bool known = false;
    bool valid() const { return fx > 0 && fy > 0; }
};

// Throws InputError naming `frame.source` when the frame has no valid pixel.
void require_valid_pixels(const DepthFrame& frame, const std::string& stage = "depth");

}  // namespace floorscan::depth
