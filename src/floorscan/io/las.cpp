#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

#include "floorscan/core/error.h"
#include "floorscan/io/formats.h"
#include "floorscan/io/mapped_file.h"

// ASPRS LAS 1.0-1.4 (uncompressed). Field offsets follow the public header block and point
// data record tables of the LAS 1.4 R15 specification; 1.0-1.2 headers end at byte 227, 1.3
// adds the waveform record start (235), 1.4 the extended counts (375).
namespace floorscan::io::detail {

namespace {

constexpr std::size_t kHeader12 = 227;
constexpr std::size_t kHeader13 = 235;
constexpr std::size_t kHeader14 = 375;
constexpr double kOriginThreshold = 1e4;

// Minimum record length of point data formats 0-10 (LAS 1.4 tables 7-17).
constexpr std::uint16_t kRecordSize[11] = {20, 28, 26, 34, 57, 63, 30, 36, 38, 59, 67};
// Offset of the red channel in the record, or 0 when the format has no colour.
constexpr std::uint16_t kRgbOffset[11] = {0, 0, 20, 28, 0, 28, 0, 30, 30, 0, 30};

template <typename T>
T get(const char* base, std::size_t offset) {
    T v;
    std::memcpy(&v, base + offset, sizeof v);
    return v;
}

std::vector<std::string> field_names(int format) {
    std::vector<std::string> f = {"x",
                                  "y",
                                  "z",
                                  "intensity",
                                  "return_number",
                                  "number_of_returns",
                                  "classification",
                                  "scan_angle",
                                  "user_data",
                                  "point_source_id"};
    if (format == 1 || format >= 3) f.push_back("gps_time");
    if (kRgbOffset[format]) {
        f.push_back("red");
        f.push_back("green");
        f.push_back("blue");
    }
    if (format == 8 || format == 10) f.push_back("nir");
    if (format == 4 || format == 5 || format == 9 || format == 10) f.push_back("wave_packet");
    return f;
}

}  // namespace

void read_las(const std::string& path, PointSink& sink, const ReadOptions& options,
              FileInfo& info) {
    MappedFile file(path);
    const char* d = file.data();
    const std::size_t size = file.size();
    info.format = Format::kLas;
    if (size < kHeader12) {
        throw FormatError(
            "io", path, at_byte(size),
            "truncated LAS header (" + std::to_string(size) + " bytes, at least 227 expected)");
    }
    if (std::memcmp(d, "LASF", 4) != 0)
        throw FormatError("io", path, at_byte(0), "no LASF signature");
    const int major = get<std::uint8_t>(d, 24);
    const int minor = get<std::uint8_t>(d, 25);
    if (major != 1 || minor > 4) {
        throw FormatError("io", path, at_byte(24),
                          "unsupported LAS version " + std::to_string(major) + "." +
                              std::to_string(minor) + " (1.0 to 1.4 expected)");
    }
    const std::size_t header_size = get<std::uint16_t>(d, 94);
    const std::size_t min_header = minor >= 4 ? kHeader14 : minor == 3 ? kHeader13 : kHeader12;
    if (header_size < min_header || header_size > size) {
        throw FormatError("io", path, at_byte(94),
                          "header size " + std::to_string(header_size) + " is invalid for LAS 1." +
                              std::to_string(minor) + " (at least " + std::to_string(min_header) +
                              ", file has " + std::to_string(size) + " bytes)");
    }
    const std::size_t data_offset = get<std::uint32_t>(d, 96);
    if (data_offset < header_size || data_offset > size) {
        throw FormatError("io", path, at_byte(96),
                          "offset to point data " + std::to_string(data_offset) +
                              " lies outside the file (header " + std::to_string(header_size) +
                              " bytes, file " + std::to_string(size) + " bytes)");
    }
    const auto format_byte = get<std::uint8_t>(d, 104);
    // LAZ marks compression with bit 7 (and, in old writers, bit 6) of the format byte.
    if (format_byte & 0xC0) refuse_laz(path);
    const int format = format_byte;
    if (format > 10) {
        throw FormatError(
            "io", path, at_byte(104),
            "unknown point data format " + std::to_string(format) + " (0 to 10 expected)");
    }
    if (format > 5 && minor < 4) {
        throw FormatError("io", path, at_byte(104),
                          "point data format " + std::to_string(format) +
                              " needs LAS 1.4, file is 1." + std::to_string(minor));
    }
    const std::size_t record = get<std::uint16_t>(d, 105);
    if (record < kRecordSize[format]) {
        throw FormatError("io", path, at_byte(105),
                          "point record length " + std::to_string(record) +
                              " is shorter than format " + std::to_string(format) + " needs (" +
                              std::to_string(kRecordSize[format]) + ")");
    }
    std::uint64_t count = get<std::uint32_t>(d, 107);
    if (minor >= 4) {
        std::uint64_t extended = get<std::uint64_t>(d, 247);
        if (extended != 0) {
            if (count != 0 && count != extended) {
                throw FormatError("io", path, at_byte(247),
                                  "the legacy point count " + std::to_string(count) +
                                      " disagrees with the LAS 1.4 count " +
                                      std::to_string(extended));
            }
            count = extended;
        }
    }
    const std::uint64_t available = (size - data_offset) / record;
    if (count > available) {
        throw FormatError("io", path, at_byte(size),
                          "the header declares " + std::to_string(count) + " points of " +
                              std::to_string(record) + " bytes from byte " +
                              std::to_string(data_offset) + ", but the file holds only " +
                              std::to_string(available));
    }
    Vec3d scale(get<double>(d, 131), get<double>(d, 139), get<double>(d, 147));
    Vec3d offset(get<double>(d, 155), get<double>(d, 163), get<double>(d, 171));
    if (!scale.allFinite() || !offset.allFinite() || (scale.array() == 0).any()) {
        throw FormatError("io", path, at_byte(131), "invalid scale or offset in the LAS header");
    }
    // A negative scale runs the coordinates against the integer grid: a mirrored axis (the
    // plan is unmirrored in cloud/), read as the spec says, X * scale + offset.
    for (int k = 0; k < 3; ++k) info.mirrored_axes[static_cast<std::size_t>(k)] = scale[k] < 0;
    // Writers use 0.01 to 1e-7 (degrees); a scale far outside collapses every point onto the
    // offset (or spreads them past any building) and is a broken header, not a scan.
    for (int k = 0; k < 3; ++k) {
        const double magnitude = std::abs(scale[k]);
        if (magnitude < 1e-12 || magnitude > 1e6) {
            char value[32];
            std::snprintf(value, sizeof value, "%g", scale[k]);
            throw FormatError("io", path, at_byte(131 + 8 * static_cast<std::size_t>(k)),
                              std::string("implausible ") + "xyz"[k] + " scale factor " + value +
                                  " (LAS scales are 1e-12 to 1e6)");
        }
    }

    info.encoding = "LAS 1." + std::to_string(minor) + " point format " + std::to_string(format);
    info.fields = field_names(format);
    info.declared_points = count;
    const char* points = d + data_offset;
    const std::size_t rgb = kRgbOffset[format];
    const bool colors = rgb != 0 && options.keep_colors;
    const bool intensity = options.keep_intensities;
    // Colours are 16-bit by the spec, but many writers store 8-bit values: decide from the data.
    bool sixteen_bit = false;
    if (colors) {
        std::uint64_t probe = std::min<std::uint64_t>(count, 100000);
        for (std::uint64_t i = 0; i < probe && !sixteen_bit; ++i) {
            const char* r = points + i * record + rgb;
            for (int c = 0; c < 3; ++c)
                sixteen_bit = sixteen_bit || get<std::uint16_t>(r, 2 * c) > 255;
        }
    }
    Vec3d origin = Vec3d::Zero();
    if (count > 0) {
        for (int k = 0; k < 3; ++k) {
            double first = get<std::int32_t>(points, 4 * k) * scale[k] + offset[k];
            if (std::abs(first) > kOriginThreshold) origin[k] = std::round(first / 1000.0) * 1000.0;
        }
    }
    const Vec3d shift = offset - origin;
    sink.begin(info);
    PointCloud chunk;
    chunk.origin = origin;
    std::size_t chunk_size =
        std::min<std::uint64_t>(options.chunk_points, std::max<std::uint64_t>(count, 1));
    chunk.positions.reserve(chunk_size);
    for (std::uint64_t i = 0; i < count; ++i) {
        const char* r = points + i * record;
        chunk.positions.emplace_back(
            static_cast<float>(get<std::int32_t>(r, 0) * scale.x() + shift.x()),
            static_cast<float>(get<std::int32_t>(r, 4) * scale.y() + shift.y()),
            static_cast<float>(get<std::int32_t>(r, 8) * scale.z() + shift.z()));
        if (intensity) chunk.intensities.push_back(get<std::uint16_t>(r, 12));
        if (colors) {
            Rgb8 c;
            for (int k = 0; k < 3; ++k) {
                auto v = get<std::uint16_t>(r, rgb + 2 * static_cast<std::size_t>(k));
                c[k] = static_cast<std::uint8_t>(sixteen_bit ? v >> 8 : v);
            }
            chunk.colors.push_back(c);
        }
        if (chunk.positions.size() >= options.chunk_points) {
            info.points += chunk.size();
            sink.consume(chunk);
            chunk.clear();
        }
    }
    if (!chunk.empty()) {
        info.points += chunk.size();
        sink.consume(chunk);
    }
    if (info.points == 0) {
        throw InputError("io", path, at_byte(data_offset), "the LAS file holds no points");
    }
    sink.end(info);
}

}  // namespace floorscan::io::detail
