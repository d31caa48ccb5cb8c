#include "floorscan/depth/readers.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "floorscan/core/atomic_file.h"
#include "floorscan/core/error.h"
#include "floorscan/depth/file_bytes.h"

namespace floorscan::depth {

namespace {
constexpr int kMaxSide = 1 << 15;  // no depth sensor makes images wider or taller than this

void check_size(const std::string& path, long long width, long long height) {
    if (width <= 0 || height <= 0 || width > kMaxSide || height > kMaxSide) {
        throw FormatError(
            "depth", path, "",
            "implausible image size " + std::to_string(width) + "x" + std::to_string(height));
    }
}

// The fast path for the plain decimals depth CSVs hold ("1234", "1234.56"): digits, an optional
// fraction, at most 15 digits (exact in a double). Returns nullptr for anything else (signs,
// exponents, nan), which std::from_chars then handles. `*decimals` gets the fraction's digits.
const char* parse_plain_decimal(const char* p, const char* end, double* out, int* decimals) {
    static constexpr double kPow10[] = {1,   1e1, 1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                        1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15};
    std::uint64_t mantissa = 0;
    int digits = 0, fraction = 0;
    while (p < end && *p >= '0' && *p <= '9') {
        mantissa = mantissa * 10 + (*p++ - '0');
        ++digits;
    }
    if (p < end && *p == '.') {
        ++p;
        while (p < end && *p >= '0' && *p <= '9') {
            mantissa = mantissa * 10 + (*p++ - '0');
            ++digits;
            ++fraction;
        }
    }
    if (digits == 0 || digits > 15) return nullptr;
    if (p < end && (*p == 'e' || *p == 'E' || *p == '.')) return nullptr;
    *out = static_cast<double>(mantissa) / kPow10[fraction];
    *decimals = fraction;
    return p;
}

float checked_mm(double v, const std::string& path, const std::string& where) {
    if (std::isnan(v)) return 0.0f;
    if (!std::isfinite(v) || v < 0 || v > 1e7) {
        throw FormatError("depth", path, where, "depth value out of range");
    }
    return static_cast<float>(v);
}
}  // namespace

std::string read_file_bytes(const std::string& path, const std::string& stage) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) {
        throw InputError(stage, path, "", "is a folder, not a file");
    }
    std::ifstream in(path, std::ios::binary | std::ios::ate);
    if (!in) throw InputError(stage, path, "", "cannot open file");
    std::streamoff size = in.tellg();
    if (size < 0) throw InputError(stage, path, "", "cannot read file");
    std::string out(static_cast<std::size_t>(size), '\0');
    in.seekg(0);
    if (size > 0 && !in.read(out.data(), size))
        throw InputError(stage, path, "", "cannot read file");
    return out;
}

std::string lower_extension(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return ext;
}

PngScale parse_png_scale(const std::string& name) {
    if (name == "mm" || name == "redwood") return PngScale::kMillimetres;
    if (name == "tum") return PngScale::kTum;
    if (name == "sun") return PngScale::kSun;
    throw UsageError("depth", "", "", "unknown PNG scale \"" + name + "\" (mm, redwood, tum, sun)");
}

PgmMode parse_pgm_mode(const std::string& name) {
    if (name == "kinect" || name == "fakenect" || name == "nyu") return PgmMode::kKinectDisparity;
    if (name == "mm") return PgmMode::kMillimetres;
    throw UsageError("depth", "", "", "unknown PGM mode \"" + name + "\" (kinect, mm)");
}

void ReadOptions::validate() const {
    if (!(value_scale > 0) || !std::isfinite(value_scale)) {
        throw UsageError("depth", "", "", "the value scale must be a positive number");
    }
}

float kinect_disparity_to_mm(unsigned raw) {
    if (raw >= 1092) return 0.0f;  // 2047 = no return; others have no positive depth
    return static_cast<float>(351.3 / (1092.5 - raw) * 1000.0);
}

namespace {
bool is_separator(char c) { return c == ',' || c == ';' || c == '\t'; }

// One value of a CSV line at `q` (after blanks), scaled to millimetres; NaN is an invalid pixel.
// Returns the end of the number; `*decimals` gets its fraction digits (-1: not a plain decimal).
const char* parse_csv_value(const char* q, const char* eol, const std::string& path,
                            std::size_t line, double value_scale, float* out, int* decimals) {
    double v = 0;
    const char* start = q;
    if (*q == '+') ++q;
    const char* next = parse_plain_decimal(q, eol, &v, decimals);
    std::errc ec = std::errc();
    if (!next) {
        *decimals = -1;
        auto res = std::from_chars(q, eol, v);
        next = res.ptr;
        ec = res.ec;
    }
    if (ec != std::errc()) {
        if (eol - start >= 3 &&
            (std::strncmp(start, "nan", 3) == 0 || std::strncmp(start, "NaN", 3) == 0)) {
            v = std::nan("");
            next = start + 3;
        } else {
            std::string token(start, std::min<std::ptrdiff_t>(eol - start, 20));
            throw FormatError("depth", path, at_line(line), "not a number: \"" + token + "\"");
        }
    }
    v *= value_scale;
    if (!(v >= 0 && v <= 1e7) && !std::isnan(v)) {
        throw FormatError("depth", path, at_line(line), "depth value out of range");
    }
    *out = std::isnan(v) ? 0.0f : static_cast<float>(v);
    if (next < eol && !is_separator(*next) && *next != ' ' && *next != '\r') {
        throw FormatError("depth", path, at_line(line), "unexpected character in number");
    }
    return next;
}

// Appends the values of one line to `frame.mm` and returns how many. A line with a comma,
// semicolon or tab uses those as separators (blanks around them are padding, and an empty field
// between two separators is an invalid pixel); a line without any is separated by blanks.
long long parse_csv_line(const char* p, const char* eol, const std::string& path, std::size_t line,
                         double value_scale, DepthFrame& frame, int* max_decimals) {
    bool explicit_separators = false;
    for (const char* c = p; c < eol && !explicit_separators; ++c)
        explicit_separators |= is_separator(*c);
    long long count = 0;
    bool any = false;
    const char* q = p;
    while (q < eol) {
        while (q < eol && (*q == ' ' || *q == '\r')) ++q;
        if (q >= eol) break;
        if (is_separator(*q)) {
            if (!any) {
                frame.mm.push_back(0.0f);
                ++count;
            }
            ++q;
            any = false;
            continue;
        }
        if (any && explicit_separators) {
            throw FormatError("depth", path, at_line(line), "two numbers without a separator");
        }
        float v = 0;
        int decimals = 0;
        q = parse_csv_value(q, eol, path, line, value_scale, &v, &decimals);
        *max_decimals = decimals < 0 || *max_decimals < 0 ? -1 : std::max(*max_decimals, decimals);
        frame.mm.push_back(v);
        ++count;
        any = true;
    }
    return count;
}
}  // namespace

DepthFrame read_csv_frame(const std::string& path, double value_scale) {
    const std::string text = read_file_bytes(path);
    DepthFrame frame;
    frame.source = path;
    const char* p = text.data();
    const char* end = p + text.size();
    if (end - p >= 3 && std::memcmp(p, "\xEF\xBB\xBF", 3) == 0) p += 3;
    std::size_t line = 0;
    long long width = -1;
    int max_decimals = 0;
    while (p < end) {
        ++line;
        const char* eol = static_cast<const char*>(std::memchr(p, '\n', end - p));
        if (!eol) eol = end;
        long long count = parse_csv_line(p, eol, path, line, value_scale, frame, &max_decimals);
        p = eol + 1;
        if (count == 0) continue;  // blank line
        if (width < 0) {
            width = count;
            // Rows are about as long as the first: reserve once instead of growing.
            std::size_t first_line = static_cast<std::size_t>(eol - text.data()) + 1;
            frame.mm.reserve(static_cast<std::size_t>(count) * (text.size() / first_line + 2));
        } else if (count != width) {
            throw FormatError("depth", path, at_line(line),
                              "row has " + std::to_string(count) + " values, the first row has " +
                                  std::to_string(width));
        }
        ++frame.height;
        if (frame.height > kMaxSide) check_size(path, width, frame.height);
    }
    if (width <= 0) throw FormatError("depth", path, "", "no depth values");
    check_size(path, width, frame.height);
    frame.width = static_cast<int>(width);
    // The last decimal written is the finest unit the file can hold (exponents: unknown).
    if (max_decimals >= 0 && max_decimals <= 6) {
        frame.unit_mm = value_scale / std::pow(10.0, max_decimals);
    }
    return frame;
}

namespace {
// The NPY header is a Python dict literal; these pick out its three fields.
std::string dict_string(const std::string& header, const std::string& key,
                        const std::string& path) {
    auto k = header.find("'" + key + "'");
    if (k == std::string::npos) throw FormatError("depth", path, "", "NPY header lacks " + key);
    auto q1 = header.find('\'', header.find(':', k) + 1);
    auto q2 = q1 == std::string::npos ? q1 : header.find('\'', q1 + 1);
    if (q2 == std::string::npos) throw FormatError("depth", path, "", "bad NPY " + key);
    return header.substr(q1 + 1, q2 - q1 - 1);
}
// The dimensions of the NPY header's 'shape' tuple.
std::vector<long long> npy_shape(const std::string& header, const std::string& path) {
    auto sk = header.find("'shape'");
    auto open = sk == std::string::npos ? sk : header.find('(', sk);
    auto close = open == std::string::npos ? open : header.find(')', open);
    if (close == std::string::npos) throw FormatError("depth", path, "", "NPY header lacks shape");
    std::vector<long long> shape;
    std::string dims = header.substr(open + 1, close - open - 1);
    const char* p = dims.data();
    const char* e = p + dims.size();
    while (p < e) {
        while (p < e && (*p == ' ' || *p == ',')) ++p;
        if (p >= e) break;
        long long d = 0;
        auto [next, ec] = std::from_chars(p, e, d);
        if (ec != std::errc() || d < 0) throw FormatError("depth", path, "", "bad NPY shape");
        shape.push_back(d);
        p = next;
        if (p < e && *p == 'L') ++p;
    }
    return shape;
}

// Samples of NPY item size `item` (2: u2, 4: f4, 8: f8) in millimetres.
void decode_npy_samples(const unsigned char* data, std::size_t item, bool big, double value_scale,
                        const std::string& path, DepthFrame& frame) {
    for (std::size_t i = 0; i < frame.mm.size(); ++i) {
        unsigned char b[8];
        std::memcpy(b, data + i * item, item);
        if (big) std::reverse(b, b + item);
        double v = 0;
        if (item == 2) {
            v = b[0] | (b[1] << 8);
        } else if (item == 4) {
            float f;
            std::memcpy(&f, b, 4);
            v = f;
        } else {
            std::memcpy(&v, b, 8);
        }
        frame.mm[i] = checked_mm(v * value_scale, path, "value " + std::to_string(i));
    }
}
}  // namespace

DepthFrame read_npy_frame(const std::string& path, double value_scale) {
    const std::string bytes = read_file_bytes(path);
    if (bytes.size() < 10 || std::memcmp(bytes.data(), "\x93NUMPY", 6) != 0) {
        throw FormatError("depth", path, at_byte(0), "not an NPY file (magic \\x93NUMPY missing)");
    }
    const auto* u = reinterpret_cast<const unsigned char*>(bytes.data());
    int major = u[6];
    std::size_t header_len = 0;
    std::size_t header_start = 0;
    if (major == 1) {
        header_len = u[8] | (u[9] << 8);
        header_start = 10;
    } else if (major == 2 || major == 3) {
        if (bytes.size() < 12) throw FormatError("depth", path, at_byte(8), "truncated NPY header");
        header_len = u[8] | (u[9] << 8) | (u[10] << 16) | (static_cast<std::size_t>(u[11]) << 24);
        header_start = 12;
    } else {
        throw FormatError("depth", path, at_byte(6),
                          "unsupported NPY version " + std::to_string(major));
    }
    if (header_len > bytes.size() - header_start) {
        throw FormatError("depth", path, at_byte(8), "truncated NPY header");
    }
    std::string header = bytes.substr(header_start, header_len);
    std::string descr = dict_string(header, "descr", path);
    auto fo = header.find("'fortran_order'");
    if (fo == std::string::npos)
        throw FormatError("depth", path, "", "NPY header lacks fortran_order");
    if (header.compare(header.find(':', fo) + 1, 5, " True") == 0 ||
        header.compare(header.find(':', fo) + 1, 4, "True") == 0) {
        throw FormatError("depth", path, "", "Fortran-order NPY arrays are not supported");
    }
    std::vector<long long> shape = npy_shape(header, path);
    // Accept (H, W), (1, H, W) and (H, W, 1).
    if (shape.size() == 3 && shape[0] == 1) shape.erase(shape.begin());
    if (shape.size() == 3 && shape[2] == 1) shape.pop_back();
    if (shape.size() != 2) {
        throw FormatError(
            "depth", path, "",
            "NPY array must be 2-D (height, width), has " + std::to_string(shape.size()) + " axes");
    }
    check_size(path, shape[1], shape[0]);
    if (descr.size() < 3) throw FormatError("depth", path, "", "bad NPY dtype " + descr);
    char order = descr[0];
    std::string type = descr.substr(1);
    bool big = order == '>';
    if (order != '<' && order != '>' && order != '|' && order != '=') {
        throw FormatError("depth", path, "", "bad NPY dtype " + descr);
    }
    std::size_t item = type == "u2" ? 2 : type == "f4" ? 4 : type == "f8" ? 8 : 0;
    if (item == 0) {
        throw FormatError("depth", path, "", "unsupported NPY dtype " + descr + " (u2, f4, f8)");
    }
    DepthFrame frame;
    frame.source = path;
    frame.height = static_cast<int>(shape[0]);
    frame.width = static_cast<int>(shape[1]);
    std::size_t n = static_cast<std::size_t>(frame.width) * frame.height;
    std::size_t data = header_start + header_len;
    if (bytes.size() - data < n * item) {
        throw FormatError("depth", path, at_byte(bytes.size()),
                          "truncated NPY data: " + std::to_string(n) + " values declared");
    }
    frame.mm.resize(n);
    decode_npy_samples(u + data, item, big, value_scale, path, frame);
    // Integer samples are whole raw units; float samples are checked by detect_depth_unit().
    if (item == 2) frame.unit_mm = value_scale;
    return frame;
}

DepthFrame read_pgm_frame(const std::string& path, PgmMode mode) {
    const std::string bytes = read_file_bytes(path);
    if (bytes.size() < 2 || bytes[0] != 'P' || bytes[1] != '5') {
        throw FormatError("depth", path, at_byte(0), "not a binary PGM (magic P5 missing)");
    }
    std::size_t pos = 2;
    long long fields[3] = {0, 0, 0};
    for (int f = 0; f < 3; ++f) {
        while (pos < bytes.size()) {
            if (std::isspace(static_cast<unsigned char>(bytes[pos]))) {
                ++pos;
            } else if (bytes[pos] == '#') {
                while (pos < bytes.size() && bytes[pos] != '\n') ++pos;
            } else {
                break;
            }
        }
        auto [next, ec] =
            std::from_chars(bytes.data() + pos, bytes.data() + bytes.size(), fields[f]);
        if (ec != std::errc()) throw FormatError("depth", path, at_byte(pos), "bad PGM header");
        pos = next - bytes.data();
    }
    if (pos >= bytes.size() || !std::isspace(static_cast<unsigned char>(bytes[pos]))) {
        throw FormatError("depth", path, at_byte(pos), "bad PGM header");
    }
    ++pos;
    check_size(path, fields[0], fields[1]);
    long long maxval = fields[2];
    if (maxval < 256 || maxval > 65535) {
        throw FormatError("depth", path, "",
                          "PGM maxval " + std::to_string(maxval) + ": depth needs 16-bit samples");
    }
    DepthFrame frame;
    frame.source = path;
    frame.width = static_cast<int>(fields[0]);
    frame.height = static_cast<int>(fields[1]);
    std::size_t n = static_cast<std::size_t>(frame.width) * frame.height;
    if ((bytes.size() - pos) / 2 < n) {
        throw FormatError("depth", path, at_byte(bytes.size()),
                          "truncated PGM: " + std::to_string(n) + " samples declared");
    }
    frame.mm.resize(n);
    const auto* u = reinterpret_cast<const unsigned char*>(bytes.data() + pos);
    for (std::size_t i = 0; i < n; ++i) {
        if (mode == PgmMode::kKinectDisparity) {
            frame.mm[i] = kinect_disparity_to_mm(u[2 * i] | (u[2 * i + 1] << 8));
        } else {
            frame.mm[i] = static_cast<float>((u[2 * i] << 8) | u[2 * i + 1]);
        }
    }
    // Millimetre PGMs hold whole millimetres; Kinect disparity levels are not evenly spaced in z.
    frame.unit_mm = mode == PgmMode::kMillimetres ? 1.0 : 0.0;
    return frame;
}

bool is_frame_file(const std::string& path) {
    std::string ext = lower_extension(path);
    return ext == ".csv" || ext == ".tsv" || ext == ".txt" || ext == ".png" || ext == ".npy" ||
           ext == ".pgm";
}

DepthFrame read_frame(const std::string& path, const ReadOptions& options) {
    std::string ext = lower_extension(path);
    if (ext == ".png") return read_png_frame(path, options.png);
    if (ext == ".npy") return read_npy_frame(path, options.value_scale);
    if (ext == ".pgm") return read_pgm_frame(path, options.pgm);
    if (ext == ".csv" || ext == ".tsv" || ext == ".txt") {
        return read_csv_frame(path, options.value_scale);
    }
    throw InputError("depth", path, "",
                     "unknown depth frame format \"" + ext + "\" (csv, tsv, txt, png, npy, pgm)");
}

void write_csv_frame(const std::string& path, const DepthFrame& frame, int decimals) {
    std::string out;
    out.reserve(frame.mm.size() * (5 + decimals));
    char buf[32];
    for (int y = 0; y < frame.height; ++y) {
        for (int x = 0; x < frame.width; ++x) {
            if (x) out += ',';
            float v = frame.at(x, y);
            auto res =
                v > 0 ? std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, decimals)
                      : std::to_chars(buf, buf + sizeof buf, 0);
            out.append(buf, res.ptr);
        }
        out += '\n';
    }
    write_file_atomic(path, out);
}

}  // namespace floorscan::depth
