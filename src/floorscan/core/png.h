#pragma once

#include <cstddef>
#include <string>

namespace floorscan {

// An image to encode as PNG: `height` rows of `width` pixels of `channels` samples (1 grey, 3 RGB)
// of `bit_depth` bits (8, or 16 in the machine's byte order), `row_bytes` apart from `data`.
struct PngImage {
    int width = 0;
    int height = 0;
    int channels = 1;
    int bit_depth = 8;
    const unsigned char* data = nullptr;
    std::size_t row_bytes = 0;
    bool bottom_up = false;  // the first row in memory is the bottom row of the picture
};

// The bytes of the PNG file (libpng); throws OutputError naming `stage` and `path` when the image
// is not one PngImage describes or libpng fails.
std::string encode_png(const PngImage& image, const std::string& stage, const std::string& path);
// encode_png written to `path` atomically.
void write_png_file(const std::string& path, const PngImage& image, const std::string& stage);

}  // namespace floorscan
