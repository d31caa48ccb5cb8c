#include "floorscan/depth/depth_frame.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace floorscan::depth {

std::size_t DepthFrame::valid_pixels() const {
    std::size_t n = 0;
    for (float v : mm) n += v > 0 ? 1 : 0;
    return n;
}

namespace {
// Every valid value lies within float rounding of a multiple of `unit`. Float32 holds about 7
// significant digits (relative error <= 6e-8 per rounding; reading, scaling and storing round up
// to twice), so 3e-7 of the value bounds the drift; a unit finer than about 3 times that bound
// cannot be told from continuous data and is not accepted.
bool all_multiples(const std::vector<float>& values, double unit) {
    bool any = false;
    for (float f : values) {
        if (!(f > 0)) continue;
        const double v = f;
        const double tol = std::max(1e-4 * unit, 3e-7 * v);
        if (tol > 0.3 * unit) return false;
        if (std::abs(v - std::round(v / unit) * unit) > tol) return false;
        any = true;
    }
    return any;
}
}  // namespace

double detect_depth_unit(const DepthFrame& frame, double hint_mm) {
    static constexpr double kGeneric[] = {1.0,  0.5,   0.25, 0.2,  0.125, 0.1,
                                          0.05, 0.025, 0.02, 0.01, 0.005, 0.001};
    if (hint_mm > 0 && std::isfinite(hint_mm)) {
        double u = hint_mm;
        for (int k = 0; k < 4; ++k, u /= 10) {
            if (all_multiples(frame.mm, u)) return u;
        }
    }
    for (double u : kGeneric) {
        if (all_multiples(frame.mm, u)) return u;
    }
    return 0.0;
}

void snap_to_depth_unit(DepthFrame& frame, double hint_mm) {
    frame.unit_mm = detect_depth_unit(frame, hint_mm);
    const double u = frame.unit_mm;
    if (!(u > 0)) return;
    for (float& v : frame.mm) {
        if (v > 0) v = static_cast<float>(std::round(v / u) * u);
    }
}

double decimal_from_float(float value) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.7g", static_cast<double>(value));
    return std::strtod(buf, nullptr);
}

}  // namespace floorscan::depth
