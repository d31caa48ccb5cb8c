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
    // The depth unit (mm) every value is a whole multiple of: the reader's raw unit (1 for
    // millimetre PNGs, 0.2 for TUM's 1/5000 m, the bag's Depth Units, the last decimal of a CSV),
    // checked against the values by detect_depth_unit(). 0 = continuous or unknown.
    double unit_mm = 0.0;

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

// The coarsest depth unit (mm) that every valid value of `frame` is a whole multiple of, up to
// float rounding: `hint_mm` and its decimal fractions first, then 1, 0.5, 0.25, 0.2, 0.125, 0.1
// mm and finer decimals down to 0.001 mm. 0 when none fits (continuous values).
double detect_depth_unit(const DepthFrame& frame, double hint_mm);

// Sets frame.unit_mm to detect_depth_unit(frame, hint_mm) and rounds every valid value to a whole
// multiple of it, so that values scaled from float metres or float32 depth units (2012.9999 mm)
// are the integers they encode (2013 mm) before ranges are taken and binned.
void snap_to_depth_unit(DepthFrame& frame, double hint_mm);

// A unit given as a float (a RealSense bag's "Depth Units" 0.001f = 0.0010000000475) as the
// decimal it was written as (0.001): its shortest 7-significant-digit form.
double decimal_from_float(float value);

}  // namespace floorscan::depth
