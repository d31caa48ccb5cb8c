#pragma once

#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <string>
#include <system_error>

#include "floorscan/core/error.h"
#include "floorscan/core/log.h"
#include "floorscan/core/point_cloud.h"
#include "floorscan/io/mapped_file.h"
#include "floorscan/io/reader.h"

// Pieces shared by the PLY and PCD readers: the chunked point emitter and ASCII number scanning
// over a memory-mapped buffer.
namespace floorscan::io::detail {

// Which optional attributes a reader delivers (from the file's fields and the ReadOptions).
struct Attributes {
    bool normals = false;
    bool colors = false;
    bool intensities = false;
};

inline bool finite3(float x, float y, float z) {
    return std::isfinite(x) && std::isfinite(y) && std::isfinite(z);
}

// A double coordinate as float, saturating to infinity instead of overflowing (which is
// undefined behaviour for values beyond FLT_MAX).
inline float to_float(double v) {
    constexpr double kMax = std::numeric_limits<float>::max();
    if (v > kMax) return std::numeric_limits<float>::infinity();
    if (v < -kMax) return -std::numeric_limits<float>::infinity();
    return static_cast<float>(v);
}

inline std::uint8_t clamp_u8(double v) {
    if (!(v > 0)) return 0;
    if (v >= 255) return 255;
    return static_cast<std::uint8_t>(v + 0.5);
}

// Collects points into chunks of options.chunk_points and hands each full chunk to the sink.
// Points with a NaN or infinite coordinate are dropped and counted in info.dropped_invalid.
class PointEmitter {
public:
    PointEmitter(PointSink& sink, const ReadOptions& options, FileInfo& info, Attributes attributes)
        : sink_(sink), info_(info), attributes_(attributes), capacity_(options.chunk_points) {
        chunk_.positions.reserve(capacity_);
        if (attributes_.normals) chunk_.normals.reserve(capacity_);
        if (attributes_.colors) chunk_.colors.reserve(capacity_);
        if (attributes_.intensities) chunk_.intensities.reserve(capacity_);
    }
    PointEmitter(const PointEmitter&) = delete;
    PointEmitter& operator=(const PointEmitter&) = delete;

    const Attributes& attributes() const { return attributes_; }
    // Must be set before the first point; every chunk carries it.
    void set_origin(const Vec3d& origin) { chunk_.origin = origin; }
    const Vec3d& origin() const { return chunk_.origin; }

    // Appends one point with the attributes enabled at construction; returns false when dropped.
    bool add(const Vec3f& p, const Vec3f& normal, const Rgb8& color, float intensity) {
        if (!finite3(p.x(), p.y(), p.z())) {
            ++info_.dropped_invalid;
            return false;
        }
        chunk_.positions.push_back(p);
        if (attributes_.normals) chunk_.normals.push_back(normal);
        if (attributes_.colors) chunk_.colors.push_back(color);
        if (attributes_.intensities) chunk_.intensities.push_back(intensity);
        if (chunk_.positions.size() >= capacity_) flush();
        return true;
    }

    // Appends `n` packed little-endian float xyz triples (the common case, copied in bulk).
    void add_packed_xyz(const char* data, std::size_t n) {
        while (n > 0) {
            std::size_t have = chunk_.positions.size();
            std::size_t take = std::min(n, capacity_ - have);
            chunk_.positions.resize(have + take);
            char* dst = reinterpret_cast<char*>(chunk_.positions.data() + have);
            std::memcpy(dst, data, take * 12);
            drop_invalid_from(have);
            data += take * 12;
            n -= take;
            if (chunk_.positions.size() >= capacity_) flush();
        }
    }

    void flush() {
        if (chunk_.positions.empty()) return;
        info_.points += chunk_.positions.size();
        sink_.consume(chunk_);
        Vec3d origin = chunk_.origin;
        chunk_.clear();
        chunk_.origin = origin;
    }

private:
    // Removes the non-finite points at index >= from (only positions are present here).
    void drop_invalid_from(std::size_t from) {
        auto& pos = chunk_.positions;
        std::uint32_t bad = 0;
        const char* raw = reinterpret_cast<const char*>(pos.data() + from);
        const std::size_t floats = (pos.size() - from) * 3;
        for (std::size_t i = 0; i < floats; ++i) {
            std::uint32_t bits;
            std::memcpy(&bits, raw + 4 * i, 4);
            bad |= static_cast<std::uint32_t>((bits & 0x7f800000u) == 0x7f800000u);
        }
        if (!bad) return;
        std::size_t out = from;
        for (std::size_t i = from; i < pos.size(); ++i) {
            if (finite3(pos[i].x(), pos[i].y(), pos[i].z())) {
                pos[out++] = pos[i];
            } else {
                ++info_.dropped_invalid;
            }
        }
        pos.resize(out);
    }

    PointSink& sink_;
    FileInfo& info_;
    Attributes attributes_;
    std::size_t capacity_;
    PointCloud chunk_;
};

// Walks a memory-mapped file front to back: maps the next window's pages in one call (instead
// of one page fault each) and drops the pages already read from this process's resident set, so
// that reading costs the final cloud plus a window rather than the cloud plus the whole file.
// Both are hints: a kernel without MADV_POPULATE_READ simply faults the pages in.
class PageWindow {
public:
    static constexpr std::size_t kWindow = std::size_t{4} << 20;

    // `window`: bytes kept behind the read position and half of what is mapped ahead of it.
    PageWindow(const char* data, std::size_t size, std::size_t window = kWindow)
        : data_(data), size_(size), window_(window) {}
    PageWindow(const PageWindow&) = delete;
    PageWindow& operator=(const PageWindow&) = delete;

    // Call with the offset about to be read; cheap when nothing needs doing.
    void advance(std::size_t offset) {
        if (offset < next_check_) return;
        const std::size_t page = static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
        const std::size_t here = offset / page * page;
        if (here > released_ + window_) {
            const std::size_t upto = here - window_;
            ::madvise(const_cast<char*>(data_) + released_, upto - released_, MADV_DONTNEED);
            released_ = upto;
        }
        // Up to two windows ahead of the read position, never further: pages mapped far ahead
        // would count in the resident set as much as pages left behind.
        const std::size_t from = std::max(populated_, here);
        const std::size_t to = std::min(size_, here + 2 * window_);
        if (from < to) {
            ::madvise(const_cast<char*>(data_) + from, to - from, kPopulateRead);
            populated_ = to;
        }
        next_check_ = offset + window_;
    }
    // Drops every page read so far (after a one-shot consumer such as LZF decompression).
    void release_all() {
        const std::size_t page = static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
        const std::size_t upto = size_ / page * page;
        if (upto > released_) {
            ::madvise(const_cast<char*>(data_) + released_, upto - released_, MADV_DONTNEED);
            released_ = upto;
        }
    }

private:
#ifdef MADV_POPULATE_READ
    static constexpr int kPopulateRead = MADV_POPULATE_READ;
#else
    static constexpr int kPopulateRead = 22;  // Linux 5.14
#endif
    const char* data_;
    std::size_t size_;
    std::size_t window_;
    std::size_t released_ = 0;
    std::size_t populated_ = 0;
    std::size_t next_check_ = 0;
};

// Scans whitespace-separated tokens of a text body, counting lines for error messages.
class TextCursor {
public:
    TextCursor(const char* begin, const char* end, std::uint64_t first_line)
        : begin_(begin), p_(begin), end_(end), line_(first_line) {}

    std::uint64_t line() const { return line_; }
    // The last line with content when the cursor ran off the end (a final newline opens no line).
    std::uint64_t end_line() const {
        return (p_ >= end_ && p_ > begin_ && end_[-1] == '\n') ? line_ - 1 : line_;
    }
    const char* pos() const { return p_; }
    bool at_end() const { return p_ >= end_; }

    // Skips spaces, tabs, carriage returns and newlines; true when a token follows.
    bool skip_space() {
        while (p_ < end_) {
            char c = *p_;
            if (c == '\n') {
                ++line_;
            } else if (c != ' ' && c != '\t' && c != '\r' && c != '\f' && c != '\v') {
                return true;
            }
            ++p_;
        }
        return false;
    }
    // Skips spaces and tabs only; true when the line has another token.
    bool skip_blank() {
        while (p_ < end_ && (*p_ == ' ' || *p_ == '\t' || *p_ == '\r')) ++p_;
        return p_ < end_ && *p_ != '\n';
    }
    // Moves past the rest of the current line (and its newline).
    void skip_line() {
        const void* nl = std::memchr(p_, '\n', static_cast<std::size_t>(end_ - p_));
        if (!nl) {
            p_ = end_;
            return;
        }
        p_ = static_cast<const char*>(nl) + 1;
        ++line_;
    }
    void skip_token() {
        while (p_ < end_ && !is_space(*p_)) ++p_;
    }
    std::string token_text() const {
        const char* e = p_;
        while (e < end_ && !is_space(*e) && e - p_ < 40) ++e;
        return std::string(p_, e);
    }

    // Parses a floating-point token (also "nan", "inf"); false when the token is not a number.
    template <typename T>
    bool parse_real(T& out) {
        const char* b = p_;
        if (b < end_ && *b == '+') ++b;
        auto res = std::from_chars(b, end_, out, std::chars_format::general);
        if (res.ec == std::errc::result_out_of_range) {
            // Beyond the type's range: reparse as double and saturate (tiny values become 0).
            double d = 0;
            auto r2 = std::from_chars(b, end_, d, std::chars_format::general);
            if (r2.ec == std::errc::result_out_of_range) {
                d = (*b == '-') ? -std::numeric_limits<double>::infinity()
                                : std::numeric_limits<double>::infinity();
                if (looks_tiny(b, r2.ptr)) d = 0;
            }
            if constexpr (std::is_same_v<T, float>) {
                out = to_float(d);
            } else {
                out = d;
            }
            res.ptr = r2.ptr;
        } else if (res.ec != std::errc()) {
            return false;
        }
        if (res.ptr < end_ && !is_space(*res.ptr)) return false;
        p_ = res.ptr;
        return true;
    }
    // Parses an integer token; false when it is not one (or out of the type's range).
    template <typename T>
    bool parse_int(T& out) {
        const char* b = p_;
        if (b < end_ && *b == '+') ++b;
        auto res = std::from_chars(b, end_, out);
        if (res.ec != std::errc()) return false;
        if (res.ptr < end_ && !is_space(*res.ptr)) return false;
        p_ = res.ptr;
        return true;
    }

    static bool is_space(char c) {
        return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v';
    }

private:
    // An out-of-range literal with a negative exponent underflowed rather than overflowed.
    static bool looks_tiny(const char* b, const char* e) {
        for (const char* q = b; q + 1 < e; ++q) {
            if ((*q == 'e' || *q == 'E') && q[1] == '-') return true;
        }
        return false;
    }

    const char* begin_;
    const char* p_;
    const char* end_;
    std::uint64_t line_;
};

// Coordinates beyond this magnitude (georeferenced double files) are stored relative to an
// origin so that float positions keep millimetres.
constexpr double kOriginThreshold = 1e4;

// What the PLY and PCD readers share: the mapped file, where its points go, and the checks after
// the last point.
class MappedScanReader {
public:
    MappedScanReader(const std::string& path, PointSink& sink, const ReadOptions& options,
                     FileInfo& info)
        : path_(path), sink_(sink), options_(options), info_(info), file_(path) {}

protected:
    // The file's bytes in data_ and size_ (and the page window over them); an empty file is
    // refused.
    void map_file() {
        if (file_.size() == 0) throw InputError("io", path_, "", "the file is empty");
        data_ = file_.data();
        size_ = file_.size();
        window_ = std::make_unique<PageWindow>(data_, size_);
    }

    // After the last point: refuses a file without a valid one (of `declared`), logs the dropped.
    void check_points(std::uint64_t declared) const {
        if (info_.points == 0) {
            throw InputError("io", path_, "",
                             "no valid points (" + std::to_string(info_.dropped_invalid) +
                                 " dropped for NaN/Inf coordinates, " + std::to_string(declared) +
                                 " declared)");
        }
        if (info_.dropped_invalid > 0) {
            log::verbose(log::str(path_, ": dropped ", info_.dropped_invalid,
                                  " points with NaN/Inf coordinates"));
        }
    }

    [[noreturn]] void fail_byte(std::size_t off, const std::string& what) const {
        throw FormatError("io", path_, at_byte(off), what);
    }

    const std::string& path_;
    PointSink& sink_;
    const ReadOptions& options_;
    FileInfo& info_;
    MappedFile file_;
    std::unique_ptr<PageWindow> window_;
    const char* data_ = nullptr;
    std::size_t size_ = 0;
};

// A file read by a MappedScanReader `Reader` into `sink`, `info` saying it is of `format`.
template <class Reader>
void read_mapped(Format format, const std::string& path, PointSink& sink,
                 const ReadOptions& options, FileInfo& info) {
    info.format = format;
    Reader reader(path, sink, options, info);
    reader.run();
}

// Lower-case copy, for matching field names written in any case.
inline std::string lower(std::string s) {
    for (char& c : s) c = static_cast<char>((c >= 'A' && c <= 'Z') ? c + 32 : c);
    return s;
}

// What a point field (a PLY vertex property, a PCD field) means to the readers; kRgb is PCD's
// packed colour.
enum Role : std::uint8_t {
    kNone,
    kX,
    kY,
    kZ,
    kNx,
    kNy,
    kNz,
    kRed,
    kGreen,
    kBlue,
    kRgb,
    kIntensity,
    kRoles
};

// The role of a field by its name, in any case (the names the common writers use).
inline Role role_of_name(const std::string& name) {
    const std::string n = lower(name);
    if (n == "x") return kX;
    if (n == "y") return kY;
    if (n == "z") return kZ;
    if (n == "nx" || n == "normal_x") return kNx;
    if (n == "ny" || n == "normal_y") return kNy;
    if (n == "nz" || n == "normal_z") return kNz;
    if (n == "red" || n == "diffuse_red") return kRed;
    if (n == "green" || n == "diffuse_green") return kGreen;
    if (n == "blue" || n == "diffuse_blue") return kBlue;
    if (n == "rgb" || n == "rgba") return kRgb;
    if (n == "intensity" || n == "scalar_intensity") return kIntensity;
    return kNone;
}

// The field index of each role, -1 for none.
inline std::array<int, kRoles> no_fields() {
    std::array<int, kRoles> a{};
    a.fill(-1);
    return a;
}

}  // namespace floorscan::io::detail
