#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "floorscan/io/e57_pages.h"

// The XML section of an E57 file (ASTM E2807, 8): the data3D scans, each with its pose and the
// prototype of its points' compressed vector, read through pugixml.
namespace floorscan::io::e57 {

enum class FieldKind { kInteger, kScaledInteger, kFloat };

// One terminal of a points prototype, in bytestream order.
struct Field {
    std::string name;
    FieldKind kind = FieldKind::kFloat;
    bool single = false;       // Float: precision="single" (32 bits), else double (64 bits)
    std::int64_t minimum = 0;  // Integer / ScaledInteger raw range
    std::int64_t maximum = 0;
    double scale = 1.0;  // ScaledInteger: value = raw * scale + offset
    double offset = 0.0;
    double float_minimum = 0.0, float_maximum = 0.0;  // Float limits when declared
    bool has_float_limits = false;
    // Bits per value in the bit-pack codec: the width of maximum - minimum for integers
    // (0 for a constant), 32 or 64 for floats.
    unsigned bits = 64;
};

struct ScanHeader {
    std::string name;
    std::string guid;
    std::uint64_t records = 0;
    std::uint64_t section_physical = 0;  // the compressed vector's fileOffset
    Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
    Eigen::Vector3d translation = Eigen::Vector3d::Zero();
    bool has_pose = false;
    std::vector<Field> fields;
    // colorLimits (red, green, blue minimum and maximum) when has_color_limits.
    std::array<double, 3> color_minimum{}, color_maximum{};
    bool has_color_limits = false;

    // Index of the named field, or -1.
    int find(const std::string& name) const;
};

struct XmlSection {
    std::string guid;
    std::string library_version;
    std::vector<ScanHeader> scans;
};

// Parses the XML text read from physical offset `xml_physical`. Throws FormatError naming the
// file and the physical offset of the offending text.
XmlSection parse_xml(const std::string& xml, const PagedFile& file, std::uint64_t xml_physical);

// Bits needed for the values minimum..maximum (0 when they are equal).
unsigned bits_for_range(std::int64_t minimum, std::int64_t maximum);

}  // namespace floorscan::io::e57
