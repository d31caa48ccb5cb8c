#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

// The PCD header (PCL's "Point Cloud Data" format, v0.5 to v0.7): FIELDS with SIZE, TYPE and COUNT,
// WIDTH x HEIGHT, VIEWPOINT (tx ty tz qw qx qy qz), POINTS and the DATA encoding.
// Reference: https://pointclouds.org/documentation/tutorials/pcd_file_format.html
namespace floorscan::io::detail {

enum class PcdData { kAscii, kBinary, kBinaryCompressed };

struct PcdField {
    std::string name;
    std::size_t size = 4;   // bytes per value
    char type = 'F';        // I (signed), U (unsigned), F (IEEE float)
    std::size_t count = 1;  // values per point
    std::size_t bytes() const { return size * count; }
};

struct PcdHeader {
    std::vector<PcdField> fields;
    std::uint32_t width = 0;
    std::uint32_t height = 1;
    std::uint64_t points = 0;
    std::array<double, 7> viewpoint = {0, 0, 0, 1, 0, 0, 0};
    PcdData data = PcdData::kAscii;
    std::vector<std::string> comments;
    std::size_t data_offset = 0;    // first byte after the DATA line
    std::uint64_t data_line = 0;    // line number of the first data line
    std::uint64_t fields_line = 0;  // where FIELDS was declared, for error messages
    std::size_t point_bytes() const {
        std::size_t n = 0;
        for (const auto& f : fields) n += f.bytes();
        return n;
    }
};

// Throws FormatError naming `path` and the line on malformed headers.
PcdHeader parse_pcd_header(const std::string& path, const char* data, std::size_t size);

}  // namespace floorscan::io::detail
