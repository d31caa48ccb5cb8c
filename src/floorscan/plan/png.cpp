#include "floorscan/plan/png.h"

#include <png.h>

#include <cstdio>
#include <vector>

#include "floorscan/core/atomic_file.h"
#include "floorscan/core/error.h"

namespace floorscan::plan {

void write_png(const std::string& path, const cv::Mat& image) {
    if (image.depth() != CV_8U || (image.channels() != 1 && image.channels() != 3)) {
        throw OutputError("debug", path, "", "PNG needs an 8-bit grey or RGB image");
    }
    AtomicPath target(path);
    FILE* file = std::fopen(target.temp_path().c_str(), "wb");
    if (!file) throw OutputError("debug", path, "", "cannot create the file");
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
    png_infop info = png ? png_create_info_struct(png) : nullptr;
    if (!png || !info || setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        std::fclose(file);
        throw OutputError("debug", path, "", "libpng failed to write the image");
    }
    png_init_io(png, file);
    png_set_IHDR(png, info, static_cast<png_uint_32>(image.cols),
                 static_cast<png_uint_32>(image.rows), 8,
                 image.channels() == 1 ? PNG_COLOR_TYPE_GRAY : PNG_COLOR_TYPE_RGB,
                 PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    for (int r = image.rows - 1; r >= 0; --r) {
        png_write_row(png, const_cast<png_bytep>(image.ptr<png_byte>(r)));
    }
    png_write_end(png, nullptr);
    png_destroy_write_struct(&png, &info);
    if (std::fclose(file) != 0) throw OutputError("debug", path, "", "cannot finish the file");
    target.commit();
}

}  // namespace floorscan::plan
