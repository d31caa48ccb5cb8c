#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

#include "floorscan/core/error.h"
#include "floorscan/io/formats.h"
#include "floorscan/io/las_header.h"
#include "floorscan/io/laz.h"
#include "floorscan/io/mapped_file.h"

// ASPRS LAS 1.0-1.4. Field offsets follow the public header block and point data record tables
// of the LAS 1.4 R15 specification; 1.0-1.2 headers end at byte 227, 1.3 adds the waveform
// record start (235), 1.4 the extended counts (375). LASzip-compressed point data (LAZ) is
// decoded by laz.cpp into the same records.
namespace floorscan::io::detail {

namespace {

constexpr std::size_t kHeader12 = 227;
constexpr std::size_t kHeader13 = 235;
constexpr std::size_t kHeader14 = 375;
constexpr double kOriginThreshold = 1e4;
constexpr std::size_t kColourProbe = 100000;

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

// The version, sizes and offsets at the start of the header.
void parse_layout(const std::string& path, const char* d, std::size_t size, LasHeader& h) {
    if (size < kHeader12) {
        throw FormatError(
            "io", path, at_byte(size),
            "truncated LAS header (" + std::to_string(size) + " bytes, at least 227 expected)");
    }
    if (std::memcmp(d, "LASF", 4) != 0)
        throw FormatError("io", path, at_byte(0), "no LASF signature");
    const int major = get<std::uint8_t>(d, 24);
    h.minor = get<std::uint8_t>(d, 25);
    if (major != 1 || h.minor > 4) {
        throw FormatError("io", path, at_byte(24),
                          "unsupported LAS version " + std::to_string(major) + "." +
                              std::to_string(h.minor) + " (1.0 to 1.4 expected)");
    }
    h.header_size = get<std::uint16_t>(d, 94);
    const std::size_t min_header = h.minor >= 4 ? kHeader14 : h.minor == 3 ? kHeader13 : kHeader12;
    if (h.header_size < min_header || h.header_size > size) {
        throw FormatError("io", path, at_byte(94),
                          "header size " + std::to_string(h.header_size) +
                              " is invalid for LAS 1." + std::to_string(h.minor) + " (at least " +
                              std::to_string(min_header) + ", file has " + std::to_string(size) +
                              " bytes)");
    }
    h.data_offset = get<std::uint32_t>(d, 96);
    if (h.data_offset < h.header_size || h.data_offset > size) {
        throw FormatError("io", path, at_byte(96),
                          "offset to point data " + std::to_string(h.data_offset) +
                              " lies outside the file (header " + std::to_string(h.header_size) +
                              " bytes, file " + std::to_string(size) + " bytes)");
    }
    h.vlr_count = get<std::uint32_t>(d, 100);
}

// The point format, record length and count.
void parse_points(const std::string& path, const char* d, std::size_t size, LasHeader& h) {
    const auto format_byte = get<std::uint8_t>(d, 104);
    // LAZ marks compression with bit 7 (and, in old writers, bit 6) of the format byte.
    h.compressed = (format_byte & 0xC0) != 0;
    h.format = format_byte & 0x3F;
    if (h.format > 10) {
        throw FormatError(
            "io", path, at_byte(104),
            "unknown point data format " + std::to_string(h.format) + " (0 to 10 expected)");
    }
    if (h.format > 5 && h.minor < 4) {
        throw FormatError("io", path, at_byte(104),
                          "point data format " + std::to_string(h.format) +
                              " needs LAS 1.4, file is 1." + std::to_string(h.minor));
    }
    h.record_length = get<std::uint16_t>(d, 105);
    if (h.record_length < kRecordSize[h.format]) {
        throw FormatError("io", path, at_byte(105),
                          "point record length " + std::to_string(h.record_length) +
                              " is shorter than format " + std::to_string(h.format) + " needs (" +
                              std::to_string(kRecordSize[h.format]) + ")");
    }
    h.count = get<std::uint32_t>(d, 107);
    if (h.minor >= 4) {
        std::uint64_t extended = get<std::uint64_t>(d, 247);
        if (extended != 0) {
            if (h.count != 0 && h.count != extended) {
                throw FormatError("io", path, at_byte(247),
                                  "the legacy point count " + std::to_string(h.count) +
                                      " disagrees with the LAS 1.4 count " +
                                      std::to_string(extended));
            }
            h.count = extended;
        }
    }
    const std::uint64_t available = (size - h.data_offset) / h.record_length;
    if (!h.compressed && h.count > available) {
        throw FormatError("io", path, at_byte(size),
                          "the header declares " + std::to_string(h.count) + " points of " +
                              std::to_string(h.record_length) + " bytes from byte " +
                              std::to_string(h.data_offset) + ", but the file holds only " +
                              std::to_string(available));
    }
}

}  // namespace

std::size_t las_rgb_offset(int format) { return kRgbOffset[format]; }

LasHeader parse_las_header(const std::string& path, const char* d, std::size_t size) {
    LasHeader h;
    parse_layout(path, d, size, h);
    parse_points(path, d, size, h);
    h.scale = Vec3d(get<double>(d, 131), get<double>(d, 139), get<double>(d, 147));
    h.offset = Vec3d(get<double>(d, 155), get<double>(d, 163), get<double>(d, 171));
    if (!h.scale.allFinite() || !h.offset.allFinite() || (h.scale.array() == 0).any()) {
        throw FormatError("io", path, at_byte(131), "invalid scale or offset in the LAS header");
    }
    // Writers use 0.01 to 1e-7 (degrees); a scale far outside collapses every point onto the
    // offset (or spreads them past any building) and is a broken header, not a scan. A negative
    // scale is a mirrored axis (read_las reports it).
    for (int k = 0; k < 3; ++k) {
        const double magnitude = std::abs(h.scale[k]);
        if (magnitude < 1e-12 || magnitude > 1e6) {
            char value[32];
            std::snprintf(value, sizeof value, "%g", h.scale[k]);
            throw FormatError("io", path, at_byte(131 + 8 * static_cast<std::size_t>(k)),
                              std::string("implausible ") + "xyz"[k] + " scale factor " + value +
                                  " (LAS scales are 1e-12 to 1e6)");
        }
    }
    return h;
}

LasPointBuilder::LasPointBuilder(const LasHeader& header, const ReadOptions& options,
                                 PointSink& sink, FileInfo& info)
    : header_(header), options_(options), sink_(sink), info_(info) {
    colours_ = kRgbOffset[header.format] != 0 && options.keep_colors;
    depth_known_ = !colours_;
}

void LasPointBuilder::add(const RecordBlock& block) {
    if (block.count == 0) return;
    if (!started_) {
        // Float positions about a rounded origin keep georeferenced coordinates precise.
        Vec3d origin = Vec3d::Zero();
        for (int k = 0; k < 3; ++k) {
            double first = get<std::int32_t>(block.data, std::size_t{4} * k) * header_.scale[k] +
                           header_.offset[k];
            if (std::abs(first) > kOriginThreshold) origin[k] = std::round(first / 1000.0) * 1000.0;
        }
        shift_ = header_.offset - origin;
        chunk_.origin = origin;
        chunk_.positions.reserve(std::min<std::uint64_t>(
            options_.chunk_points, std::max<std::uint64_t>(header_.count, 1)));
        sink_.begin(info_);
        started_ = true;
    }
    if (depth_known_) {
        convert(block);
        return;
    }
    const std::size_t probe = std::min<std::uint64_t>(header_.count, kColourProbe);
    if (held_.empty() && block.count >= probe) {
        decide_colour_depth(block);
        convert(block);
        return;
    }
    held_layout_ = block;
    held_.insert(held_.end(), block.data, block.data + block.count * block.stride);
    if (held_.size() / block.stride >= probe) release_held();
}

void LasPointBuilder::release_held() {
    RecordBlock held = held_layout_;
    held.data = held_.data();
    held.count = held_.size() / held.stride;
    decide_colour_depth(held);
    convert(held);
    held_.clear();
    held_.shrink_to_fit();
}

void LasPointBuilder::finish() {
    if (!held_.empty()) release_held();
    if (!chunk_.empty()) flush_chunk();
    if (info_.points == 0) {
        throw InputError("io", info_.path, at_byte(header_.data_offset),
                         "the LAS file holds no points");
    }
    sink_.end(info_);
}

void LasPointBuilder::decide_colour_depth(const RecordBlock& block) {
    const std::size_t probe = std::min(block.count, kColourProbe);
    for (std::size_t i = 0; i < probe && !sixteen_bit_; ++i) {
        const char* r = block.data + i * block.stride + block.rgb_offset;
        for (int c = 0; c < 3; ++c)
            sixteen_bit_ = sixteen_bit_ || get<std::uint16_t>(r, std::size_t{2} * c) > 255;
    }
    depth_known_ = true;
}

void LasPointBuilder::convert(const RecordBlock& block) {
    const bool intensity = options_.keep_intensities;
    for (std::size_t i = 0; i < block.count; ++i) {
        const char* r = block.data + i * block.stride;
        chunk_.positions.emplace_back(
            static_cast<float>(get<std::int32_t>(r, 0) * header_.scale.x() + shift_.x()),
            static_cast<float>(get<std::int32_t>(r, 4) * header_.scale.y() + shift_.y()),
            static_cast<float>(get<std::int32_t>(r, 8) * header_.scale.z() + shift_.z()));
        if (intensity) chunk_.intensities.push_back(get<std::uint16_t>(r, 12));
        if (colours_) {
            Rgb8 c;
            for (int k = 0; k < 3; ++k) {
                auto v = get<std::uint16_t>(r, block.rgb_offset + 2 * static_cast<std::size_t>(k));
                c[k] = static_cast<std::uint8_t>(sixteen_bit_ ? v >> 8 : v);
            }
            chunk_.colors.push_back(c);
        }
        if (chunk_.positions.size() >= options_.chunk_points) flush_chunk();
    }
}

void LasPointBuilder::flush_chunk() {
    info_.points += chunk_.size();
    sink_.consume(chunk_);
    chunk_.clear();
}

void read_las(const std::string& path, PointSink& sink, const ReadOptions& options,
              FileInfo& info) {
    MappedFile file(path);
    info.format = Format::kLas;
    const LasHeader header = parse_las_header(path, file.data(), file.size());
    if (header.compressed) info.format = Format::kLaz;
    info.encoding =
        "LAS 1." + std::to_string(header.minor) + " point format " + std::to_string(header.format);
    info.fields = field_names(header.format);
    info.declared_points = header.count;
    // A negative scale runs the coordinates against the integer grid: a mirrored axis (the
    // plan is unmirrored in cloud/), read as the spec says, X * scale + offset.
    for (int k = 0; k < 3; ++k)
        info.mirrored_axes[static_cast<std::size_t>(k)] = header.scale[k] < 0;
    LasPointBuilder builder(header, options, sink, info);
    if (header.compressed) {
        read_laz_points(path, file.data(), file.size(), header, options, builder, info);
    } else {
        RecordBlock all;
        all.data = file.data() + header.data_offset;
        all.count = header.count;
        all.stride = header.record_length;
        all.rgb_offset = kRgbOffset[header.format];
        builder.add(all);
    }
    builder.finish();
}

}  // namespace floorscan::io::detail
