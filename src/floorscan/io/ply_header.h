#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "floorscan/io/binary_io.h"

// The PLY header: format line, elements with their scalar and list properties, comments.
// Reference: Greg Turk, "The PLY Polygon File Format" (1994), and the type names of rply/VCG
// (int8/uint8/.../float32/float64) that many tools write.
namespace floorscan::io::detail {

enum class PlyType : std::uint8_t {
    kInt8,
    kUint8,
    kInt16,
    kUint16,
    kInt32,
    kUint32,
    kFloat32,
    kFloat64
};

// Byte size of a PLY scalar type.
inline std::size_t ply_type_size(PlyType t) {
    switch (t) {
        case PlyType::kInt8:
        case PlyType::kUint8:
            return 1;
        case PlyType::kInt16:
        case PlyType::kUint16:
            return 2;
        case PlyType::kInt32:
        case PlyType::kUint32:
        case PlyType::kFloat32:
            return 4;
        case PlyType::kFloat64:
            return 8;
    }
    return 1;
}

inline bool ply_type_is_integer(PlyType t) {
    return t != PlyType::kFloat32 && t != PlyType::kFloat64;
}

// A scalar of type t at p, as double.
inline double ply_load(const char* p, PlyType t, bool swap) {
    switch (t) {
        case PlyType::kInt8:
            return binary::load<std::int8_t>(p, swap);
        case PlyType::kUint8:
            return binary::load<std::uint8_t>(p, swap);
        case PlyType::kInt16:
            return binary::load<std::int16_t>(p, swap);
        case PlyType::kUint16:
            return binary::load<std::uint16_t>(p, swap);
        case PlyType::kInt32:
            return binary::load<std::int32_t>(p, swap);
        case PlyType::kUint32:
            return binary::load<std::uint32_t>(p, swap);
        case PlyType::kFloat32:
            return binary::load<float>(p, swap);
        case PlyType::kFloat64:
            return binary::load<double>(p, swap);
    }
    return 0;
}

enum class PlyEncodingKind { kAscii, kBinaryLittleEndian, kBinaryBigEndian };

struct PlyProperty {
    std::string name;
    PlyType type = PlyType::kFloat32;  // the value type (list items for lists)
    bool is_list = false;
    PlyType count_type = PlyType::kUint8;
};

struct PlyElement {
    std::string name;
    std::uint64_t count = 0;
    std::vector<PlyProperty> properties;
    std::uint64_t line = 0;  // header line declaring it

    bool has_lists() const {
        for (const auto& p : properties) {
            if (p.is_list) return true;
        }
        return false;
    }
    // Bytes of one binary row without lists (lists count their length field only).
    std::size_t min_row_bytes() const {
        std::size_t n = 0;
        for (const auto& p : properties) n += ply_type_size(p.is_list ? p.count_type : p.type);
        return n;
    }
};

struct PlyHeader {
    PlyEncodingKind encoding = PlyEncodingKind::kAscii;
    std::vector<PlyElement> elements;
    std::vector<std::string> comments;  // comment and obj_info lines, without the keyword
    std::size_t data_offset = 0;        // first byte after "end_header\n"
    std::uint64_t data_line = 0;        // line number of the first data line (ascii)
};

// Parses the header of the buffer [data, data+size); throws FormatError naming `path` and the
// line on any malformed or unknown construct.
PlyHeader parse_ply_header(const std::string& path, const char* data, std::size_t size);

}  // namespace floorscan::io::detail
