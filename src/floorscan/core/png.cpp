#include "floorscan/core/png.h"

#include <png.h>

#include <csetjmp>
#include <cstdint>

#include "floorscan/core/atomic_file.h"
#include "floorscan/core/error.h"

namespace floorscan {

namespace {

void append_to_string(png_structp png, png_bytep data, png_size_t length) {
    static_cast<std::string*>(png_get_io_ptr(png))
        ->append(reinterpret_cast<const char*>(data), length);
}

void flush_nothing(png_structp) {}

bool little_endian() {
    const std::uint16_t one = 1;
    return *reinterpret_cast<const unsigned char*>(&one) == 1;
}

// libpng reports errors by longjmp: nothing with a destructor lives in this frame, and the caller
// turns the status into an exception. Returns false when libpng failed.
bool encode_rows(const PngImage& image, std::string* out) {
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
    png_infop info = png ? png_create_info_struct(png) : nullptr;
    if (!png || !info || setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        return false;
    }
    png_set_write_fn(png, out, append_to_string, flush_nothing);
    png_set_IHDR(png, info, static_cast<png_uint_32>(image.width),
                 static_cast<png_uint_32>(image.height), image.bit_depth,
                 image.channels == 1 ? PNG_COLOR_TYPE_GRAY : PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    if (image.bit_depth == 16 && little_endian()) png_set_swap(png);  // PNG is big-endian
    for (int k = 0; k < image.height; ++k) {
        const int row = image.bottom_up ? image.height - 1 - k : k;
        png_write_row(png, const_cast<png_bytep>(image.data + row * image.row_bytes));
    }
    png_write_end(png, nullptr);
    png_destroy_write_struct(&png, &info);
    return true;
}

}  // namespace

std::string encode_png(const PngImage& image, const std::string& stage, const std::string& path) {
    const bool shape_ok = image.width > 0 && image.height > 0 && image.data &&
                          (image.channels == 1 || image.channels == 3) &&
                          (image.bit_depth == 8 || image.bit_depth == 16) &&
                          image.row_bytes >= static_cast<std::size_t>(image.width) *
                                                 image.channels * (image.bit_depth / 8);
    if (!shape_ok) {
        throw OutputError(stage, path, "", "PNG needs an 8- or 16-bit grey or RGB image");
    }
    std::string out;
    if (!encode_rows(image, &out)) {
        throw OutputError(stage, path, "", "libpng failed to encode the image");
    }
    return out;
}

void write_png_file(const std::string& path, const PngImage& image, const std::string& stage) {
    write_file_atomic(path, encode_png(image, stage, path));
}

}  // namespace floorscan
