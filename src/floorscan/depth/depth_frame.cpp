#include "floorscan/depth/depth_frame.h"

#include "floorscan/core/error.h"

namespace floorscan::depth {

std::size_t DepthFrame::valid_pixels() const {
    std::size_t n = 0;
    for (float v : mm) n += v > 0 ? 1 : 0;
    return n;
}

void require_valid_pixels(const DepthFrame& frame, const std::string& stage) {
    if (frame.width <= 0 || frame.height <= 0 || frame.mm.empty()) {
        throw InputError(stage, frame.source, "", "empty depth frame");
    }
    if (frame.valid_pixels() == 0) {
        throw InputError(stage, frame.source, "", "no valid pixels (every depth is 0 or invalid)");
    }
}

}  // namespace floorscan::depth
