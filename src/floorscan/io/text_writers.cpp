#include "floorscan/io/text_writers.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>

#include "floorscan/core/atomic_file.h"
#include "floorscan/core/error.h"

namespace floorscan::io {

namespace {

// Collects text in a buffer and flushes it to the stream in large blocks.
class TextOut {
public:
    explicit TextOut(std::ostream& out) : out_(out) { buf_.reserve(kBlock + 256); }
    ~TextOut() { flush(); }
    void number(float v) {
        char tmp[32];
        auto r = std::to_chars(tmp, tmp + sizeof tmp, v);
        buf_.append(tmp, r.ptr);
    }
    void number(double v) {
        char tmp[32];
        auto r = std::to_chars(tmp, tmp + sizeof tmp, v);
        buf_.append(tmp, r.ptr);
    }
    void integer(long long v) {
        char tmp[24];
        auto r = std::to_chars(tmp, tmp + sizeof tmp, v);
        buf_.append(tmp, r.ptr);
    }
    void text(const char* s) { buf_.append(s); }
    void ch(char c) { buf_.push_back(c); }
    void end_line() {
        buf_.push_back('\n');
        if (buf_.size() >= kBlock) flush();
    }
    void flush() {
        out_.write(buf_.data(), static_cast<std::streamsize>(buf_.size()));
        buf_.clear();
    }

private:
    static constexpr std::size_t kBlock = 1 << 20;
    std::ostream& out_;
    std::string buf_;
};

void check_cloud(const std::string& path, const PointCloud& cloud) {
    if (!cloud.consistent()) {
        throw UsageError("io", path, "", "point cloud attributes differ in length from positions");
    }
}

template <typename T>
void put(std::string& out, T value) {
    char bytes[sizeof(T)];
    std::memcpy(bytes, &value, sizeof(T));
    out.append(bytes, sizeof(T));
}

void put_text(std::string& out, const char* text, std::size_t width) {
    std::string field(width, '\0');
    std::memcpy(field.data(), text, std::min(width, std::strlen(text)));
    out += field;
}

}  // namespace

void write_xyz(const std::string& path, const PointCloud& cloud, char delimiter, bool header) {
    check_cloud(path, cloud);
    AtomicFile file(path);
    {
        TextOut out(file.stream());
        if (header) {
            const char* names[] = {"x", "y", "z"};
            for (int k = 0; k < 3; ++k) {
                if (k) out.ch(delimiter);
                out.text(names[k]);
            }
            if (cloud.has_intensities()) {
                out.ch(delimiter);
                out.text("intensity");
            }
            for (const char* name : {"r", "g", "b"}) {
                if (!cloud.has_colors()) break;
                out.ch(delimiter);
                out.text(name);
            }
            for (const char* name : {"nx", "ny", "nz"}) {
                if (!cloud.has_normals()) break;
                out.ch(delimiter);
                out.text(name);
            }
            out.end_line();
        }
        for (std::size_t i = 0; i < cloud.size(); ++i) {
            for (int k = 0; k < 3; ++k) {
                if (k) out.ch(delimiter);
                // Without an origin the float is printed in its own shortest form (0.1, not
                // 0.10000000149011612).
                if (cloud.origin[k] == 0.0) {
                    out.number(cloud.positions[i][k]);
                } else {
                    out.number(cloud.origin[k] + static_cast<double>(cloud.positions[i][k]));
                }
            }
            if (cloud.has_intensities()) {
                out.ch(delimiter);
                out.number(cloud.intensities[i]);
            }
            if (cloud.has_colors()) {
                for (int k = 0; k < 3; ++k) {
                    out.ch(delimiter);
                    out.integer(cloud.colors[i][k]);
                }
            }
            if (cloud.has_normals()) {
                for (int k = 0; k < 3; ++k) {
                    out.ch(delimiter);
                    out.number(cloud.normals[i][k]);
                }
            }
            out.end_line();
        }
    }
    file.commit();
}

void write_las(const std::string& path, const PointCloud& cloud) {
    check_cloud(path, cloud);
    if (cloud.size() > std::numeric_limits<std::uint32_t>::max()) {
        throw UsageError("io", path, "", "too many points for LAS 1.2 (at most 2^32 - 1)");
    }
    constexpr double kScale = 1e-4;
    const bool colors = cloud.has_colors();
    const std::uint8_t format = colors ? 2 : 0;
    const std::uint16_t record = colors ? 26 : 20;
    Bounds3 b = bounds_of(cloud);
    Vec3d offset = b.valid() ? b.min : Vec3d::Zero();
    Vec3d lo = b.valid() ? b.min : Vec3d::Zero();
    Vec3d hi = b.valid() ? b.max : Vec3d::Zero();
    if ((hi - offset).maxCoeff() / kScale > std::numeric_limits<std::int32_t>::max()) {
        throw UsageError("io", path, "", "cloud too large for LAS at 0.1 mm resolution");
    }
    // LAS 1.2 public header block, 227 bytes (ASPRS LAS 1.2 spec, table 4).
    std::string h;
    h.reserve(227);
    h += "LASF";
    put<std::uint16_t>(h, 0);  // file source id
    put<std::uint16_t>(h, 0);  // global encoding
    h.append(16, '\0');        // project GUID
    put<std::uint8_t>(h, 1);
    put<std::uint8_t>(h, 2);
    put_text(h, "floorscan", 32);
    put_text(h, "floorscan write_las", 32);
    put<std::uint16_t>(h, 1);
    put<std::uint16_t>(h, 2026);
    put<std::uint16_t>(h, 227);
    put<std::uint32_t>(h, 227);  // offset to point data: no VLRs
    put<std::uint32_t>(h, 0);
    put<std::uint8_t>(h, format);
    put<std::uint16_t>(h, record);
    put<std::uint32_t>(h, static_cast<std::uint32_t>(cloud.size()));
    put<std::uint32_t>(h, static_cast<std::uint32_t>(cloud.size()));  // all first returns
    for (int k = 0; k < 4; ++k) put<std::uint32_t>(h, 0);
    for (int k = 0; k < 3; ++k) put<double>(h, kScale);
    for (int k = 0; k < 3; ++k) put<double>(h, offset[k]);
    for (int k = 0; k < 3; ++k) {
        put<double>(h, hi[k]);
        put<double>(h, lo[k]);
    }
    AtomicFile file(path);
    file.stream().write(h.data(), static_cast<std::streamsize>(h.size()));
    std::string buf;
    buf.reserve(std::size_t{record} * 65536);
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        for (int k = 0; k < 3; ++k) {
            double v = cloud.origin[k] + static_cast<double>(cloud.positions[i][k]) - offset[k];
            put<std::int32_t>(buf, static_cast<std::int32_t>(std::llround(v / kScale)));
        }
        float in = cloud.has_intensities() ? cloud.intensities[i] : 0.0f;
        double clamped = std::isfinite(in) ? std::clamp<double>(in, 0.0, 65535.0) : 0.0;
        put<std::uint16_t>(buf, static_cast<std::uint16_t>(std::lround(clamped)));
        put<std::uint8_t>(buf, 0x09);  // return 1 of 1
        put<std::uint8_t>(buf, 0);     // classification: never classified
        put<std::int8_t>(buf, 0);
        put<std::uint8_t>(buf, 0);
        put<std::uint16_t>(buf, 0);
        if (colors) {
            for (int k = 0; k < 3; ++k) {
                put<std::uint16_t>(buf, static_cast<std::uint16_t>(cloud.colors[i][k] * 257));
            }
        }
        if (buf.size() >= std::size_t{record} * 65536) {
            file.stream().write(buf.data(), static_cast<std::streamsize>(buf.size()));
            buf.clear();
        }
    }
    file.stream().write(buf.data(), static_cast<std::streamsize>(buf.size()));
    file.commit();
}

void write_obj(const std::string& path, const TriangleMesh& mesh) {
    bool colors = !mesh.vertex_colors.empty();
    if (colors && mesh.vertex_colors.size() != mesh.vertices.size()) {
        throw UsageError("io", path, "", "mesh vertex colours differ in count from vertices");
    }
    for (const auto& t : mesh.triangles) {
        for (auto v : t) {
            if (v >= mesh.vertices.size()) {
                throw UsageError("io", path, "", "mesh triangle index out of range");
            }
        }
    }
    AtomicFile file(path);
    {
        TextOut out(file.stream());
        out.text("# floorscan write_obj");
        out.end_line();
        for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
            out.text("v");
            for (int k = 0; k < 3; ++k) {
                out.ch(' ');
                out.number(mesh.vertices[i][k]);
            }
            if (colors) {
                for (int k = 0; k < 3; ++k) {
                    out.ch(' ');
                    out.number(static_cast<float>(mesh.vertex_colors[i][k] / 255.0));
                }
            }
            out.end_line();
        }
        for (const auto& t : mesh.triangles) {
            out.text("f");
            for (auto v : t) {
                out.ch(' ');
                out.integer(static_cast<long long>(v) + 1);
            }
            out.end_line();
        }
    }
    file.commit();
}

}  // namespace floorscan::io
