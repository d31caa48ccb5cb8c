#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "floorscan/core/error.h"
#include "floorscan/core/log.h"
#include "floorscan/io/formats.h"
#include "floorscan/io/mapped_file.h"
#include "floorscan/io/ply_header.h"
#include "floorscan/io/ply_pcd_support.h"

namespace floorscan::io::detail {

namespace {

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "the readers assume a little-endian host");

// PLY colours are separate channels: a packed "rgb" property is not read.
Role role_of(const std::string& name) {
    const Role r = role_of_name(name);
    return r == kRgb ? kNone : r;
}

// Colour channels: 8-bit as is, 16-bit scaled down, floats as 0..1.
std::uint8_t color_value(double v, PlyType t) {
    switch (t) {
        case PlyType::kUint8:
        case PlyType::kInt8:
            return clamp_u8(v);
        case PlyType::kUint16:
        case PlyType::kInt16:
            return clamp_u8(v / 257.0);
        case PlyType::kFloat32:
        case PlyType::kFloat64:
            return clamp_u8(v * 255.0);
        default:
            return clamp_u8(v);
    }
}

class PlyReader : private MappedScanReader {
public:
    using MappedScanReader::MappedScanReader;

    void run() {
        map_file();
        header_ = parse_ply_header(path_, data_, size_);
        ascii_ = header_.encoding == PlyEncodingKind::kAscii;
        swap_ = header_.encoding == PlyEncodingKind::kBinaryBigEndian;
        info_.encoding = ascii_ ? "ascii" : swap_ ? "binary_big_endian" : "binary_little_endian";
        info_.comments = header_.comments;
        plan();
        check_sizes();
        if (need_mesh_) {
            mesh_vertices_.reserve(vertex().count);
            mesh_valid_.reserve(vertex().count);
        }
        sink_.begin(info_);

        PointEmitter emitter(sink_, options_, info_, attributes_);
        emitter_ = &emitter;
        if (ascii_) {
            TextCursor cur(data_ + header_.data_offset, data_ + size_, header_.data_line);
            for (std::size_t e = 0; e < header_.elements.size(); ++e) read_ascii_element(e, cur);
            if (cur.skip_space()) {
                throw FormatError("io", path_, at_line(cur.line()),
                                  "more data than the header declares (found \"" +
                                      cur.token_text() + "\" after the last element)");
            }
        } else {
            std::size_t off = header_.data_offset;
            for (std::size_t e = 0; e < header_.elements.size(); ++e)
                off = read_binary_element(e, off);
            if (off < size_) {
                log::warn(log::str(path_, ": ", size_ - off,
                                   " bytes after the last PLY element ignored"));
            }
        }
        emitter.flush();
        emitter_ = nullptr;
        check_points(vertex().count);
        if (need_mesh_) deliver_mesh();
        sink_.end(info_);
    }

private:
    const PlyElement& vertex() const { return header_.elements[vertex_index_]; }

    [[noreturn]] void fail_line(std::uint64_t line, const std::string& what) const {
        throw FormatError("io", path_, at_line(line), what);
    }

    // Finds the vertex and face elements and what each vertex property is for.
    void plan() {
        bool found = false;
        for (std::size_t e = 0; e < header_.elements.size(); ++e) {
            const auto& el = header_.elements[e];
            if (el.name == "vertex" && !found) {
                vertex_index_ = e;
                found = true;
            }
        }
        if (!found) fail_line(header_.data_line - 1, "the PLY file has no vertex element");
        const auto& v = vertex();
        roles_.assign(v.properties.size(), kNone);
        for (std::size_t k = 0; k < v.properties.size(); ++k) {
            const auto& p = v.properties[k];
            info_.fields.push_back(p.name);
            if (p.is_list) continue;
            Role r = role_of(p.name);
            if (r != kNone && role_prop_[r] < 0) {
                role_prop_[r] = static_cast<int>(k);
                roles_[k] = r;
            }
        }
        if (role_prop_[kX] < 0 || role_prop_[kY] < 0 || role_prop_[kZ] < 0) {
            fail_line(v.line, "the vertex element has no x, y and z properties");
        }
        for (Role r : {kX, kY, kZ}) {
            if (v.properties[static_cast<std::size_t>(role_prop_[r])].type == PlyType::kFloat64) {
                xyz_double_ = true;
            }
        }
        auto has = [&](Role a, Role b, Role c) {
            return role_prop_[a] >= 0 && role_prop_[b] >= 0 && role_prop_[c] >= 0;
        };
        attributes_.normals = options_.keep_normals && has(kNx, kNy, kNz);
        attributes_.colors = options_.keep_colors && has(kRed, kGreen, kBlue);
        attributes_.intensities = options_.keep_intensities && role_prop_[kIntensity] >= 0;
        if (!attributes_.normals) role_prop_[kNx] = role_prop_[kNy] = role_prop_[kNz] = -1;
        if (!attributes_.colors) role_prop_[kRed] = role_prop_[kGreen] = role_prop_[kBlue] = -1;
        if (!attributes_.intensities) role_prop_[kIntensity] = -1;
        for (std::size_t k = 0; k < roles_.size(); ++k) {
            if (roles_[k] != kNone && role_prop_[roles_[k]] != static_cast<int>(k))
                roles_[k] = kNone;
        }
        for (int r = kRed; r <= kBlue; ++r) {
            if (role_prop_[r] >= 0)
                color_type_[r - kRed] = v.properties[static_cast<std::size_t>(role_prop_[r])].type;
        }

        info_.declared_points = v.count;
        for (std::size_t e = 0; e < header_.elements.size(); ++e) {
            const auto& el = header_.elements[e];
            if (el.name != "face") continue;
            for (std::size_t k = 0; k < el.properties.size(); ++k) {
                const auto& p = el.properties[k];
                if (p.is_list && (p.name == "vertex_indices" || p.name == "vertex_index")) {
                    face_index_ = e;
                    face_prop_ = k;
                    break;
                }
            }
            if (face_index_ != kNoElement) break;
        }
        if (face_index_ != kNoElement) {
            info_.faces = header_.elements[face_index_].count;
            need_mesh_ = info_.faces > 0;
        }
    }

    // Rejects declared counts that cannot fit in the file before anything is allocated.
    void check_sizes() const {
        const std::uint64_t available = size_ - header_.data_offset;
        std::uint64_t need = 0;
        for (const auto& el : header_.elements) {
            if (el.properties.empty() || el.count == 0) continue;
            // ASCII: each value is at least one character and one separator.
            const std::uint64_t row = ascii_ ? 2 * el.properties.size() : el.min_row_bytes();
            const std::uint64_t slack = ascii_ ? 1 : 0;  // the last ascii value needs no separator
            if (el.count > (available + slack) / row || need + el.count * row > available + slack) {
                fail_line(el.line, "element " + el.name + " declares " + std::to_string(el.count) +
                                       " rows, but only " + std::to_string(available) +
                                       " bytes of data follow the header (at least " +
                                       std::to_string(row) + " bytes per row expected)");
            }
            need += el.count * row;
        }
    }

    // Per-vertex values gathered from one row, then handed to the emitter.
    void emit_vertex(const double* v) {
        const bool finite = std::isfinite(v[kX]) && std::isfinite(v[kY]) && std::isfinite(v[kZ]);
        if (xyz_double_ && !origin_set_ && finite) {
            origin_set_ = true;
            const double m = std::max({std::abs(v[kX]), std::abs(v[kY]), std::abs(v[kZ])});
            if (m > kOriginThreshold) {
                emitter_->set_origin(
                    Vec3d(std::round(v[kX]), std::round(v[kY]), std::round(v[kZ])));
            }
        }
        const Vec3d& o = emitter_->origin();
        Vec3f p(to_float(v[kX] - o.x()), to_float(v[kY] - o.y()), to_float(v[kZ] - o.z()));
        Vec3f n = Vec3f::Zero();
        Rgb8 c{0, 0, 0};
        float intensity = 0;
        if (attributes_.normals) n = Vec3f(to_float(v[kNx]), to_float(v[kNy]), to_float(v[kNz]));
        if (attributes_.colors) {
            c = Rgb8{color_value(v[kRed], color_type_[0]), color_value(v[kGreen], color_type_[1]),
                     color_value(v[kBlue], color_type_[2])};
        }
        if (attributes_.intensities) intensity = to_float(v[kIntensity]);
        bool kept = emitter_->add(p, n, c, intensity);
        if (need_mesh_) {
            // Mesh vertices carry file coordinates (TriangleMesh has no origin).
            mesh_vertices_.emplace_back(to_float(v[kX]), to_float(v[kY]), to_float(v[kZ]));
            mesh_valid_.push_back(kept);
            if (attributes_.colors) mesh_colors_.push_back(c);
        }
    }

    // Ascii ------------------------------------------------------------------------------------

    void read_ascii_element(std::size_t e, TextCursor& cur) {
        const auto& el = header_.elements[e];
        if (el.properties.empty()) return;
        const bool is_vertex = e == vertex_index_;
        const bool is_face = e == face_index_;
        double values[kRoles] = {};
        for (std::uint64_t row = 0; row < el.count; ++row) {
            window_->advance(static_cast<std::size_t>(cur.pos() - data_));
            for (std::size_t k = 0; k < el.properties.size(); ++k) {
                const auto& prop = el.properties[k];
                if (!cur.skip_space()) {
                    fail_line(cur.end_line(), "the file ends in " + el.name + " " +
                                                  std::to_string(row) + " of " +
                                                  std::to_string(el.count) +
                                                  " (expected property " + prop.name + ")");
                }
                if (prop.is_list) {
                    read_ascii_list(el, row, prop, is_face && k == face_prop_, cur);
                    continue;
                }
                Role r = is_vertex ? roles_[k] : kNone;
                if (r == kNone) {
                    cur.skip_token();
                    continue;
                }
                bool ok;
                if (r <= kZ && !xyz_double_) {
                    float f;
                    ok = cur.parse_real(f);
                    values[r] = f;
                } else {
                    ok = cur.parse_real(values[r]);
                }
                if (!ok) {
                    fail_line(cur.line(), "expected a number for " + el.name + " " +
                                              std::to_string(row) + " property " + prop.name +
                                              ", found \"" + cur.token_text() + "\"");
                }
            }
            if (is_vertex) emit_vertex(values);
        }
    }

    void read_ascii_list(const PlyElement& el, std::uint64_t row, const PlyProperty& prop,
                         bool indices, TextCursor& cur) {
        std::uint64_t n = 0;
        if (!cur.parse_int(n)) {
            fail_line(cur.line(), "expected a list length for " + el.name + " " +
                                      std::to_string(row) + " property " + prop.name +
                                      ", found \"" + cur.token_text() + "\"");
        }
        polygon_.clear();
        for (std::uint64_t i = 0; i < n; ++i) {
            if (!cur.skip_space()) {
                fail_line(cur.end_line(), "the file ends inside the list " + prop.name + " of " +
                                              el.name + " " + std::to_string(row) + " (" +
                                              std::to_string(n) + " items declared)");
            }
            if (!indices) {
                cur.skip_token();
                continue;
            }
            double v;
            if (!cur.parse_real(v)) {
                fail_line(cur.line(), "expected a vertex index in " + el.name + " " +
                                          std::to_string(row) + ", found \"" + cur.token_text() +
                                          "\"");
            }
            add_index(v, [&](const std::string& what) { fail_line(cur.line(), what); });
        }
        if (indices) triangulate();
    }

    // Binary -----------------------------------------------------------------------------------

    std::size_t read_binary_element(std::size_t e, std::size_t off) {
        const auto& el = header_.elements[e];
        if (el.properties.empty() || el.count == 0) return off;
        if (e == vertex_index_) return read_binary_vertices(el, off);
        if (e != face_index_ && !el.has_lists()) {
            if (el.count > (size_ - off) / el.min_row_bytes())
                truncated(el, (size_ - off) / el.min_row_bytes(), size_);
            return off + el.count * el.min_row_bytes();
        }
        const bool is_face = e == face_index_;
        for (std::uint64_t row = 0; row < el.count; ++row) {
            window_->advance(off);
            for (std::size_t k = 0; k < el.properties.size(); ++k) {
                const auto& prop = el.properties[k];
                if (!prop.is_list) {
                    off += ply_type_size(prop.type);
                    continue;
                }
                off = read_binary_list(el, row, prop, is_face && k == face_prop_, off);
            }
            if (off > size_) truncated(el, row, off);
        }
        return off;
    }

    [[noreturn]] void truncated(const PlyElement& el, std::uint64_t row, std::size_t off) const {
        fail_byte(std::min(off, size_), "the file ends in " + el.name + " " + std::to_string(row) +
                                            " of " + std::to_string(el.count) +
                                            " (truncated binary data)");
    }

    std::size_t read_binary_list(const PlyElement& el, std::uint64_t row, const PlyProperty& prop,
                                 bool indices, std::size_t off) {
        const std::size_t cs = ply_type_size(prop.count_type);
        if (off + cs > size_) truncated(el, row, off);
        const double count = ply_load(data_ + off, prop.count_type, swap_);
        if (count < 0) {
            fail_byte(off, "negative list length " + std::to_string(static_cast<long long>(count)) +
                               " in " + el.name + " " + std::to_string(row));
        }
        const std::size_t start = off;
        off += cs;
        const std::size_t is = ply_type_size(prop.type);
        const auto n = static_cast<std::uint64_t>(count);
        if (n > (size_ - off) / is) {
            fail_byte(start, "list " + prop.name + " of " + el.name + " " + std::to_string(row) +
                                 " declares " + std::to_string(n) +
                                 " items, beyond the end of the file");
        }
        if (!indices) return off + n * is;
        polygon_.clear();
        for (std::uint64_t i = 0; i < n; ++i, off += is) {
            const std::size_t at = off;
            add_index(ply_load(data_ + off, prop.type, swap_),
                      [&](const std::string& what) { fail_byte(at, what); });
        }
        triangulate();
        return off;
    }

    std::size_t read_binary_vertices(const PlyElement& el, std::size_t off) {
        const auto& props = el.properties;
        if (!el.has_lists()) {
            const std::size_t row = el.min_row_bytes();
            if (el.count > (size_ - off) / row) truncated(el, (size_ - off) / row, size_);
            std::vector<std::size_t> offsets(props.size());
            std::size_t o = 0;
            for (std::size_t k = 0; k < props.size(); ++k) {
                offsets[k] = o;
                o += ply_type_size(props[k].type);
            }
            const bool plain_xyz =
                !swap_ && row == 12 && !need_mesh_ && role_prop_[kX] == 0 && role_prop_[kY] == 1 &&
                role_prop_[kZ] == 2 && props[0].type == PlyType::kFloat32 &&
                props[1].type == PlyType::kFloat32 && props[2].type == PlyType::kFloat32;
            if (plain_xyz) {
                constexpr std::uint64_t kSlice = PageWindow::kWindow / 12;
                for (std::uint64_t done = 0; done < el.count; done += kSlice) {
                    window_->advance(off);
                    const std::uint64_t take = std::min(kSlice, el.count - done);
                    emitter_->add_packed_xyz(data_ + off, take);
                    off += take * row;
                }
                return off;
            }
            // The roles we need, with their byte offsets in a row.
            std::vector<std::pair<int, std::size_t>> wanted;
            for (std::size_t k = 0; k < props.size(); ++k) {
                if (roles_[k] != kNone) wanted.emplace_back(static_cast<int>(k), offsets[k]);
            }
            double values[kRoles] = {};
            for (std::uint64_t r = 0; r < el.count; ++r, off += row) {
                window_->advance(off);
                const char* p = data_ + off;
                for (const auto& [k, at] : wanted) {
                    values[roles_[static_cast<std::size_t>(k)]] =
                        ply_load(p + at, props[static_cast<std::size_t>(k)].type, swap_);
                }
                emit_vertex(values);
            }
            return off;
        }
        // Vertices with list properties: walk each row.
        double values[kRoles] = {};
        for (std::uint64_t r = 0; r < el.count; ++r) {
            window_->advance(off);
            for (std::size_t k = 0; k < props.size(); ++k) {
                const auto& prop = props[k];
                if (prop.is_list) {
                    off = read_binary_list(el, r, prop, false, off);
                    continue;
                }
                const std::size_t s = ply_type_size(prop.type);
                if (off + s > size_) truncated(el, r, off);
                if (roles_[k] != kNone) values[roles_[k]] = ply_load(data_ + off, prop.type, swap_);
                off += s;
            }
            emit_vertex(values);
        }
        return off;
    }

    // Faces ------------------------------------------------------------------------------------

    template <typename Fail>
    void add_index(double v, Fail&& fail) {
        const std::uint64_t count = vertex().count;
        if (!(v >= 0) || v >= static_cast<double>(count) || v != std::floor(v)) {
            fail("vertex index " + std::to_string(v) + " out of range (the file declares " +
                 std::to_string(count) + " vertices)");
        }
        polygon_.push_back(static_cast<std::uint32_t>(v));
    }

    // Polygons become triangle fans; fewer than three corners give no triangle.
    void triangulate() {
        for (std::size_t i = 2; i < polygon_.size(); ++i) {
            triangles_.push_back({polygon_[0], polygon_[i - 1], polygon_[i]});
        }
    }

    void deliver_mesh() {
        TriangleMesh mesh;
        const std::size_t n = mesh_vertices_.size();
        std::vector<std::uint32_t> remap(n);
        constexpr std::uint32_t kDropped = std::numeric_limits<std::uint32_t>::max();
        mesh.vertices.reserve(n - info_.dropped_invalid);
        for (std::size_t i = 0; i < n; ++i) {
            if (!mesh_valid_[i]) {
                remap[i] = kDropped;
                continue;
            }
            remap[i] = static_cast<std::uint32_t>(mesh.vertices.size());
            mesh.vertices.push_back(mesh_vertices_[i]);
            if (!mesh_colors_.empty()) mesh.vertex_colors.push_back(mesh_colors_[i]);
        }
        mesh.triangles.reserve(triangles_.size());
        for (const auto& t : triangles_) {
            std::array<std::uint32_t, 3> m{remap[t[0]], remap[t[1]], remap[t[2]]};
            if (m[0] != kDropped && m[1] != kDropped && m[2] != kDropped)
                mesh.triangles.push_back(m);
        }
        triangles_.clear();
        triangles_.shrink_to_fit();
        sink_.mesh(std::move(mesh));
    }

    static constexpr std::size_t kNoElement = std::numeric_limits<std::size_t>::max();

    PlyHeader header_;
    bool ascii_ = false;
    bool swap_ = false;

    std::size_t vertex_index_ = 0;
    std::size_t face_index_ = kNoElement;
    std::size_t face_prop_ = 0;
    std::vector<Role> roles_;  // per vertex property
    std::array<int, kRoles> role_prop_ = no_fields();
    PlyType color_type_[3] = {PlyType::kUint8, PlyType::kUint8, PlyType::kUint8};
    bool xyz_double_ = false;
    bool origin_set_ = false;
    Attributes attributes_;
    PointEmitter* emitter_ = nullptr;

    bool need_mesh_ = false;
    std::vector<Vec3f> mesh_vertices_;
    std::vector<bool> mesh_valid_;
    std::vector<Rgb8> mesh_colors_;
    std::vector<std::uint32_t> polygon_;
    std::vector<std::array<std::uint32_t, 3>> triangles_;
};

}  // namespace

void read_ply(const std::string& path, PointSink& sink, const ReadOptions& options,
              FileInfo& info) {
    read_mapped<PlyReader>(Format::kPly, path, sink, options, info);
}

}  // namespace floorscan::io::detail
