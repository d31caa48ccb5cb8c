#pragma once

#include <opencv2/core.hpp>
#include <string>

namespace floorscan::plan {

// Writes an 8-bit grey (CV_8UC1) or colour (CV_8UC3, RGB order) image as PNG through libpng,
// atomically. Row 0 is written at the bottom so that plan y points up in the picture.
void write_png(const std::string& path, const cv::Mat& image);

}  // namespace floorscan::plan
