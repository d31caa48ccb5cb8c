#pragma once

#include <cstdint>

#include "floorscan/io/laz_arith.h"

// Pieces shared by the pointwise and layered item decoders: the return-number context tables
// and the colour decoder (RGB12 version 2 and RGB14 version 3 code colours the same way).
namespace floorscan::io::laz {

// Context of a point from its number of returns n and return number r (LASzip's
// number_return_map for 3-bit fields): the proper combinations 1 <= r <= n <= 5 get contexts
// 0-14, the others share the rest.
constexpr std::uint8_t kReturnMap[8][8] = {
    {15, 14, 13, 12, 11, 10, 9, 8},  {14, 0, 1, 3, 6, 10, 10, 9},
    {13, 1, 2, 4, 7, 11, 11, 10},    {12, 3, 4, 5, 8, 12, 12, 11},
    {11, 6, 7, 8, 9, 13, 13, 12},    {10, 10, 11, 12, 13, 14, 14, 13},
    {9, 10, 11, 12, 13, 14, 15, 14}, {8, 9, 10, 11, 12, 13, 14, 15}};

// The same for 4-bit fields in 6 contexts (LASzip's number_return_map_6ctx).
constexpr std::uint8_t kReturnMap6[16][16] = {{0, 1, 2, 3, 4, 5, 3, 4, 4, 5, 5, 5, 5, 5, 5, 5},
                                              {1, 0, 1, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3},
                                              {2, 1, 2, 4, 4, 4, 4, 4, 4, 4, 4, 3, 3, 3, 3, 3},
                                              {3, 3, 4, 5, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4},
                                              {4, 3, 4, 4, 5, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4},
                                              {5, 3, 4, 4, 4, 5, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4},
                                              {3, 3, 4, 4, 4, 4, 5, 4, 4, 4, 4, 4, 4, 4, 4, 4},
                                              {4, 3, 4, 4, 4, 4, 4, 5, 4, 4, 4, 4, 4, 4, 4, 4},
                                              {4, 3, 4, 4, 4, 4, 4, 4, 5, 4, 4, 4, 4, 4, 4, 4},
                                              {5, 3, 4, 4, 4, 4, 4, 4, 4, 5, 4, 4, 4, 4, 4, 4},
                                              {5, 3, 4, 4, 4, 4, 4, 4, 4, 4, 5, 4, 4, 4, 4, 4},
                                              {5, 3, 3, 4, 4, 4, 4, 4, 4, 4, 4, 5, 5, 4, 4, 4},
                                              {5, 3, 3, 4, 4, 4, 4, 4, 4, 4, 4, 5, 5, 5, 4, 4},
                                              {5, 3, 3, 4, 4, 4, 4, 4, 4, 4, 4, 4, 5, 5, 5, 4},
                                              {5, 3, 3, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 5, 5, 5},
                                              {5, 3, 3, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 5, 5}};

// Penetration level |n - r| (LASzip's number_return_level tables; capped at 7 for 4-bit fields).
constexpr std::uint32_t return_level(std::uint32_t n, std::uint32_t r) {
    const std::uint32_t d = n > r ? n - r : r - n;
    return d > 7 ? 7 : d;
}

// Colours: a bit mask says which bytes changed; red is coded against the previous red, green and
// blue against the previous value moved by red's change.
class RgbDecoder {
public:
    void init(const std::uint8_t* raw) {
        reset_models();
        for (int c = 0; c < 3; ++c) {
            last[c] = static_cast<std::uint16_t>(raw[std::size_t{2} * c] | (raw[2 * c + 1] << 8));
        }
    }
    void reset_models() {
        used_.reset();
        for (auto& m : diff_) m.reset();
    }
    // Decodes a colour coded against `prev` into `out` (which may alias `prev`).
    void decode(ArithmeticDecoder& dec, const std::uint16_t prev[3], std::uint16_t out[3]);
    // Decodes against `last` and remembers the result.
    void read(ArithmeticDecoder& dec, std::uint16_t out[3]) {
        decode(dec, last, last);
        out[0] = last[0];
        out[1] = last[1];
        out[2] = last[2];
    }
    std::uint16_t last[3] = {0, 0, 0};

private:
    SymbolModel used_{128};
    SymbolModel diff_[6] = {SymbolModel(256), SymbolModel(256), SymbolModel(256),
                            SymbolModel(256), SymbolModel(256), SymbolModel(256)};
};

inline void RgbDecoder::decode(ArithmeticDecoder& dec, const std::uint16_t prev[3],
                               std::uint16_t out[3]) {
    const std::int32_t p0l = prev[0] & 0xFF, p0h = prev[0] >> 8;
    const std::int32_t p1l = prev[1] & 0xFF, p1h = prev[1] >> 8;
    const std::int32_t p2l = prev[2] & 0xFF, p2h = prev[2] >> 8;
    const std::uint32_t sym = dec.decode_symbol(used_);
    auto corr = [&](int i) { return static_cast<std::int32_t>(dec.decode_symbol(diff_[i])); };
    const std::int32_t r_lo = sym & 1 ? fold_u8(corr(0) + p0l) : p0l;
    const std::int32_t r_hi = sym & 2 ? fold_u8(corr(1) + p0h) : p0h;
    std::int32_t g_lo = r_lo, g_hi = r_hi, b_lo = r_lo, b_hi = r_hi;
    if (sym & 64) {
        std::int32_t diff = r_lo - p0l;
        g_lo = sym & 4 ? fold_u8(corr(2) + clamp_u8(diff + p1l)) : p1l;
        if (sym & 16) {
            const std::int32_t c = corr(4);
            diff = (diff + (g_lo - p1l)) / 2;
            b_lo = fold_u8(c + clamp_u8(diff + p2l));
        } else {
            b_lo = p2l;
        }
        diff = r_hi - p0h;
        g_hi = sym & 8 ? fold_u8(corr(3) + clamp_u8(diff + p1h)) : p1h;
        if (sym & 32) {
            const std::int32_t c = corr(5);
            diff = (diff + (g_hi - p1h)) / 2;
            b_hi = fold_u8(c + clamp_u8(diff + p2h));
        } else {
            b_hi = p2h;
        }
    }
    out[0] = static_cast<std::uint16_t>(r_lo | (r_hi << 8));
    out[1] = static_cast<std::uint16_t>(g_lo | (g_hi << 8));
    out[2] = static_cast<std::uint16_t>(b_lo | (b_hi << 8));
}

}  // namespace floorscan::io::laz
