#include "floorscan/io/laz.h"

#include <cstring>

#include "floorscan/core/error.h"

// The LASzip VLR and chunk table, as LASzip's laszip.cpp (LASzip::unpack) and lasreadpoint.cpp
// (read_chunk_table) lay them out.
namespace floorscan::io::detail {

namespace {

constexpr std::size_t kVlrHeader = 54;
constexpr std::uint16_t kLaszipRecord = 22204;
constexpr std::uint32_t kVariableChunks = 0xFFFFFFFFu;
// A chunk that claims more points per byte than this is corrupt: even a run of identical points
// costs LASzip about 1/100 bit each, and no scan is such a run.
constexpr std::uint64_t kMaxPointsPerByte = 256;

template <typename T>
T get(const char* base, std::size_t offset) {
    T v;
    std::memcpy(&v, base + offset, sizeof v);
    return v;
}

const char* item_name(std::uint16_t type) {
    static constexpr const char* kNames[] = {"BYTE",     "SHORT",        "INT",     "LONG",
                                             "FLOAT",    "DOUBLE",       "POINT10", "GPSTIME11",
                                             "RGB12",    "WAVEPACKET13", "POINT14", "RGB14",
                                             "RGBNIR14", "WAVEPACKET14", "BYTE14"};
    return type < 15 ? kNames[type] : "unknown";
}

struct Item {
    std::uint16_t type, size, version;
};

std::string item_text(const Item& it) {
    return std::string(item_name(it.type)) + " (type " + std::to_string(it.type) + ", " +
           std::to_string(it.size) + " bytes, version " + std::to_string(it.version) + ")";
}

// Checks the items against the point format and fills the layout; returns an empty string or
// why the items cannot be decoded.
std::string layout_items(const std::vector<Item>& items, std::uint16_t compressor,
                         laz::PointLayout& layout) {
    using namespace laz;
    layout.layered = compressor == 3;
    const std::uint16_t point = layout.layered ? kItemPoint14 : kItemPoint10;
    const std::uint16_t version = layout.layered ? 3 : 2;
    layout.version = version;
    if (items.empty() || items[0].type != point) {
        return std::string("the first item is ") +
               (items.empty() ? "missing" : item_text(items[0])) + ", " + item_name(point) +
               " expected for compressor " + std::to_string(compressor);
    }
    std::size_t i = 1;
    auto next_is = [&](std::uint16_t type) { return i < items.size() && items[i].type == type; };
    if (!layout.layered && next_is(kItemGpsTime11)) {
        layout.gps_time = true;
        ++i;
    }
    if (next_is(layout.layered ? kItemRgb14 : kItemRgb12) ||
        (layout.layered && next_is(kItemRgbNir14))) {
        layout.rgb = true;
        layout.nir = items[i].type == kItemRgbNir14;
        ++i;
    }
    if (next_is(kItemWavepacket13) || next_is(kItemWavepacket14)) {
        return item_text(items[i]) + ": wave packets are not supported";
    }
    if (next_is(layout.layered ? kItemByte14 : kItemByte)) {
        layout.extra_bytes = items[i].size;
        ++i;
    }
    if (i < items.size()) return "unexpected item " + item_text(items[i]);
    static constexpr std::uint16_t kSizes[15] = {0, 2, 4, 8, 4, 8, 20, 8, 6, 29, 30, 6, 8, 29, 0};
    for (const Item& it : items) {
        if (it.version != version) {
            const bool old = it.version < version && !layout.layered;
            return item_text(it) + ": version " + std::to_string(version) + " expected" +
                   (old ? " (version 1 items are written by LASzip 1.x)" : "");
        }
        const bool sized = it.type == kItemByte || it.type == kItemByte14;
        if (sized ? it.size == 0 : it.size != kSizes[it.type])
            return "bad size of " + item_text(it);
        layout.point_size += it.size;
    }
    return "";
}

// The items of each point data format: formats 0-5 as compressor 2, 6-10 as compressor 3.
std::string check_format(const laz::PointLayout& layout, int format) {
    static constexpr bool kGps[11] = {false, true, false, true, true, true,
                                      true,  true, true,  true, true};
    static constexpr bool kRgb[11] = {false, false, true, true,  false, true,
                                      false, true,  true, false, true};
    const bool layered_format = format >= 6;
    if (layout.layered != layered_format) {
        return std::string(layout.layered ? "POINT14" : "POINT10") + " items for point format " +
               std::to_string(format);
    }
    const bool gps = layout.layered || layout.gps_time;
    if (gps != kGps[format] || layout.rgb != kRgb[format] ||
        layout.nir != (format == 8 || format == 10)) {
        return "the items do not match point format " + std::to_string(format);
    }
    return "";
}

std::string compressor_name(std::uint16_t c) {
    switch (c) {
        case 0:
            return "none (compressor 0)";
        case 1:
            return "pointwise (compressor 1)";
        case 2:
            return "pointwise chunked (compressor 2)";
        case 3:
            return "layered chunked (compressor 3)";
        default:
            return "unknown compressor " + std::to_string(c);
    }
}

// The offset of the LASzip VLR's payload and its length.
std::pair<std::size_t, std::size_t> find_vlr(const std::string& path, const char* d,
                                             const LasHeader& header) {
    std::size_t pos = header.header_size;
    for (std::uint32_t v = 0; v < header.vlr_count; ++v) {
        if (pos + kVlrHeader > header.data_offset) {
            throw FormatError("io", path, at_byte(pos),
                              "VLR " + std::to_string(v + 1) + " of " +
                                  std::to_string(header.vlr_count) + " runs into the point data");
        }
        const std::size_t length = get<std::uint16_t>(d, pos + 20);
        const std::size_t payload = pos + kVlrHeader;
        if (payload + length > header.data_offset) {
            throw FormatError("io", path, at_byte(pos + 20),
                              "VLR " + std::to_string(v + 1) + " of " + std::to_string(length) +
                                  " bytes runs into the point data");
        }
        if (std::memcmp(d + pos + 2, "laszip encoded", 15) == 0 &&
            get<std::uint16_t>(d, pos + 18) == kLaszipRecord) {
            return {payload, length};
        }
        pos = payload + length;
    }
    throw FormatError("io", path, at_byte(104),
                      "the point format byte marks LAZ compression, but there is no LASzip VLR "
                      "(user \"laszip encoded\", record 22204)");
}

}  // namespace

std::string LaszipVlr::describe() const {
    std::string s = "LASzip " + std::to_string(version_major) + "." +
                    std::to_string(version_minor) + "r" + std::to_string(version_revision) + ", " +
                    compressor_name(compressor) + ", ";
    s += chunk_size == kVariableChunks ? std::string("variable chunks")
                                       : std::to_string(chunk_size) + "-point chunks";
    return s;
}

LaszipVlr parse_laszip_vlr(const std::string& path, const char* d, std::size_t,
                           const LasHeader& header) {
    const auto [at, length] = find_vlr(path, d, header);
    if (length < 34) {
        throw FormatError(
            "io", path, at_byte(at),
            "the LASzip VLR has " + std::to_string(length) + " bytes, at least 34 expected");
    }
    LaszipVlr vlr;
    vlr.compressor = get<std::uint16_t>(d, at);
    const auto coder = get<std::uint16_t>(d, at + 2);
    vlr.version_major = get<std::uint8_t>(d, at + 4);
    vlr.version_minor = get<std::uint8_t>(d, at + 5);
    vlr.version_revision = get<std::uint16_t>(d, at + 6);
    vlr.chunk_size = get<std::uint32_t>(d, at + 12);
    const std::size_t num_items = get<std::uint16_t>(d, at + 32);
    const std::string version =
        "LASzip " + std::to_string(vlr.version_major) + "." + std::to_string(vlr.version_minor);
    if (vlr.compressor != 2 && vlr.compressor != 3) {
        throw FormatError("io", path, at_byte(at),
                          version + " " + compressor_name(vlr.compressor) +
                              " is not supported (compressors 2 and 3, as LASzip 2 and later "
                              "write, are)");
    }
    if (coder != 0) {
        throw FormatError("io", path, at_byte(at + 2),
                          "LASzip coder " + std::to_string(coder) +
                              " is not supported (0, "
                              "arithmetic, is)");
    }
    if (vlr.chunk_size == 0) {
        throw FormatError("io", path, at_byte(at + 12), "the LASzip chunk size is 0");
    }
    if (length < 34 + 6 * num_items) {
        throw FormatError("io", path, at_byte(at + 32),
                          "the LASzip VLR lists " + std::to_string(num_items) + " items in " +
                              std::to_string(length) + " bytes");
    }
    std::vector<Item> items;
    for (std::size_t i = 0; i < num_items; ++i) {
        const std::size_t p = at + 34 + 6 * i;
        items.push_back(
            {get<std::uint16_t>(d, p), get<std::uint16_t>(d, p + 2), get<std::uint16_t>(d, p + 4)});
    }
    std::string why = layout_items(items, vlr.compressor, vlr.layout);
    if (why.empty()) why = check_format(vlr.layout, header.format);
    if (why.empty() && vlr.layout.point_size != header.record_length) {
        why = "the items hold " + std::to_string(vlr.layout.point_size) +
              " bytes, the point record " + std::to_string(header.record_length);
    }
    if (!why.empty()) {
        throw FormatError("io", path, at_byte(at + 34),
                          version + " " + compressor_name(vlr.compressor) + ": " + why);
    }
    return vlr;
}

namespace {

// The chunk table's offset: the 8 bytes at the start of the point data, or, when they are -1
// (a writer that could not seek back), the last 8 bytes of the file.
std::uint64_t chunk_table_offset(const std::string& path, const char* d, std::size_t size,
                                 const LasHeader& header) {
    const std::size_t at = header.data_offset;
    if (at + 8 > size) {
        throw FormatError("io", path, at_byte(at),
                          "the LAZ point data ends before the chunk table offset");
    }
    std::int64_t offset = get<std::int64_t>(d, at);
    std::size_t read_at = at;
    if (offset == -1 && size >= 8) {
        read_at = size - 8;
        offset = get<std::int64_t>(d, read_at);
    }
    if (offset == static_cast<std::int64_t>(at)) {
        throw FormatError("io", path, at_byte(at),
                          "the LAZ file has no chunk table (its writer was interrupted)");
    }
    if (offset < static_cast<std::int64_t>(at + 8) ||
        static_cast<std::uint64_t>(offset) + 8 > size) {
        throw FormatError("io", path, at_byte(read_at),
                          "the chunk table offset " + std::to_string(offset) +
                              " lies outside the point data (bytes " + std::to_string(at + 8) +
                              " to " + std::to_string(size) + ")");
    }
    return static_cast<std::uint64_t>(offset);
}

}  // namespace

namespace {
void decode_chunk_entries(const std::string& path, laz::ArithmeticDecoder& dec,
                          laz::IntegerDecoder& ic, std::uint64_t table, std::uint64_t start,
                          const LasHeader& header, const LaszipVlr& vlr,
                          std::vector<LazChunk>& chunks) {
    const bool variable = vlr.chunk_size == kVariableChunks;
    const auto n = static_cast<std::uint32_t>(chunks.size());
    std::uint32_t prev_points = 0, prev_bytes = 0;
    std::uint64_t offset = start, remaining = header.count;
    for (std::uint32_t i = 0; i < n; ++i) {
        LazChunk& c = chunks[i];
        if (variable) {
            prev_points = static_cast<std::uint32_t>(
                ic.decompress(dec, static_cast<std::int32_t>(prev_points), 0));
            c.points = prev_points;
        } else {
            c.points =
                static_cast<std::uint32_t>(std::min<std::uint64_t>(vlr.chunk_size, remaining));
        }
        prev_bytes = static_cast<std::uint32_t>(
            ic.decompress(dec, static_cast<std::int32_t>(prev_bytes), 1));
        c.bytes = prev_bytes;
        c.offset = offset;
        offset += c.bytes;
        const std::string which = "chunk " + std::to_string(i + 1) + " of " + std::to_string(n);
        if (offset > table) {
            throw FormatError("io", path, at_byte(c.offset),
                              which + " (" + std::to_string(c.bytes) +
                                  " bytes) runs past the chunk table at byte " +
                                  std::to_string(table));
        }
        if (c.points > remaining) {
            throw FormatError("io", path, at_byte(table),
                              which + " holds " + std::to_string(c.points) +
                                  " points, more than the header's " +
                                  std::to_string(header.count) + " leave");
        }
        if (c.points > 1 + kMaxPointsPerByte * c.bytes) {
            throw FormatError("io", path, at_byte(c.offset),
                              which + " claims " + std::to_string(c.points) + " points in " +
                                  std::to_string(c.bytes) + " bytes");
        }
        remaining -= c.points;
    }
    if (remaining != 0) {
        throw FormatError("io", path, at_byte(table),
                          "the chunk table holds " + std::to_string(header.count - remaining) +
                              " points, the header declares " + std::to_string(header.count));
    }
}
}  // namespace

std::vector<LazChunk> read_chunk_table(const std::string& path, const char* d, std::size_t size,
                                       const LasHeader& header, const LaszipVlr& vlr) {
    const std::uint64_t table = chunk_table_offset(path, d, size, header);
    const std::uint64_t start = header.data_offset + 8;
    if (get<std::uint32_t>(d, table) != 0) {
        throw FormatError("io", path, at_byte(table),
                          "chunk table version " + std::to_string(get<std::uint32_t>(d, table)) +
                              " (0 expected)");
    }
    const std::uint32_t n = get<std::uint32_t>(d, table + 4);
    // Every chunk holds at least its first point raw.
    const std::uint64_t most = (table - start) / vlr.layout.point_size;
    if (n > most || (n == 0 && header.count > 0)) {
        throw FormatError("io", path, at_byte(table + 4),
                          "the chunk table lists " + std::to_string(n) + " chunks; " +
                              std::to_string(table - start) + " bytes of point data hold 1 to " +
                              std::to_string(most));
    }
    std::vector<LazChunk> chunks(n);
    laz::ArithmeticDecoder dec;
    dec.init(laz::ByteInput(reinterpret_cast<const std::uint8_t*>(d) + table + 8,
                            reinterpret_cast<const std::uint8_t*>(d) + size, table + 8));
    laz::IntegerDecoder ic(32, 2);
    try {
        decode_chunk_entries(path, dec, ic, table, start, header, vlr, chunks);
    } catch (const laz::DecodeError& e) {
        throw FormatError("io", path, at_byte(e.offset()), std::string("chunk table: ") + e.what());
    }
    return chunks;
}

}  // namespace floorscan::io::detail
