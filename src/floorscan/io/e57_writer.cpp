#include "floorscan/io/e57_writer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <pugixml.hpp>
#include <sstream>

#include "floorscan/core/atomic_file.h"
#include "floorscan/core/error.h"
#include "floorscan/io/e57_pages.h"
#include "floorscan/io/e57_xml.h"

namespace floorscan::io {

namespace {

using e57::PageWriter;

constexpr std::size_t kMaxPacket = 65536;
constexpr std::size_t kDataPacketHeader = 6;

// One field of the prototype: its XML description and its values as raw bit patterns.
struct OutField {
    std::string name;
    std::string type;  // "Float" (single) or "Integer" / "ScaledInteger"
    unsigned bits = 32;
    std::int64_t minimum = 0, maximum = 0;  // integers: raw range
    double scale = 1.0;
    double float_minimum = 0.0, float_maximum = 0.0;
    std::function<std::uint64_t(std::size_t)> raw;  // record -> bits to pack (minus minimum)
};

std::uint32_t float_bits(float v) {
    std::uint32_t u;
    std::memcpy(&u, &v, 4);
    return u;
}

std::string real(double v) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return buf;
}

void add_float_field(std::vector<OutField>& fields, const std::string& name,
                     const std::function<float(std::size_t)>& value, std::size_t n) {
    OutField f;
    f.name = name;
    f.type = "Float";
    f.bits = 32;
    float lo = 0.0f, hi = 0.0f;
    for (std::size_t i = 0; i < n; ++i) {
        float v = value(i);
        lo = i == 0 ? v : std::min(lo, v);
        hi = i == 0 ? v : std::max(hi, v);
    }
    f.float_minimum = lo;
    f.float_maximum = hi;
    f.raw = [value](std::size_t i) { return std::uint64_t{float_bits(value(i))}; };
    fields.push_back(std::move(f));
}

// Cartesian coordinates as scaled integers of the fewest bits spanning the scan.
void add_scaled_field(std::vector<OutField>& fields, const std::string& name, const PointCloud& c,
                      int axis, double scale) {
    OutField f;
    f.name = name;
    f.type = "ScaledInteger";
    f.scale = scale;
    auto raw_of = [&c, axis, scale](std::size_t i) {
        return static_cast<std::int64_t>(std::llround(c.positions[i][axis] / scale));
    };
    for (std::size_t i = 0; i < c.size(); ++i) {
        std::int64_t v = raw_of(i);
        f.minimum = i == 0 ? v : std::min(f.minimum, v);
        f.maximum = i == 0 ? v : std::max(f.maximum, v);
    }
    f.bits = e57::bits_for_range(f.minimum, f.maximum);
    const std::int64_t minimum = f.minimum;
    f.raw = [raw_of, minimum](std::size_t i) {
        return static_cast<std::uint64_t>(raw_of(i) - minimum);
    };
    fields.push_back(std::move(f));
}

std::vector<OutField> fields_of(const PointCloud& c, const E57WriteOptions& options) {
    std::vector<OutField> fields;
    static constexpr const char* kAxes[3] = {"cartesianX", "cartesianY", "cartesianZ"};
    for (int k = 0; k < 3; ++k) {
        if (options.coordinates == E57Coordinates::kScaledInteger) {
            add_scaled_field(fields, kAxes[k], c, k, options.scale_m);
        } else {
            add_float_field(
                fields, kAxes[k], [&c, k](std::size_t i) { return c.positions[i][k]; }, c.size());
        }
    }
    if (c.has_intensities()) {
        add_float_field(
            fields, "intensity", [&c](std::size_t i) { return c.intensities[i]; }, c.size());
    }
    static constexpr const char* kColors[3] = {"colorRed", "colorGreen", "colorBlue"};
    for (int k = 0; k < 3 && c.has_colors(); ++k) {
        OutField f;
        f.name = kColors[k];
        f.type = "Integer";
        f.bits = 8;
        f.maximum = 255;
        f.raw = [&c, k](std::size_t i) { return std::uint64_t{c.colors[i][k]}; };
        fields.push_back(std::move(f));
    }
    static constexpr const char* kNormals[3] = {"nor:normalX", "nor:normalY", "nor:normalZ"};
    for (int k = 0; k < 3 && c.has_normals(); ++k) {
        add_float_field(
            fields, kNormals[k], [&c, k](std::size_t i) { return c.normals[i][k]; }, c.size());
    }
    return fields;
}

// Records per data packet: a multiple of 64, so every bytestream of a full packet ends on a
// 64-bit word boundary (readers that restart words per packet and those that do not agree).
std::size_t records_per_packet(const std::vector<OutField>& fields) {
    std::size_t bits = 0;
    for (const auto& f : fields) bits += f.bits;
    const std::size_t payload = kMaxPacket - 4 - kDataPacketHeader - 2 * fields.size();
    if (bits == 0) return std::size_t{64} * 1024;
    return std::max<std::size_t>(64, payload * 8 / bits / 64 * 64);
}

std::size_t packet_length(const std::vector<OutField>& fields, std::size_t records) {
    std::size_t n = kDataPacketHeader + 2 * fields.size();
    for (const auto& f : fields) n += (records * f.bits + 7) / 8;
    return (n + 3) / 4 * 4;
}

// Packs `n` values of `bits` bits, least significant bit first (ASTM E2807, 9.7 bit-pack codec).
void pack(const OutField& f, std::size_t first, std::size_t n, std::vector<std::uint8_t>& out) {
    const std::size_t bytes = (n * f.bits + 7) / 8;
    out.assign(bytes + 9, 0);
    std::uint64_t bit = 0;
    for (std::size_t i = 0; i < n; ++i, bit += f.bits) {
        const std::uint64_t v = f.raw(first + i);
        std::uint8_t* p = out.data() + (bit >> 3);
        const unsigned s = static_cast<unsigned>(bit & 7);
        std::uint64_t w;
        std::memcpy(&w, p, 8);
        w |= v << s;
        std::memcpy(p, &w, 8);
        if (s != 0 && f.bits + s > 64) p[8] |= static_cast<std::uint8_t>(v >> (64 - s));
    }
    out.resize(bytes);
}

// Writes the compressed vector section of one scan; returns its physical offset.
std::uint64_t write_section(PageWriter& w, const std::vector<OutField>& fields, std::size_t n) {
    w.pad_to(4);
    const std::uint64_t start = w.logical_position();
    const std::size_t per_packet = records_per_packet(fields);
    std::uint64_t length = 32;
    for (std::size_t done = 0; done < n; done += per_packet) {
        length += packet_length(fields, std::min(per_packet, n - done));
    }
    char header[32] = {};
    header[0] = 1;  // compressed vector section
    const std::uint64_t data_physical = e57::logical_to_physical(start + 32);
    std::memcpy(header + 8, &length, 8);
    std::memcpy(header + 16, &data_physical, 8);
    w.write(header, sizeof header);
    std::vector<std::uint8_t> packet, stream;
    for (std::size_t done = 0; done < n; done += per_packet) {
        const std::size_t m = std::min(per_packet, n - done);
        const std::size_t total = packet_length(fields, m);
        packet.assign(kDataPacketHeader + 2 * fields.size(), 0);
        packet[0] = 1;  // data packet
        const auto minus1 = static_cast<std::uint16_t>(total - 1);
        const auto count = static_cast<std::uint16_t>(fields.size());
        std::memcpy(packet.data() + 2, &minus1, 2);
        std::memcpy(packet.data() + 4, &count, 2);
        for (std::size_t k = 0; k < fields.size(); ++k) {
            pack(fields[k], done, m, stream);
            const auto len = static_cast<std::uint16_t>(stream.size());
            std::memcpy(packet.data() + kDataPacketHeader + 2 * k, &len, 2);
            packet.insert(packet.end(), stream.begin(), stream.end());
        }
        packet.resize(total, 0);
        w.write(packet.data(), packet.size());
    }
    return e57::logical_to_physical(start);
}

// A GUID-shaped identifier derived from the content (FNV-1a of `seed`, then a 64-bit mix), so
// equal inputs give equal files.
std::string content_guid(const std::string& seed) {
    std::uint64_t h = 1469598103934665603ull;
    for (char ch : seed) h = (h ^ static_cast<unsigned char>(ch)) * 1099511628211ull;
    auto mix = [](std::uint64_t x) {
        x ^= x >> 33;
        x *= 0xff51afd7ed558ccdull;
        x ^= x >> 33;
        x *= 0xc4ceb9fe1a85ec53ull;
        return x ^ (x >> 33);
    };
    const std::uint64_t a = mix(h), b = mix(h + 0x9E3779B97F4A7C15ull);
    char buf[48];
    std::snprintf(buf, sizeof buf, "{%08x-%04x-%04x-%04x-%012llx}", static_cast<unsigned>(a >> 32),
                  static_cast<unsigned>(a >> 16) & 0xFFFF, static_cast<unsigned>(a) & 0xFFFF,
                  static_cast<unsigned>(b >> 48),
                  static_cast<unsigned long long>(b & 0xFFFFFFFFFFFFull));
    return buf;
}

pugi::xml_node child(pugi::xml_node parent, const char* name, const char* type) {
    pugi::xml_node n = parent.append_child(name);
    n.append_attribute("type") = type;
    return n;
}
void child_float(pugi::xml_node parent, const char* name, double v) {
    child(parent, name, "Float").text().set(real(v).c_str());
}
void child_integer(pugi::xml_node parent, const char* name, long long v) {
    child(parent, name, "Integer").text().set(std::to_string(v).c_str());
}
void child_string(pugi::xml_node parent, const char* name, const std::string& v) {
    child(parent, name, "String").append_child(pugi::node_cdata).set_value(v.c_str());
}

void xml_prototype(pugi::xml_node points, const std::vector<OutField>& fields) {
    pugi::xml_node proto = child(points, "prototype", "Structure");
    for (const auto& f : fields) {
        pugi::xml_node n = child(proto, f.name.c_str(), f.type.c_str());
        if (f.type == "Float") {
            n.append_attribute("precision") = "single";
            n.append_attribute("minimum") = real(f.float_minimum).c_str();
            n.append_attribute("maximum") = real(f.float_maximum).c_str();
        } else {
            n.append_attribute("minimum") = std::to_string(f.minimum).c_str();
            n.append_attribute("maximum") = std::to_string(f.maximum).c_str();
            if (f.type == "ScaledInteger") n.append_attribute("scale") = real(f.scale).c_str();
        }
    }
    child(points, "codecs", "Vector").append_attribute("allowHeterogeneousChildren") = "1";
}

struct WrittenScan {
    const E57ScanToWrite* scan;
    std::vector<OutField> fields;
    std::uint64_t section_physical = 0;
};

void xml_scan(pugi::xml_node data3d, const WrittenScan& w, std::size_t index) {
    const PointCloud& c = *w.scan->cloud;
    pugi::xml_node s = child(data3d, "vectorChild", "Structure");
    child_string(s, "guid",
                 content_guid("scan " + std::to_string(index) + " " + w.scan->name + " " +
                              std::to_string(c.size())));
    child_string(s, "name", w.scan->name);
    // The cloud's origin joins the pose: file = R (origin + position) + t.
    const Eigen::Quaterniond q = w.scan->rotation.normalized();
    const Eigen::Vector3d t = w.scan->translation + q * c.origin;
    pugi::xml_node pose = child(s, "pose", "Structure");
    pugi::xml_node rot = child(pose, "rotation", "Structure");
    child_float(rot, "w", q.w());
    child_float(rot, "x", q.x());
    child_float(rot, "y", q.y());
    child_float(rot, "z", q.z());
    pugi::xml_node tr = child(pose, "translation", "Structure");
    child_float(tr, "x", t.x());
    child_float(tr, "y", t.y());
    child_float(tr, "z", t.z());
    if (c.has_colors()) {
        pugi::xml_node limits = child(s, "colorLimits", "Structure");
        for (const char* name : {"colorRedMinimum", "colorGreenMinimum", "colorBlueMinimum"})
            child_integer(limits, name, 0);
        for (const char* name : {"colorRedMaximum", "colorGreenMaximum", "colorBlueMaximum"})
            child_integer(limits, name, 255);
    }
    pugi::xml_node points = child(s, "points", "CompressedVector");
    points.append_attribute("fileOffset") = std::to_string(w.section_physical).c_str();
    points.append_attribute("recordCount") = std::to_string(c.size()).c_str();
    xml_prototype(points, w.fields);
}

std::string xml_text(const std::vector<WrittenScan>& written) {
    pugi::xml_document doc;
    pugi::xml_node decl = doc.append_child(pugi::node_declaration);
    decl.append_attribute("version") = "1.0";
    decl.append_attribute("encoding") = "UTF-8";
    pugi::xml_node root = child(doc, "e57Root", "Structure");
    root.append_attribute("xmlns") = "http://www.astm.org/COMMIT/E57/2010-e57-v1.0";
    root.append_attribute("xmlns:nor") = "http://www.libe57.org/E57_NOR_surface_normals.txt";
    child_string(root, "formatName", "ASTM E57 3D Imaging Data File");
    std::string seed = "file";
    for (const auto& w : written) seed += " " + std::to_string(w.scan->cloud->size());
    child_string(root, "guid", content_guid(seed));
    child_integer(root, "versionMajor", 1);
    child_integer(root, "versionMinor", 0);
    child_string(root, "e57LibraryVersion", "floorscan");
    child_string(root, "coordinateMetadata", "");
    pugi::xml_node data3d = child(root, "data3D", "Vector");
    data3d.append_attribute("allowHeterogeneousChildren") = "1";
    for (std::size_t i = 0; i < written.size(); ++i) xml_scan(data3d, written[i], i);
    child(root, "images2D", "Vector").append_attribute("allowHeterogeneousChildren") = "1";
    std::ostringstream out;
    doc.save(out, "  ", pugi::format_default, pugi::encoding_utf8);
    return out.str();
}

}  // namespace

void E57WriteOptions::validate() const {
    if (!(scale_m > 0) || !std::isfinite(scale_m))
        throw UsageError("io", "", "", "the E57 scaled-integer resolution must be positive");
}

void write_e57(const std::string& path, const std::vector<E57ScanToWrite>& scans,
               const E57WriteOptions& options) {
    options.validate();
    AtomicFile file(path);
    PageWriter w(file.stream());
    const char zeros[e57::kFileHeaderSize] = {};
    w.write(zeros, sizeof zeros);  // the file header, written by finish()
    std::vector<WrittenScan> written;
    for (const auto& scan : scans) {
        if (!scan.cloud) throw UsageError("io", path, "", "an E57 scan without a cloud");
        WrittenScan ws{&scan, fields_of(*scan.cloud, options), 0};
        ws.section_physical = write_section(w, ws.fields, scan.cloud->size());
        written.push_back(std::move(ws));
    }
    w.pad_to(4);
    const std::string xml = xml_text(written);
    const std::uint64_t xml_physical = e57::logical_to_physical(w.logical_position());
    w.write(xml.data(), xml.size());
    char header[e57::kFileHeaderSize] = {};
    std::copy_n("ASTM-E57", 8, header);  // the signature, without a NUL
    const std::uint32_t major = 1, minor = 0;
    const std::uint64_t physical_length = w.final_physical_length(), xml_length = xml.size();
    const std::uint64_t page_size = e57::kPageSize;
    std::memcpy(header + 8, &major, 4);
    std::memcpy(header + 12, &minor, 4);
    std::memcpy(header + 16, &physical_length, 8);
    std::memcpy(header + 24, &xml_physical, 8);
    std::memcpy(header + 32, &xml_length, 8);
    std::memcpy(header + 40, &page_size, 8);
    w.finish(header);
    file.commit();
}

void write_e57(const std::string& path, const PointCloud& cloud, const E57WriteOptions& options) {
    E57ScanToWrite scan;
    scan.cloud = &cloud;
    write_e57(path, {scan}, options);
}

}  // namespace floorscan::io
