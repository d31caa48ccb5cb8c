#pragma once

#include <cstdint>
#include <deque>
#include <memory>
#include <vector>

#include "floorscan/io/laz_arith.h"

// Decoding one LASzip chunk. A chunk starts with one point stored raw; the points after it are
// coded against it. Pointwise chunks (compressor 2, point formats 0-5) code all fields of a point
// in one arithmetic stream; layered chunks (compressor 3, formats 6-10) code each group of
// fields in its own stream, so a reader decodes only the streams it needs.
namespace floorscan::io::laz {

// LASzip item types as stored in the LASzip VLR.
enum ItemType : std::uint16_t {
    kItemByte = 0,
    kItemPoint10 = 6,
    kItemGpsTime11 = 7,
    kItemRgb12 = 8,
    kItemWavepacket13 = 9,
    kItemPoint14 = 10,
    kItemRgb14 = 11,
    kItemRgbNir14 = 12,
    kItemWavepacket14 = 13,
    kItemByte14 = 14,
};

// The values of a point the LAS reader uses, in a compact record (LAS point format 2's first
// bytes, with the colour right after the intensity).
struct Record {
    std::int32_t x, y, z;
    std::uint16_t intensity;
    std::uint16_t rgb[3];
};
static_assert(sizeof(Record) == 20, "Record is read as 20-byte LAS-like records");
constexpr std::size_t kRecordRgbOffset = 14;

// A point as LASzip items, checked against the LAS point format by the VLR parser.
struct PointLayout {
    bool layered = false;           // compressor 3 (POINT14 items), else compressor 2 (POINT10)
    bool gps_time = false;          // GPSTIME11 (pointwise only; layered points carry it inside)
    bool rgb = false;               // RGB12 / RGB14 / RGBNIR14
    bool nir = false;               // RGBNIR14
    std::uint32_t extra_bytes = 0;  // BYTE / BYTE14
    std::uint32_t point_size = 0;   // raw bytes of one point: the LAS record length
    std::uint32_t version = 2;      // item version (2 pointwise, 3 layered)
};

// What to decode besides x, y and z.
struct Wanted {
    bool intensity = true;
    bool rgb = true;
};

// One decoder per thread, reused for every chunk it decodes.
class ChunkDecoder {
public:
    virtual ~ChunkDecoder() = default;
    // Decodes the `count` points of the chunk in [begin, end), which starts at `file_offset`.
    // Throws DecodeError when the bytes run out before the points do.
    virtual void decode(const std::uint8_t* begin, const std::uint8_t* end,
                        std::uint64_t file_offset, std::uint32_t count, Record* out) = 0;
};

std::unique_ptr<ChunkDecoder> make_pointwise_decoder(const PointLayout& layout, Wanted wanted);
std::unique_ptr<ChunkDecoder> make_layered_decoder(const PointLayout& layout, Wanted wanted);

// Symbol models LASzip creates on first use within a chunk, one per value of a byte context
// (last classification, last user data, ...): a pool reused from chunk to chunk.
class LazyModels {
public:
    explicit LazyModels(std::uint32_t symbols) : symbols_(symbols) { next_chunk(); }
    void next_chunk() {
        for (auto& i : index_) i = -1;
        used_ = 0;
    }
    SymbolModel& operator[](std::uint32_t context) {
        std::int32_t& i = index_[context & 0xFF];
        if (i < 0) {
            if (used_ == pool_.size()) {
                pool_.emplace_back(symbols_);
            } else {
                pool_[used_].reset();
            }
            i = static_cast<std::int32_t>(used_++);
        }
        return pool_[static_cast<std::size_t>(i)];
    }

private:
    std::uint32_t symbols_;
    std::int32_t index_[256];
    std::deque<SymbolModel> pool_;  // a deque: growing it keeps references valid
    std::size_t used_ = 0;
};

// Little-endian loads from raw item bytes.
template <typename T>
inline T load_le(const std::uint8_t* p) {
    T v;
    __builtin_memcpy(&v, p, sizeof v);
    return v;
}

}  // namespace floorscan::io::laz
