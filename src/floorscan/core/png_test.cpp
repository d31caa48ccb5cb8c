#include "floorscan/core/png.h"

#include <gtest/gtest.h>
#include <png.h>

#include <csetjmp>
#include <cstdint>
#include <cstring>
#include <vector>

#include "floorscan/core/error.h"

namespace floorscan {
namespace {

struct Reader {
    const std::string* bytes;
    std::size_t at = 0;
};

void read_bytes(png_structp png, png_bytep out, png_size_t length) {
    auto* r = static_cast<Reader*>(png_get_io_ptr(png));
    if (r->at + length > r->bytes->size()) png_error(png, "read past the end");
    std::memcpy(out, r->bytes->data() + r->at, length);
    r->at += length;
}

// The rows of `bytes` as stored (16-bit samples big-endian), row 0 at the top; libpng's own
// reader, with no conversion.
std::vector<unsigned char> decode(const std::string& bytes, int* width, int* height) {
    png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
    png_infop info = png_create_info_struct(png);
    std::vector<unsigned char> out;
    Reader reader{&bytes};
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_read_struct(&png, &info, nullptr);
        ADD_FAILURE() << "libpng could not read the image";
        return {};
    }
    png_set_read_fn(png, &reader, read_bytes);
    png_read_info(png, info);
    *width = static_cast<int>(png_get_image_width(png, info));
    *height = static_cast<int>(png_get_image_height(png, info));
    const std::size_t row = png_get_rowbytes(png, info);
    out.resize(row * static_cast<std::size_t>(*height));
    for (int y = 0; y < *height; ++y) png_read_row(png, out.data() + row * y, nullptr);
    png_destroy_read_struct(&png, &info, nullptr);
    return out;
}

TEST(Png, RgbBottomUpRowsComeOutTopDown) {
    // Two rows of three RGB pixels with padding at the end of each row.
    const std::vector<unsigned char> pixels = {1,  2,  3,  4,  5,  6,  7,  8,  9,  0, 0,
                                               10, 11, 12, 13, 14, 15, 16, 17, 18, 0, 0};
    PngImage image;
    image.width = 3;
    image.height = 2;
    image.channels = 3;
    image.data = pixels.data();
    image.row_bytes = 11;
    image.bottom_up = true;
    int w = 0, h = 0;
    auto rgb = decode(encode_png(image, "test", "x.png"), &w, &h);
    EXPECT_EQ(w, 3);
    EXPECT_EQ(h, 2);
    const std::vector<unsigned char> want = {10, 11, 12, 13, 14, 15, 16, 17, 18,
                                             1,  2,  3,  4,  5,  6,  7,  8,  9};
    EXPECT_EQ(rgb, want);
}

TEST(Png, SixteenBitGreyKeepsItsValues) {
    const std::vector<std::uint16_t> samples = {0, 1, 256, 65535, 1234, 4321};
    PngImage image;
    image.width = 3;
    image.height = 2;
    image.bit_depth = 16;
    image.data = reinterpret_cast<const unsigned char*>(samples.data());
    image.row_bytes = 3 * sizeof(std::uint16_t);
    const std::string bytes = encode_png(image, "test", "x.png");
    // The IHDR chunk: 16 bits, colour type 0 (grey).
    ASSERT_GT(bytes.size(), 26u);
    EXPECT_EQ(static_cast<unsigned char>(bytes[24]), 16);
    EXPECT_EQ(static_cast<unsigned char>(bytes[25]), 0);
    int w = 0, h = 0;
    auto grey = decode(bytes, &w, &h);
    ASSERT_EQ(grey.size(), samples.size() * 2);
    std::vector<std::uint16_t> back(samples.size());
    for (std::size_t i = 0; i < back.size(); ++i) back[i] = grey[2 * i] << 8 | grey[2 * i + 1];
    EXPECT_EQ(back, samples);
}

TEST(Png, ImagesItCannotWriteAreRefused) {
    const unsigned char pixel = 0;
    PngImage image;
    image.width = 1;
    image.height = 1;
    image.data = &pixel;
    image.row_bytes = 1;
    image.channels = 2;
    EXPECT_THROW(encode_png(image, "test", "x.png"), OutputError);
    image.channels = 1;
    image.width = 0;
    EXPECT_THROW(encode_png(image, "test", "x.png"), OutputError);
}

}  // namespace
}  // namespace floorscan
