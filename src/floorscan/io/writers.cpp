#include "floorscan/io/writers.h"

#include <lzf.h>

#include <charconv>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "floorscan/core/atomic_file.h"
#include "floorscan/core/error.h"
#include "floorscan/io/binary_io.h"

namespace floorscan::io {

namespace {

void check_consistent(const std::string& path, const PointCloud& cloud) {
    if (!cloud.consistent()) {
        throw UsageError("io", path, "", "point cloud attributes differ in length from positions");
    }
}

// Coordinates far from zero live in `origin`; writing them back as origin + position in float
// would lose the precision the origin exists for, so such clouds get double coordinates.
bool needs_double(const PointCloud& cloud) { return !cloud.origin.isZero(); }

Vec3d coordinates(const PointCloud& cloud, std::size_t i) {
    return cloud.origin + cloud.positions[i].cast<double>();
}

std::uint32_t pack_rgb(const Rgb8& c) {
    return (std::uint32_t{c[0]} << 16) | (std::uint32_t{c[1]} << 8) | std::uint32_t{c[2]};
}

// Shortest text that reads back to the same value (std::to_chars round-trips).
template <typename T>
void append_number(std::string& out, T value) {
    char buf[64];
    auto res = std::to_chars(buf, buf + sizeof buf, value);
    out.append(buf, res.ptr);
}

// The points as text, one line a point: x y z, then the normal, the colour (as `append_color`
// writes point i's) and the intensity where the cloud has them; written in blocks of 1 MiB.
template <class AppendColor>
void write_ascii_points(std::ostream& out, const PointCloud& cloud, bool dbl,
                        AppendColor&& append_color) {
    std::string buf;
    buf.reserve((1u << 20) + 256);
    for (std::size_t i = 0, n = cloud.size(); i < n; ++i) {
        if (dbl) {
            Vec3d p = coordinates(cloud, i);
            for (int k = 0; k < 3; ++k) {
                append_number(buf, p[k]);
                buf += ' ';
            }
        } else {
            for (int k = 0; k < 3; ++k) {
                append_number(buf, cloud.positions[i][k]);
                buf += ' ';
            }
        }
        if (cloud.has_normals()) {
            for (int k = 0; k < 3; ++k) {
                append_number(buf, cloud.normals[i][k]);
                buf += ' ';
            }
        }
        if (cloud.has_colors()) {
            append_color(buf, i);
            buf += ' ';
        }
        if (cloud.has_intensities()) {
            append_number(buf, cloud.intensities[i]);
            buf += ' ';
        }
        buf.back() = '\n';
        if (buf.size() >= (1u << 20)) {
            out.write(buf.data(), static_cast<std::streamsize>(buf.size()));
            buf.clear();
        }
    }
    out.write(buf.data(), static_cast<std::streamsize>(buf.size()));
}

const char* ply_format_name(PlyEncoding encoding) {
    switch (encoding) {
        case PlyEncoding::kBinaryLittleEndian:
            return "binary_little_endian";
        case PlyEncoding::kBinaryBigEndian:
            return "binary_big_endian";
        case PlyEncoding::kAscii:
            break;
    }
    return "ascii";
}

void write_ply_points(std::ostream& out, const PointCloud& cloud, PlyEncoding encoding) {
    const bool dbl = needs_double(cloud);
    const std::size_t n = cloud.size();
    if (encoding == PlyEncoding::kAscii) {
        write_ascii_points(out, cloud, dbl, [&](std::string& buf, std::size_t i) {
            for (int k = 0; k < 3; ++k) {
                if (k) buf += ' ';
                append_number(buf, static_cast<unsigned>(cloud.colors[i][k]));
            }
        });
        return;
    }
    binary::BlockWriter w(out, encoding == PlyEncoding::kBinaryBigEndian);
    for (std::size_t i = 0; i < n; ++i) {
        if (dbl) {
            Vec3d p = coordinates(cloud, i);
            w.put(p.x());
            w.put(p.y());
            w.put(p.z());
        } else {
            w.put(cloud.positions[i].x());
            w.put(cloud.positions[i].y());
            w.put(cloud.positions[i].z());
        }
        if (cloud.has_normals()) {
            w.put(cloud.normals[i].x());
            w.put(cloud.normals[i].y());
            w.put(cloud.normals[i].z());
        }
        if (cloud.has_colors()) w.append(reinterpret_cast<const char*>(cloud.colors[i].data()), 3);
        if (cloud.has_intensities()) w.put(cloud.intensities[i]);
    }
    w.flush();
}

}  // namespace

void write_ply(const std::string& path, const PointCloud& cloud, PlyEncoding encoding) {
    check_consistent(path, cloud);
    const char* coord = needs_double(cloud) ? "double" : "float";
    std::string header = "ply\nformat ";
    header += ply_format_name(encoding);
    header += " 1.0\ncomment written by floorscan\n";
    header += "element vertex " + std::to_string(cloud.size()) + "\n";
    for (const char* axis : {"x", "y", "z"})
        header += std::string("property ") + coord + " " + axis + "\n";
    if (cloud.has_normals()) header += "property float nx\nproperty float ny\nproperty float nz\n";
    if (cloud.has_colors())
        header += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
    if (cloud.has_intensities()) header += "property float intensity\n";
    header += "end_header\n";

    AtomicFile file(path);
    file.stream().write(header.data(), static_cast<std::streamsize>(header.size()));
    write_ply_points(file.stream(), cloud, encoding);
    file.commit();
}

void write_ply_mesh(const std::string& path, const TriangleMesh& mesh, PlyEncoding encoding) {
    const bool colors = !mesh.vertex_colors.empty();
    if (colors && mesh.vertex_colors.size() != mesh.vertices.size()) {
        throw UsageError("io", path, "", "mesh vertex colours differ in length from vertices");
    }
    for (const auto& t : mesh.triangles) {
        for (std::uint32_t v : t) {
            if (v >= mesh.vertices.size()) {
                throw UsageError("io", path, "",
                                 "mesh triangle refers to vertex " + std::to_string(v) + " of " +
                                     std::to_string(mesh.vertices.size()));
            }
        }
    }
    if (mesh.vertices.size() > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max())) {
        throw UsageError("io", path, "", "too many vertices for int32 PLY face indices");
    }
    std::string header = "ply\nformat ";
    header += ply_format_name(encoding);
    header += " 1.0\ncomment written by floorscan\n";
    header += "element vertex " + std::to_string(mesh.vertices.size()) + "\n";
    header += "property float x\nproperty float y\nproperty float z\n";
    if (colors) header += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
    header += "element face " + std::to_string(mesh.triangles.size()) + "\n";
    header += "property list uchar int vertex_indices\nend_header\n";

    AtomicFile file(path);
    auto& out = file.stream();
    out.write(header.data(), static_cast<std::streamsize>(header.size()));
    if (encoding == PlyEncoding::kAscii) {
        std::string buf;
        for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
            for (int k = 0; k < 3; ++k) {
                append_number(buf, mesh.vertices[i][k]);
                buf += ' ';
            }
            if (colors) {
                for (int k = 0; k < 3; ++k) {
                    append_number(buf, static_cast<unsigned>(mesh.vertex_colors[i][k]));
                    buf += ' ';
                }
            }
            buf.back() = '\n';
        }
        for (const auto& t : mesh.triangles) {
            buf += '3';
            for (std::uint32_t v : t) {
                buf += ' ';
                append_number(buf, v);
            }
            buf += '\n';
        }
        out.write(buf.data(), static_cast<std::streamsize>(buf.size()));
    } else {
        binary::BlockWriter w(out, encoding == PlyEncoding::kBinaryBigEndian);
        for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
            w.put(mesh.vertices[i].x());
            w.put(mesh.vertices[i].y());
            w.put(mesh.vertices[i].z());
            if (colors) w.append(reinterpret_cast<const char*>(mesh.vertex_colors[i].data()), 3);
        }
        for (const auto& t : mesh.triangles) {
            w.put(std::uint8_t{3});
            for (std::uint32_t v : t) w.put(static_cast<std::int32_t>(v));
        }
        w.flush();
    }
    file.commit();
}

namespace {

// One PCD field: name, byte size, type letter and a writer of point i's value into `dst`.
struct PcdField {
    const char* name;
    int size;
    char type;
};

std::vector<PcdField> pcd_fields(const PointCloud& cloud) {
    const int coord = needs_double(cloud) ? 8 : 4;
    std::vector<PcdField> fields = {{"x", coord, 'F'}, {"y", coord, 'F'}, {"z", coord, 'F'}};
    if (cloud.has_normals()) {
        fields.push_back({"normal_x", 4, 'F'});
        fields.push_back({"normal_y", 4, 'F'});
        fields.push_back({"normal_z", 4, 'F'});
    }
    // PCL's own PointXYZRGB stores rgb as a float whose bits are 0x00RRGGBB.
    if (cloud.has_colors()) fields.push_back({"rgb", 4, 'F'});
    if (cloud.has_intensities()) fields.push_back({"intensity", 4, 'F'});
    return fields;
}

// Field f of point i as raw little-endian bytes; returns the byte count.
int field_bytes(const PointCloud& cloud, std::size_t f, std::size_t i, bool dbl, char* dst) {
    if (f < 3) {
        if (dbl) {
            double v = coordinates(cloud, i)[static_cast<int>(f)];
            std::memcpy(dst, &v, 8);
            return 8;
        }
        float v = cloud.positions[i][static_cast<int>(f)];
        std::memcpy(dst, &v, 4);
        return 4;
    }
    f -= 3;
    if (cloud.has_normals()) {
        if (f < 3) {
            float v = cloud.normals[i][static_cast<int>(f)];
            std::memcpy(dst, &v, 4);
            return 4;
        }
        f -= 3;
    }
    if (cloud.has_colors()) {
        if (f == 0) {
            std::uint32_t v = pack_rgb(cloud.colors[i]);
            std::memcpy(dst, &v, 4);
            return 4;
        }
        f -= 1;
    }
    float v = cloud.intensities[i];
    std::memcpy(dst, &v, 4);
    return 4;
}

}  // namespace

void write_pcd(const std::string& path, const PointCloud& cloud, PcdEncoding encoding) {
    check_consistent(path, cloud);
    const auto fields = pcd_fields(cloud);
    const bool dbl = needs_double(cloud);
    const std::size_t n = cloud.size();
    std::string header = "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS";
    for (const auto& f : fields) header += std::string(" ") + f.name;
    header += "\nSIZE";
    for (const auto& f : fields) header += " " + std::to_string(f.size);
    header += "\nTYPE";
    for (const auto& f : fields) header += std::string(" ") + f.type;
    header += "\nCOUNT";
    for (std::size_t i = 0; i < fields.size(); ++i) header += " 1";
    header += "\nWIDTH " + std::to_string(n) + "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " +
              std::to_string(n) + "\nDATA ";
    header += encoding == PcdEncoding::kAscii    ? "ascii\n"
              : encoding == PcdEncoding::kBinary ? "binary\n"
                                                 : "binary_compressed\n";

    AtomicFile file(path);
    auto& out = file.stream();
    out.write(header.data(), static_cast<std::streamsize>(header.size()));
    std::size_t point_bytes = 0;
    for (const auto& f : fields) point_bytes += static_cast<std::size_t>(f.size);

    if (encoding == PcdEncoding::kAscii) {
        // PCL writes packed colour as the unsigned integer of its bits in ASCII files.
        write_ascii_points(out, cloud, dbl, [&](std::string& buf, std::size_t i) {
            append_number(buf, pack_rgb(cloud.colors[i]));
        });
    } else if (encoding == PcdEncoding::kBinary) {
        binary::BlockWriter w(out, false);
        char bytes[8];
        for (std::size_t i = 0; i < n; ++i) {
            for (std::size_t f = 0; f < fields.size(); ++f) {
                w.append(bytes, static_cast<std::size_t>(field_bytes(cloud, f, i, dbl, bytes)));
            }
        }
        w.flush();
    } else {
        // binary_compressed: uint32 compressed size, uint32 raw size, then LZF of the fields laid
        // out one after another (all x, then all y, ...), as PCL's writeBinaryCompressed does.
        const std::size_t raw_size = n * point_bytes;
        if (raw_size > std::numeric_limits<std::uint32_t>::max() / 2) {
            throw OutputError("io", path, "", "cloud too large for PCD binary_compressed (4 GiB)");
        }
        std::vector<char> raw(raw_size);
        char* dst = raw.data();
        char bytes[8];
        for (std::size_t f = 0; f < fields.size(); ++f) {
            for (std::size_t i = 0; i < n; ++i) {
                int k = field_bytes(cloud, f, i, dbl, bytes);
                std::memcpy(dst, bytes, static_cast<std::size_t>(k));
                dst += k;
            }
        }
        // LZF expands incompressible input by at most one byte in 32, plus a little.
        std::vector<char> packed(raw_size + raw_size / 16 + 64);
        std::uint32_t packed_size = 0;
        if (raw_size > 0) {
            packed_size = lzf_compress(raw.data(), static_cast<unsigned>(raw_size), packed.data(),
                                       static_cast<unsigned>(packed.size()));
            if (packed_size == 0) throw OutputError("io", path, "", "LZF compression failed");
        }
        std::uint32_t sizes[2] = {packed_size, static_cast<std::uint32_t>(raw_size)};
        out.write(reinterpret_cast<const char*>(sizes), sizeof sizes);
        out.write(packed.data(), static_cast<std::streamsize>(packed_size));
    }
    file.commit();
}

}  // namespace floorscan::io
