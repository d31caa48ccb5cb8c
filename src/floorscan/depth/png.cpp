#include "floorscan/core/png.h"

#include <png.h>

#include <algorithm>
#include <csetjmp>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "floorscan/core/error.h"
#include "floorscan/depth/file_bytes.h"
#include "floorscan/depth/readers.h"

namespace floorscan::depth {

namespace {
// libpng reports errors by longjmp; nothing with a destructor may live between setjmp and the
// libpng calls, so the decoder is plain C and the caller turns its status into an exception.
struct PngSource {
    const unsigned char* data;
    std::size_t size;
    std::size_t pos;
    char message[200];
    // Lives here, not as a local, so that its value survives the longjmp back to setjmp.
    png_bytep* rows;
};

void png_read_from_memory(png_structp png, png_bytep out, png_size_t length) {
    auto* src = static_cast<PngSource*>(png_get_io_ptr(png));
    if (length > src->size - src->pos) png_error(png, "truncated PNG data");
    std::memcpy(out, src->data + src->pos, length);
    src->pos += length;
}

void png_on_error(png_structp png, png_const_charp message) {
    auto* src = static_cast<PngSource*>(png_get_io_ptr(png));
    std::snprintf(src->message, sizeof src->message, "%s", message);
    png_longjmp(png, 1);
}

void png_on_warning(png_structp, png_const_charp) {}

// 8192 x 8192 is far beyond any depth sensor and keeps a hostile header from asking for
// gigabytes.
constexpr png_uint_32 kMaxSide = 1 << 13;

// Returns 0 on success; 1 for a libpng error (message in src), 2 for a non-16-bit-grey image,
// 3 for an implausible size. `pixels` must be sized by the caller after `query` returns.
int decode_png(PngSource* src, std::vector<unsigned short>* pixels, png_uint_32* width,
               png_uint_32* height) {
    png_structp png =
        png_create_read_struct(PNG_LIBPNG_VER_STRING, src, png_on_error, png_on_warning);
    if (!png) return 1;
    png_infop info = png_create_info_struct(png);
    src->rows = nullptr;
    int status = 0;
    if (!info) {
        png_destroy_read_struct(&png, nullptr, nullptr);
        return 1;
    }
    if (setjmp(png_jmpbuf(png))) {
        std::free(src->rows);
        src->rows = nullptr;
        png_destroy_read_struct(&png, &info, nullptr);
        return 1;
    }
    png_set_read_fn(png, src, png_read_from_memory);
    png_set_user_limits(png, kMaxSide, kMaxSide);
    png_read_info(png, info);
    *width = png_get_image_width(png, info);
    *height = png_get_image_height(png, info);
    int depth = png_get_bit_depth(png, info);
    int color = png_get_color_type(png, info);
    if (depth != 16 || (color != PNG_COLOR_TYPE_GRAY && color != PNG_COLOR_TYPE_GRAY_ALPHA)) {
        status = 2;
    } else if (*width == 0 || *height == 0 || *width > kMaxSide || *height > kMaxSide) {
        status = 3;
    } else {
        if (color == PNG_COLOR_TYPE_GRAY_ALPHA) png_set_strip_alpha(png);
        png_set_swap(png);  // PNG stores 16-bit samples big-endian; we read native order
        png_set_interlace_handling(png);
        png_read_update_info(png, info);
        pixels->resize(static_cast<std::size_t>(*width) * *height);
        src->rows = static_cast<png_bytep*>(std::malloc(sizeof(png_bytep) * *height));
        if (!src->rows) png_error(png, "out of memory");
        for (png_uint_32 y = 0; y < *height; ++y) {
            src->rows[y] =
                reinterpret_cast<png_bytep>(pixels->data() + static_cast<std::size_t>(y) * *width);
        }
        png_read_image(png, src->rows);
        png_read_end(png, nullptr);
    }
    std::free(src->rows);
    src->rows = nullptr;
    png_destroy_read_struct(&png, &info, nullptr);
    return status;
}
}  // namespace

DepthFrame read_png_frame(const std::string& path, PngScale scale) {
    const std::string bytes = read_file_bytes(path);
    if (bytes.size() < 8 || png_sig_cmp(reinterpret_cast<png_const_bytep>(bytes.data()), 0, 8)) {
        throw FormatError("depth", path, at_byte(0), "not a PNG file");
    }
    PngSource src{
        reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size(), 0, {0}, nullptr};
    std::vector<unsigned short> pixels;
    png_uint_32 width = 0, height = 0;
    int status = decode_png(&src, &pixels, &width, &height);
    if (status == 1) throw FormatError("depth", path, "", std::string("bad PNG: ") + src.message);
    if (status == 2) {
        throw FormatError("depth", path, "", "depth PNGs must be 16-bit greyscale");
    }
    if (status == 3) throw FormatError("depth", path, "", "implausible PNG size");
    DepthFrame frame;
    frame.source = path;
    frame.width = static_cast<int>(width);
    frame.height = static_cast<int>(height);
    frame.mm.resize(pixels.size());
    for (std::size_t i = 0; i < pixels.size(); ++i) {
        unsigned v = pixels[i];
        switch (scale) {
            case PngScale::kMillimetres:
                frame.mm[i] = static_cast<float>(v);
                break;
            case PngScale::kTum:
                frame.mm[i] = static_cast<float>(v / 5.0);
                break;
            case PngScale::kSun:
                frame.mm[i] = static_cast<float>(((v >> 3) | (v << 13)) & 0xFFFFu);
                break;
        }
    }
    frame.unit_mm = scale == PngScale::kTum ? 0.2 : 1.0;  // TUM: 1/5000 m
    return frame;
}

void write_png_frame(const std::string& path, const DepthFrame& frame) {
    std::vector<std::uint16_t> samples(frame.mm.size());
    for (std::size_t i = 0; i < frame.mm.size(); ++i) {
        float v = frame.mm[i];
        samples[i] = v > 0 ? static_cast<std::uint16_t>(std::min(65535.0f, v + 0.5f)) : 0;
    }
    PngImage png;
    png.width = frame.width;
    png.height = frame.height;
    png.bit_depth = 16;
    png.data = reinterpret_cast<const unsigned char*>(samples.data());
    png.row_bytes = static_cast<std::size_t>(frame.width) * sizeof(std::uint16_t);
    write_png_file(path, png, "depth");
}

}  // namespace floorscan::depth
