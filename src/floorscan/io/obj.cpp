#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <string_view>

#include "floorscan/core/error.h"
#include "floorscan/io/formats.h"
#include "floorscan/io/gz_input.h"
#include "floorscan/io/xyz_parse.h"

// Wavefront OBJ geometry: v (with the common "v x y z r g b" colour extension), f (any number
// of corners, v, v/vt, v//vn and v/vt/vn, negative = relative to the last vertex), o and g.
// Other statements (vt, vn, usemtl, mtllib, s, l, p, curves) are accepted and ignored.
namespace floorscan::io::detail {

namespace {

class ObjReader {
public:
    ObjReader(const std::string& path, PointSink& sink, const ReadOptions& options, FileInfo& info)
        : path_(path), sink_(sink), options_(options), info_(info) {}

    void line(const char* p, const char* end, std::uint64_t line_no) {
        while (p < end && is_blank(*p)) ++p;
        while (end > p && is_blank(end[-1])) --end;
        if (p == end || *p == '#') return;
        const char* key_end = p;
        while (key_end < end && !is_blank(*key_end)) ++key_end;
        std::string_view key(p, static_cast<std::size_t>(key_end - p));
        const char* s = key_end;
        if (key == "v") {
            vertex(s, end, line_no);
        } else if (key == "f") {
            face(s, end, line_no);
        } else if (key == "o") {
            ++objects_;
        } else if (key == "g") {
            ++groups_;
        }
    }

    void finish(std::uint64_t last_line) {
        flush();
        for (const auto& t : mesh_.triangles) {
            for (auto v : t) {
                if (v >= mesh_.vertices.size()) {
                    throw FormatError("io", path_, at_line(face_line_of_max_),
                                      "face refers to vertex " + std::to_string(max_index_ + 1) +
                                          " but the file has " +
                                          std::to_string(mesh_.vertices.size()));
                }
            }
        }
        if (mesh_.vertices.empty()) {
            throw FormatError("io", path_, at_line(last_line),
                              "no vertices (\"v x y z\" lines) found");
        }
        if (info_.points == 0) {
            throw InputError("io", path_, at_line(last_line),
                             "no valid vertices (" + std::to_string(info_.dropped_invalid) +
                                 " dropped as NaN/Inf)");
        }
        info_.encoding = "ascii";
        if (objects_ || groups_) {
            info_.encoding += ", " + std::to_string(objects_) + " objects, " +
                              std::to_string(groups_) + " groups";
        }
        if (!colors_) mesh_.vertex_colors.clear();
        if (!mesh_.triangles.empty()) sink_.mesh(std::move(mesh_));
    }

    bool has_colors() const { return colors_; }

private:
    void vertex(const char* s, const char* end, std::uint64_t line_no) {
        double v[7];
        int n = 0;
        while (n < 7) {
            while (s < end && is_blank(*s)) ++s;
            if (s >= end) break;
            const char* after = parse_number(s, end, v[n]);
            if (!after || (after < end && !is_blank(*after))) {
                throw FormatError("io", path_, at_line(line_no),
                                  "expected a number in a \"v\" line");
            }
            s = after;
            ++n;
        }
        if (n < 3) {
            throw FormatError("io", path_, at_line(line_no),
                              "a \"v\" line needs x y z, found " + std::to_string(n) + " numbers");
        }
        Vec3f p(static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(v[2]));
        mesh_.vertices.push_back(p);
        // "v x y z r g b": a common extension (MeshLab, Open3D); 4 or 5 numbers carry a weight.
        bool color = n >= 6;
        Rgb8 c{0, 0, 0};
        if (color) {
            bool unit = v[3] <= 1.0 && v[4] <= 1.0 && v[5] <= 1.0;
            for (int k = 0; k < 3; ++k) {
                double x = unit ? v[3 + k] * 255.0 : v[3 + k];
                c[k] = static_cast<std::uint8_t>(
                    std::lround(std::clamp(std::isfinite(x) ? x : 0.0, 0.0, 255.0)));
            }
            // The first vertex decides the layout of every chunk; later vertices without a
            // colour are black.
            if (mesh_.vertices.size() == 1) colors_ = true;
        }
        mesh_.vertex_colors.push_back(c);
        if (!p.allFinite()) {
            ++info_.dropped_invalid;
            return;
        }
        chunk_.positions.push_back(p);
        chunk_colors_.push_back(c);
        if (chunk_.positions.size() >= options_.chunk_points) flush();
    }

    // Throws for the face corner at `start` (its first 20 characters quoted).
    [[noreturn]] void bad_corner(const char* start, const char* end, std::uint64_t line_no,
                                 const std::string& expected) const {
        const auto shown = static_cast<std::size_t>(std::min<std::ptrdiff_t>(end - start, 20));
        throw FormatError("io", path_, at_line(line_no),
                          "bad face corner \"" + std::string(start, shown) + "\"" + expected);
    }

    void face(const char* s, const char* end, std::uint64_t line_no) {
        corners_.clear();
        const auto count = static_cast<long long>(mesh_.vertices.size());
        while (true) {
            while (s < end && is_blank(*s)) ++s;
            if (s >= end) break;
            long long index = 0;
            const char* start = s;
            bool negative = false;
            if (*s == '-' || *s == '+') negative = *s++ == '-';
            const char* digits = s;
            while (s < end && *s >= '0' && *s <= '9' && s - digits < 12)
                index = index * 10 + (*s++ - '0');
            if (s == digits || index == 0) {
                bad_corner(start, end, line_no,
                           " (expected v, v/vt, v//vn or v/vt/vn with v != 0)");
            }
            // The texture and normal references are not needed.
            while (s < end && !is_blank(*s)) {
                if (*s != '/' && *s != '-' && (*s < '0' || *s > '9')) {
                    bad_corner(start, end, line_no, "");
                }
                ++s;
            }
            long long resolved = negative ? count - index : index - 1;
            if (resolved < 0) {
                throw FormatError("io", path_, at_line(line_no),
                                  "relative vertex index -" + std::to_string(index) +
                                      " reaches before the first vertex");
            }
            if (resolved >= (1ll << 32) - 1) {
                throw FormatError("io", path_, at_line(line_no), "vertex index too large");
            }
            if (static_cast<std::uint64_t>(resolved) > max_index_) {
                max_index_ = static_cast<std::uint64_t>(resolved);
                face_line_of_max_ = line_no;
            }
            corners_.push_back(static_cast<std::uint32_t>(resolved));
        }
        if (corners_.size() < 3) {
            throw FormatError(
                "io", path_, at_line(line_no),
                "a face needs at least 3 corners, found " + std::to_string(corners_.size()));
        }
        ++info_.faces;
        // Fan triangulation (exact for the convex polygons that scanners and modellers write).
        for (std::size_t k = 1; k + 1 < corners_.size(); ++k) {
            mesh_.triangles.push_back({corners_[0], corners_[k], corners_[k + 1]});
        }
    }

    void flush() {
        if (chunk_.positions.empty()) return;
        if (colors_ && options_.keep_colors) chunk_.colors = chunk_colors_;
        info_.points += chunk_.size();
        sink_.consume(chunk_);
        chunk_.clear();
        chunk_colors_.clear();
    }

    const std::string& path_;
    PointSink& sink_;
    const ReadOptions& options_;
    FileInfo& info_;
    TriangleMesh mesh_;
    PointCloud chunk_;
    std::vector<Rgb8> chunk_colors_;
    std::vector<std::uint32_t> corners_;
    std::uint64_t max_index_ = 0;
    std::uint64_t face_line_of_max_ = 0;
    bool colors_ = false;
    int objects_ = 0, groups_ = 0;
};

}  // namespace

void read_obj(const std::string& path, PointSink& sink, const ReadOptions& options,
              FileInfo& info) {
    ByteSource source(path);
    info.format = Format::kObj;
    info.gzip = source.gzip();
    info.encoding = "ascii";
    info.fields = {"x", "y", "z"};
    sink.begin(info);
    ObjReader reader(path, sink, options, info);
    std::string carry;
    std::uint64_t line_no = 0;
    for (std::string_view block = source.next(); !block.empty(); block = source.next()) {
        const char* p = block.data();
        const char* end = p + block.size();
        while (p < end) {
            const char* nl =
                static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(end - p)));
            if (!nl) {
                carry.append(p, end);
                if (carry.size() > (64u << 20)) {
                    throw FormatError("io", path, at_line(line_no + 1), "line longer than 64 MiB");
                }
                break;
            }
            if (!carry.empty()) {
                carry.append(p, nl);
                reader.line(carry.data(), carry.data() + carry.size(), ++line_no);
                carry.clear();
            } else {
                reader.line(p, nl, ++line_no);
            }
            p = nl + 1;
        }
    }
    if (!carry.empty()) reader.line(carry.data(), carry.data() + carry.size(), ++line_no);
    reader.finish(line_no);
    if (reader.has_colors()) {
        info.fields.push_back("red");
        info.fields.push_back("green");
        info.fields.push_back("blue");
    }
    sink.end(info);
}

}  // namespace floorscan::io::detail
