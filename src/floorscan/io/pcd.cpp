#include <Eigen/Geometry>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "floorscan/core/error.h"
#include "floorscan/core/log.h"
#include "floorscan/io/binary_io.h"
#include "floorscan/io/formats.h"
#include "floorscan/io/lzf_stream.h"
#include "floorscan/io/mapped_file.h"
#include "floorscan/io/pcd_header.h"
#include "floorscan/io/ply_pcd_support.h"

namespace floorscan::io::detail {

namespace {

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "PCD binary data is little-endian");

// PCD colour is one packed 4-byte field; separate channels are not read.
Role role_of(const PcdField& f) {
    const Role r = role_of_name(f.name);
    if (r == kRgb) return f.size == 4 ? kRgb : kNone;
    return r == kRed || r == kGreen || r == kBlue ? kNone : r;
}

// An integer of `size` bytes at p (little-endian), as double: the type of each size is given,
// signed or not.
template <typename T1, typename T2, typename T4, typename T8>
double load_integer(const char* p, std::size_t size) {
    using binary::load;
    switch (size) {
        case 1:
            return load<T1>(p, false);
        case 2:
            return load<T2>(p, false);
        case 4:
            return load<T4>(p, false);
        default:
            return static_cast<double>(load<T8>(p, false));
    }
}

// One value of a field at p (little-endian), as double.
double load_value(const char* p, char type, std::size_t size) {
    if (type == 'F') {
        return size == 8 ? binary::load<double>(p, false) : binary::load<float>(p, false);
    }
    if (type == 'U') {
        return load_integer<std::uint8_t, std::uint16_t, std::uint32_t, std::uint64_t>(p, size);
    }
    return load_integer<std::int8_t, std::int16_t, std::int32_t, std::int64_t>(p, size);
}

// Where the values of one field live: row-major data has stride = point size, column-major
// (binary_compressed) data has one block per field.
struct Column {
    const char* base = nullptr;
    std::size_t stride = 0;
    char type = 'F';
    std::size_t size = 4;
};

class PcdReader : private MappedScanReader {
public:
    using MappedScanReader::MappedScanReader;

    void run() {
        map_file();
        header_ = parse_pcd_header(path_, data_, size_);
        info_.encoding = header_.data == PcdData::kAscii    ? "ascii"
                         : header_.data == PcdData::kBinary ? "binary"
                                                            : "binary_compressed";
        info_.comments = header_.comments;
        for (const auto& f : header_.fields) info_.fields.push_back(f.name);
        if (header_.height > 1) {
            info_.width = header_.width;
            info_.height = header_.height;
        }
        info_.declared_points = header_.points;
        plan();
        check_sizes();
        sink_.begin(info_);

        PointEmitter emitter(sink_, options_, info_, attributes_);
        emitter_ = &emitter;
        if (!transform_.translation().isZero() &&
            transform_.translation().cwiseAbs().maxCoeff() > kOriginThreshold) {
            emitter.set_origin(transform_.translation());
        }
        switch (header_.data) {
            case PcdData::kAscii:
                read_ascii();
                break;
            case PcdData::kBinary:
                read_binary();
                break;
            case PcdData::kBinaryCompressed:
                read_compressed();
                break;
        }
        emitter.flush();
        emitter_ = nullptr;
        check_points(header_.points);
        sink_.end(info_);
    }

private:
    void plan() {
        const auto& fields = header_.fields;
        for (std::size_t k = 0; k < fields.size(); ++k) {
            Role r = role_of(fields[k]);
            if (r != kNone && field_of_[r] < 0) field_of_[r] = static_cast<int>(k);
        }
        if (field_of_[kX] < 0 || field_of_[kY] < 0 || field_of_[kZ] < 0) {
            throw FormatError("io", path_, at_line(header_.fields_line),
                              "FIELDS has no x, y and z");
        }
        auto has = [&](Role a) { return field_of_[a] >= 0; };
        attributes_.normals = options_.keep_normals && has(kNx) && has(kNy) && has(kNz);
        attributes_.colors = options_.keep_colors && has(kRgb);
        attributes_.intensities = options_.keep_intensities && has(kIntensity);
        if (!attributes_.normals) field_of_[kNx] = field_of_[kNy] = field_of_[kNz] = -1;
        if (!attributes_.colors) field_of_[kRgb] = -1;
        if (!attributes_.intensities) field_of_[kIntensity] = -1;
        role_of_field_.assign(fields.size(), kNone);
        for (int r = kX; r < kRoles; ++r) {
            if (field_of_[r] >= 0)
                role_of_field_[static_cast<std::size_t>(field_of_[r])] = static_cast<Role>(r);
        }

        const auto& v = header_.viewpoint;
        Eigen::Quaterniond q(v[3], v[4], v[5], v[6]);
        if (q.norm() < 1e-12) {
            log::warn(path_ + ": VIEWPOINT has a zero quaternion; using no rotation");
            q = Eigen::Quaterniond::Identity();
        }
        q.normalize();
        transform_ = Eigen::Isometry3d::Identity();
        transform_.linear() = q.toRotationMatrix();
        transform_.translation() = Vec3d(v[0], v[1], v[2]);
        identity_ = transform_.isApprox(Eigen::Isometry3d::Identity(), 0.0) ||
                    (transform_.matrix() - Eigen::Matrix4d::Identity()).cwiseAbs().maxCoeff() == 0;
        rotation_f_ = transform_.linear().cast<float>();
    }

    // Declared counts must fit in the file before anything is reserved or decompressed.
    void check_sizes() const {
        const std::uint64_t available = size_ - header_.data_offset;
        const std::uint64_t n = header_.points;
        const std::uint64_t pb = header_.point_bytes();
        if (header_.data == PcdData::kAscii) {
            std::uint64_t values = 0;
            for (const auto& f : header_.fields) values += f.count;
            if (n > (available + 1) / (2 * values)) {
                fail_byte(header_.data_offset,
                          "the header declares " + std::to_string(n) + " points of " +
                              std::to_string(values) + " values, but only " +
                              std::to_string(available) + " bytes of ASCII data follow");
            }
        } else if (header_.data == PcdData::kBinary) {
            if (n > available / pb) {
                fail_byte(size_, "the file ends after " + std::to_string(available / pb) + " of " +
                                     std::to_string(n) + " points (DATA binary needs " +
                                     std::to_string(pb) + " bytes per point, " +
                                     std::to_string(available) + " bytes follow the header)");
            }
        }
    }

    void emit(const double* v, std::uint32_t rgb) {
        Vec3d p(v[kX], v[kY], v[kZ]);
        if (!identity_) p = transform_ * p;
        p -= emitter_->origin();
        Vec3f pf(to_float(p.x()), to_float(p.y()), to_float(p.z()));
        Vec3f n = Vec3f::Zero();
        if (attributes_.normals) {
            n = Vec3f(to_float(v[kNx]), to_float(v[kNy]), to_float(v[kNz]));
            if (!identity_) n = rotation_f_ * n;
        }
        Rgb8 c{static_cast<std::uint8_t>(rgb >> 16), static_cast<std::uint8_t>(rgb >> 8),
               static_cast<std::uint8_t>(rgb)};
        emitter_->add(pf, n, c, attributes_.intensities ? to_float(v[kIntensity]) : 0.0f);
    }

    // Binary, either layout ----------------------------------------------------------------------

    // `mapped` columns point into the file (row-major binary) and move the page window.
    void read_columns(const Column* cols, std::uint64_t n, bool mapped) {
        const Column& cx = cols[kX];
        const Column& cy = cols[kY];
        const Column& cz = cols[kZ];
        const bool float_xyz = cx.type == 'F' && cx.size == 4 && cy.type == 'F' && cy.size == 4 &&
                               cz.type == 'F' && cz.size == 4;
        const bool only_xyz =
            !attributes_.normals && !attributes_.colors && !attributes_.intensities;
        if (float_xyz && only_xyz && identity_) {
            if (cx.stride == 12 && cy.base == cx.base + 4 && cz.base == cx.base + 8) {
                constexpr std::uint64_t kSlice = PageWindow::kWindow / 12;
                for (std::uint64_t done = 0; done < n; done += kSlice) {
                    const char* p = cx.base + done * 12;
                    if (mapped) window_->advance(static_cast<std::size_t>(p - data_));
                    emitter_->add_packed_xyz(p, std::min(kSlice, n - done));
                }
                return;
            }
            const Vec3f zero = Vec3f::Zero();
            for (std::uint64_t i = 0; i < n; ++i) {
                if (mapped)
                    window_->advance(static_cast<std::size_t>(cx.base + i * cx.stride - data_));
                float x, y, z;
                std::memcpy(&x, cx.base + i * cx.stride, 4);
                std::memcpy(&y, cy.base + i * cy.stride, 4);
                std::memcpy(&z, cz.base + i * cz.stride, 4);
                emitter_->add(Vec3f(x, y, z), zero, Rgb8{0, 0, 0}, 0.0f);
            }
            return;
        }
        double v[kRoles] = {};
        for (std::uint64_t i = 0; i < n; ++i) {
            if (mapped) window_->advance(static_cast<std::size_t>(cx.base + i * cx.stride - data_));
            std::uint32_t rgb = 0;
            for (int r = kX; r < kRoles; ++r) {
                const Column& c = cols[r];
                if (!c.base) continue;
                const char* p = c.base + i * c.stride;
                if (r == kRgb) {
                    std::memcpy(&rgb, p, 4);
                } else {
                    v[r] = load_value(p, c.type, c.size);
                }
            }
            emit(v, rgb);
        }
    }

    void read_binary() {
        const std::size_t pb = header_.point_bytes();
        const char* base = data_ + header_.data_offset;
        Column cols[kRoles];
        std::size_t offset = 0;
        for (std::size_t k = 0; k < header_.fields.size(); ++k) {
            const auto& f = header_.fields[k];
            Role r = role_of_field_[k];
            if (r != kNone) cols[r] = Column{base + offset, pb, f.type, f.size};
            offset += f.bytes();
        }
        read_columns(cols, header_.points, true);
        const std::size_t end = header_.data_offset + header_.points * pb;
        if (end < size_) {
            log::warn(
                log::str(path_, ": ", size_ - end, " bytes after the last PCD point ignored"));
        }
    }

    void read_compressed() {
        const std::size_t off = header_.data_offset;
        if (size_ - off < 8) {
            fail_byte(size_, "the file ends before the binary_compressed sizes (8 bytes expected)");
        }
        const auto packed = binary::load<std::uint32_t>(data_ + off, false);
        const auto raw = binary::load<std::uint32_t>(data_ + off + 4, false);
        const std::uint64_t pb = header_.point_bytes();
        const std::uint64_t want = header_.points * pb;
        if (header_.points > std::numeric_limits<std::uint32_t>::max() / pb || raw != want) {
            fail_byte(off + 4, "binary_compressed declares " + std::to_string(raw) +
                                   " uncompressed bytes, but " + std::to_string(header_.points) +
                                   " points of " + std::to_string(pb) + " bytes need " +
                                   std::to_string(want));
        }
        if (packed > size_ - off - 8) {
            fail_byte(off, "binary_compressed declares " + std::to_string(packed) +
                               " compressed bytes, but only " + std::to_string(size_ - off - 8) +
                               " follow (truncated file)");
        }
        // An LZF back-reference yields at most 264 bytes from 3, so a larger ratio is corrupt.
        if (raw > 0 && std::uint64_t{raw} > std::uint64_t{packed} * 90 + 64) {
            fail_byte(off, "binary_compressed declares " + std::to_string(raw) + " bytes from " +
                               std::to_string(packed) +
                               " compressed bytes, more than LZF can encode");
        }
        const std::size_t end = off + 8 + packed;
        if (end < size_) {
            // PCL's own writer leaves such padding (room_scan1.pcd from PCL's data repository
            // does).
            log::verbose(
                log::str(path_, ": ", size_ - end, " bytes after the compressed PCD data ignored"));
        }
        if (raw == 0) return;
        decode_columns(off + 8, packed, raw);
    }

    // The block holds each field for all points, one field after another. Decompressing it
    // whole would double the peak memory, so one pass checks the whole stream and keeps a copy
    // of the decoder at the start of every field that is read, then those copies advance side
    // by side, a slice of points at a time.
    void decode_columns(std::size_t at, std::size_t packed, std::uint64_t raw) {
        const auto* in = reinterpret_cast<const unsigned char*>(data_ + at);
        auto corrupt = [&](const LzfCorrupt& e) {
            fail_byte(at + e.input_offset, std::string("corrupt LZF data: ") + e.what());
        };
        std::vector<std::uint64_t> block_of(header_.fields.size());
        std::uint64_t block = 0;
        for (std::size_t k = 0; k < header_.fields.size(); ++k) {
            block_of[k] = block;
            block += header_.fields[k].bytes() * header_.points;
        }
        std::vector<LzfStream> at_field;
        std::vector<std::size_t> field_of_stream;
        try {
            LzfStream check(in, packed, raw);
            PageWindow window(data_, size_);
            for (std::size_t k = 0; k < header_.fields.size(); ++k) {
                if (role_of_field_[k] == kNone) continue;
                skip_watched(check, window, at, block_of[k] - check.position());
                at_field.push_back(check);
                field_of_stream.push_back(k);
            }
            skip_watched(check, window, at, raw - check.position());
            if (!check.finished()) {
                fail_byte(at + check.input_position(),
                          "corrupt LZF data: " + std::to_string(packed - check.input_position()) +
                              " compressed bytes left after the declared " + std::to_string(raw) +
                              " bytes");
            }
            window.release_all();
        } catch (const LzfCorrupt& e) {
            corrupt(e);
        }

        // Several streams read at once: each keeps a smaller part of the file mapped.
        constexpr std::size_t kStreamWindow = std::size_t{1} << 20;
        constexpr std::uint64_t kSlice = 65536;
        std::vector<std::vector<char>> slices(at_field.size());
        std::vector<std::unique_ptr<PageWindow>> windows;
        for (std::size_t s = 0; s < at_field.size(); ++s) {
            slices[s].resize(kSlice * header_.fields[field_of_stream[s]].bytes());
            windows.push_back(std::make_unique<PageWindow>(data_, size_, kStreamWindow));
        }
        try {
            for (std::uint64_t done = 0; done < header_.points; done += kSlice) {
                const std::uint64_t m = std::min(kSlice, header_.points - done);
                Column cols[kRoles];
                for (std::size_t s = 0; s < at_field.size(); ++s) {
                    const auto& f = header_.fields[field_of_stream[s]];
                    windows[s]->advance(at + at_field[s].input_position());
                    at_field[s].read(slices[s].data(), m * f.bytes());
                    cols[role_of_field_[field_of_stream[s]]] =
                        Column{slices[s].data(), f.bytes(), f.type, f.size};
                }
                read_columns(cols, m, false);
            }
        } catch (const LzfCorrupt& e) {
            corrupt(e);
        }
        for (auto& w : windows) w->release_all();
    }

    // `at`: where the stream's input starts in the file, for the page window.
    static void skip_watched(LzfStream& stream, PageWindow& window, std::size_t at,
                             std::uint64_t n) {
        constexpr std::uint64_t kPiece = std::uint64_t{1} << 20;
        while (n > 0) {
            window.advance(at + stream.input_position());
            const std::uint64_t piece = std::min(n, kPiece);
            stream.skip(piece);
            n -= piece;
        }
    }

    // Ascii -------------------------------------------------------------------------------------

    void read_ascii() {
        TextCursor cur(data_ + header_.data_offset, data_ + size_, header_.data_line);
        const auto& fields = header_.fields;
        double v[kRoles] = {};
        for (std::uint64_t i = 0; i < header_.points; ++i) {
            window_->advance(static_cast<std::size_t>(cur.pos() - data_));
            std::uint32_t rgb = 0;
            for (std::size_t k = 0; k < fields.size(); ++k) {
                const auto& f = fields[k];
                for (std::size_t c = 0; c < f.count; ++c) {
                    if (!cur.skip_space()) {
                        throw FormatError("io", path_, at_line(cur.end_line()),
                                          "the file ends in point " + std::to_string(i) + " of " +
                                              std::to_string(header_.points) + " (expected field " +
                                              f.name + ")");
                    }
                    Role r = c == 0 ? role_of_field_[k] : kNone;
                    if (r == kNone) {
                        cur.skip_token();
                    } else if (r == kRgb) {
                        rgb = parse_rgb(cur, f, i);
                    } else if (!cur.parse_real(v[r])) {
                        bad_value(cur, f, i);
                    }
                }
            }
            emit(v, rgb);
        }
        if (cur.skip_space()) {
            throw FormatError("io", path_, at_line(cur.line()),
                              "more data than the header declares (found \"" + cur.token_text() +
                                  "\" after point " + std::to_string(header_.points) + ")");
        }
    }

    [[noreturn]] void bad_value(const TextCursor& cur, const PcdField& f, std::uint64_t i) const {
        throw FormatError("io", path_, at_line(cur.line()),
                          "expected a number for field " + f.name + " of point " +
                              std::to_string(i) + ", found \"" + cur.token_text() + "\"");
    }

    // Packed colour in ASCII: PCL writes the integer of the bits; older files print the float
    // whose bits are the colour.
    std::uint32_t parse_rgb(TextCursor& cur, const PcdField& f, std::uint64_t i) const {
        const std::string tok = cur.token_text();
        const bool is_float = tok.find_first_of(".eEnNiI") != std::string::npos;
        if (is_float) {
            float value;
            if (!cur.parse_real(value)) bad_value(cur, f, i);
            std::uint32_t bits;
            std::memcpy(&bits, &value, 4);
            return bits;
        }
        std::int64_t value;
        if (!cur.parse_int(value)) bad_value(cur, f, i);
        return static_cast<std::uint32_t>(value);
    }

    PcdHeader header_;
    std::array<int, kRoles> field_of_ = no_fields();
    std::vector<Role> role_of_field_;
    Attributes attributes_;
    Eigen::Isometry3d transform_ = Eigen::Isometry3d::Identity();
    Eigen::Matrix3f rotation_f_ = Eigen::Matrix3f::Identity();
    bool identity_ = true;
    PointEmitter* emitter_ = nullptr;
};

}  // namespace

void read_pcd(const std::string& path, PointSink& sink, const ReadOptions& options,
              FileInfo& info) {
    read_mapped<PcdReader>(Format::kPcd, path, sink, options, info);
}

}  // namespace floorscan::io::detail
