#include "floorscan/plan/png.h"

#include "floorscan/core/error.h"
#include "floorscan/core/png.h"

namespace floorscan::plan {

void write_png(const std::string& path, const cv::Mat& image) {
    if (image.depth() != CV_8U || (image.channels() != 1 && image.channels() != 3)) {
        throw OutputError("debug", path, "", "PNG needs an 8-bit grey or RGB image");
    }
    PngImage png;
    png.width = image.cols;
    png.height = image.rows;
    png.channels = image.channels();
    png.data = image.data;
    png.row_bytes = image.step[0];
    png.bottom_up = true;  // plan y points up in the picture
    write_png_file(path, png, "debug");
}

}  // namespace floorscan::plan
