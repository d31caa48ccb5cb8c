#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include "floorscan/core/error.h"
#include "floorscan/io/formats.h"
#include "floorscan/io/gz_input.h"
#include "floorscan/io/xyz_parse.h"

namespace floorscan::io::detail {

namespace {

enum Role { kX, kY, kZ, kI, kR, kG, kB, kNx, kNy, kNz, kRoles };
const char* const kRoleNames[kRoles] = {"x",     "y",    "z",  "intensity", "red",
                                        "green", "blue", "nx", "ny",        "nz"};

constexpr std::size_t kSniffLines = 200;
constexpr std::size_t kSampleLines = 64;
constexpr double kOriginThreshold = 1e4;

struct Layout {
    char delimiter = 0;                                                  // 0: blanks (spaces, tabs)
    bool decimal_comma = false;                                          // "1,5;2,25;0,75"
    int columns = 0;                                                     // tokens in a data line
    int role_column[kRoles] = {-1, -1, -1, -1, -1, -1, -1, -1, -1, -1};  // -1: absent
    bool color_unit = false;                                             // colours given as 0..1
    std::uint64_t pts_count = 0;                                         // PTS count line
    bool pts = false;
    bool uos = false;  // 3DTK "W x H" raster line
    std::vector<std::string> names;
};

std::string lower(std::string_view s) {
    std::string out(s);
    for (auto& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return out;
}

std::string_view trim(std::string_view s) {
    while (!s.empty() && is_blank(s.front())) s.remove_prefix(1);
    while (!s.empty() && is_blank(s.back())) s.remove_suffix(1);
    return s;
}

std::vector<std::string_view> split(std::string_view line, char delimiter) {
    std::vector<std::string_view> out;
    if (delimiter == 0) {
        std::size_t i = 0;
        while (i < line.size()) {
            while (i < line.size() && is_blank(line[i])) ++i;
            std::size_t j = i;
            while (j < line.size() && !is_blank(line[j])) ++j;
            if (j > i) out.push_back(line.substr(i, j - i));
            i = j;
        }
    } else {
        std::size_t i = 0;
        while (true) {
            std::size_t j = line.find(delimiter, i);
            out.push_back(trim(line.substr(i, j == std::string_view::npos ? j : j - i)));
            if (j == std::string_view::npos) break;
            i = j + 1;
        }
    }
    return out;
}

bool token_number(std::string_view t, bool decimal_comma, double& v) {
    std::string tmp;
    if (decimal_comma) {
        tmp.assign(t);
        std::replace(tmp.begin(), tmp.end(), ',', '.');
        t = tmp;
    }
    if (t.empty()) return false;
    const char* end = parse_number(t.data(), t.data() + t.size(), v);
    return end == t.data() + t.size();
}

bool is_integer_token(std::string_view t) {
    if (t.empty() || t.size() > 18) return false;
    return std::all_of(t.begin(), t.end(), [](char c) { return c >= '0' && c <= '9'; });
}

char guess_delimiter(std::string_view line) {
    if (line.find(';') != std::string_view::npos) return ';';
    if (line.find(',') != std::string_view::npos) return ',';
    return 0;
}

// Maps a header name to a role: x, X, px_world, pos_x, "//X", normal_x, red, intensity, ...
int role_of(std::string_view raw) {
    std::string n = lower(trim(raw));
    n.erase(std::remove_if(n.begin(), n.end(), [](char c) { return c == '"' || c == '\''; }),
            n.end());
    while (!n.empty() && (n.front() == '/' || n.front() == '#')) n.erase(n.begin());
    for (const char* suffix : {"_world", "_m", "_mm", "_cm", "[m]", "(m)"}) {
        std::size_t len = std::strlen(suffix);
        if (n.size() > len && n.compare(n.size() - len, len, suffix) == 0) n.resize(n.size() - len);
    }
    for (const char* prefix : {"position_", "point_", "pos_", "world_", "scalar_"}) {
        std::size_t len = std::strlen(prefix);
        if (n.size() > len && n.compare(0, len, prefix) == 0) n.erase(0, len);
    }
    if (n == "x" || n == "px") return kX;
    if (n == "y" || n == "py") return kY;
    if (n == "z" || n == "pz") return kZ;
    if (n == "i" || n == "intensity" || n == "reflectance" || n == "remission" ||
        n == "amplitude") {
        return kI;
    }
    if (n == "r" || n == "red") return kR;
    if (n == "g" || n == "green") return kG;
    if (n == "b" || n == "blue") return kB;
    if (n == "nx" || n == "normal_x" || n == "normalx" || n == "n_x") return kNx;
    if (n == "ny" || n == "normal_y" || n == "normaly" || n == "n_y") return kNy;
    if (n == "nz" || n == "normal_z" || n == "normalz" || n == "n_z") return kNz;
    return -1;
}

struct ColumnStats {
    bool numeric = true;
    bool integer = true;
    double lo = HUGE_VAL, hi = -HUGE_VAL;
};

bool rgb_like(const std::vector<ColumnStats>& s, int from) {
    for (int c = from; c < from + 3; ++c) {
        const auto& k = s[static_cast<std::size_t>(c)];
        if (!k.numeric || !k.integer || k.lo < 0 || k.hi > 255) return false;
    }
    return true;
}

bool normal_like(const std::vector<std::vector<double>>& rows, const std::vector<ColumnStats>& s,
                 int from) {
    for (int c = from; c < from + 3; ++c) {
        const auto& k = s[static_cast<std::size_t>(c)];
        if (!k.numeric || k.lo < -1.001 || k.hi > 1.001) return false;
    }
    std::size_t unit = 0;
    for (const auto& r : rows) {
        auto f = static_cast<std::size_t>(from);
        double len = std::sqrt(r[f] * r[f] + r[f + 1] * r[f + 1] + r[f + 2] * r[f + 2]);
        if (std::abs(len - 1.0) < 0.05) ++unit;
    }
    return unit * 10 >= rows.size() * 9;
}

// The sample lines of the file's head: the data rows (each token's value, 0 if not numeric), the
// header names of a named-column line or comment, and the delimiter, PTS count and 3DTK raster
// line found in `layout`.
struct Sample {
    std::vector<std::string_view> header;
    std::vector<std::vector<double>> rows;
    std::size_t lines = 0;
};

// A comment naming x, y and z before any data is the header ("# x y z intensity").
void read_comment_header(std::string_view line, Sample& sample) {
    std::string_view body = line;
    while (!body.empty() && (body[0] == '#' || body[0] == '%' || body[0] == '/'))
        body.remove_prefix(1);
    auto names = split(trim(body), guess_delimiter(body));
    int found = 0;
    for (auto n : names) found += role_of(n) >= 0 && role_of(n) <= kZ;
    if (found == 3 && sample.rows.empty()) sample.header = names;
}

// One non-empty, non-comment line: a PTS count, a 3DTK raster line, a header or a data row.
void read_sample_line(std::string_view line, Layout& layout, Sample& sample) {
    char delimiter = guess_delimiter(line);
    auto tokens = split(line, delimiter);
    if (sample.rows.empty() && tokens.size() == 1 && is_integer_token(tokens[0]) && !layout.pts) {
        layout.pts = true;
        layout.pts_count = std::stoull(std::string(tokens[0]));
        return;
    }
    if (sample.rows.empty() && tokens.size() == 3 && is_integer_token(tokens[0]) &&
        lower(tokens[1]) == "x" && is_integer_token(tokens[2])) {
        layout.uos = true;
        return;
    }
    int numeric = 0;
    bool comma_decimal = delimiter == ';' && line.find(',') != std::string_view::npos &&
                         line.find('.') == std::string_view::npos;
    std::vector<double> values(tokens.size(), 0.0);
    for (std::size_t t = 0; t < tokens.size(); ++t) {
        numeric += token_number(tokens[t], comma_decimal, values[t]);
    }
    if (numeric < 3) {
        if (sample.rows.empty()) sample.header = tokens;
        return;
    }
    if (sample.rows.empty()) {
        layout.delimiter = delimiter;
        layout.decimal_comma = comma_decimal;
        layout.columns = static_cast<int>(tokens.size());
    } else if (static_cast<int>(tokens.size()) != layout.columns || delimiter != layout.delimiter) {
        return;
    }
    sample.rows.push_back(values);
}

Sample read_sample(std::string_view head, Layout& layout) {
    Sample sample;
    std::size_t pos = 0;
    while (pos < head.size() && sample.lines < kSniffLines && sample.rows.size() < kSampleLines) {
        std::size_t eol = head.find('\n', pos);
        if (eol == std::string_view::npos) {
            // A partial last line of the sniffed head is not used unless it is the whole file.
            if (head.size() >= (64u << 10)) break;
            eol = head.size();
        }
        std::string_view line = trim(head.substr(pos, eol - pos));
        pos = eol + 1;
        ++sample.lines;
        if (line.empty()) continue;
        bool comment = line[0] == '#' || line[0] == '%' ||
                       (line.size() > 1 && line[0] == '/' && line[1] == '/');
        if (comment) {
            read_comment_header(line, sample);
        } else {
            read_sample_line(line, layout, sample);
        }
    }
    return sample;
}

// Named columns take their roles from the header when it names x, y and z.
void apply_header(std::vector<std::string_view> header, Layout& layout) {
    if (header.empty()) return;
    // A header line is tokenised with the data's delimiter when it has one.
    if (layout.delimiter != 0 && header.size() == 1) header = split(header[0], layout.delimiter);
    Layout named = layout;
    for (std::size_t c = 0; c < header.size() && static_cast<int>(c) < layout.columns; ++c) {
        int role = role_of(header[c]);
        if (role >= 0 && named.role_column[role] < 0) named.role_column[role] = static_cast<int>(c);
    }
    if (named.role_column[kX] >= 0 && named.role_column[kY] >= 0 && named.role_column[kZ] >= 0) {
        layout = named;
        for (auto h : header) layout.names.emplace_back(trim(h));
    }
}

std::vector<ColumnStats> column_stats(const std::vector<std::vector<double>>& rows, int columns) {
    std::vector<ColumnStats> stats(static_cast<std::size_t>(columns));
    for (const auto& row : rows) {
        for (std::size_t c = 0; c < stats.size(); ++c) {
            double v = row[c];
            stats[c].lo = std::min(stats[c].lo, v);
            stats[c].hi = std::max(stats[c].hi, v);
            if (v != std::floor(v)) stats[c].integer = false;
        }
    }
    return stats;
}

// Unnamed columns: x y z first, then intensity, colour and normals told apart by the column
// count and the values (0-255 integers are colour, unit vectors are normals).
void guess_roles(const std::vector<std::vector<double>>& rows,
                 const std::vector<ColumnStats>& stats, Layout& layout) {
    layout.role_column[kX] = 0;
    layout.role_column[kY] = 1;
    layout.role_column[kZ] = 2;
    auto set3 = [&](int first_role, int from) {
        for (int k = 0; k < 3; ++k) layout.role_column[first_role + k] = from + k;
    };
    const int n = layout.columns;
    if (n == 4) {
        layout.role_column[kI] = 3;
    } else if (n == 6) {
        if (normal_like(rows, stats, 3)) {
            set3(kNx, 3);
        } else if (rgb_like(stats, 3)) {
            set3(kR, 3);
        }
    } else if (n == 7 && rgb_like(stats, 4)) {
        layout.role_column[kI] = 3;
        set3(kR, 4);
    } else if (n == 9 && rgb_like(stats, 3) && normal_like(rows, stats, 6)) {
        set3(kR, 3);
        set3(kNx, 6);
    } else if (n == 10 && rgb_like(stats, 4) && normal_like(rows, stats, 7)) {
        layout.role_column[kI] = 3;
        set3(kR, 4);
        set3(kNx, 7);
    }
    for (int c = 0; c < n; ++c) {
        std::string name = "col" + std::to_string(c + 1);
        for (int role = 0; role < kRoles; ++role) {
            if (layout.role_column[role] == c) name = kRoleNames[role];
        }
        layout.names.push_back(name);
    }
}

// Colour and normals count only as whole triples; colour columns all within 0..1 and not all
// integers are unit-range floats.
void finish_triples(const std::vector<ColumnStats>& stats, Layout& layout) {
    if (layout.role_column[kR] >= 0 && layout.role_column[kG] >= 0 && layout.role_column[kB] >= 0) {
        bool unit = true, all_integer = true;
        for (int role : {kR, kG, kB}) {
            const auto& s = stats[static_cast<std::size_t>(layout.role_column[role])];
            unit = unit && s.lo >= 0 && s.hi <= 1.0;
            all_integer = all_integer && s.integer;
        }
        layout.color_unit = unit && !all_integer;
    } else {
        layout.role_column[kR] = layout.role_column[kG] = layout.role_column[kB] = -1;
    }
    if (layout.role_column[kNx] < 0 || layout.role_column[kNy] < 0 || layout.role_column[kNz] < 0) {
        layout.role_column[kNx] = layout.role_column[kNy] = layout.role_column[kNz] = -1;
    }
}

// Finds the delimiter, header, PTS count or 3DTK raster line, and the column roles from the
// first lines of the file.
Layout sniff(const std::string& path, std::string_view head) {
    Layout layout;
    Sample sample = read_sample(head, layout);
    if (sample.rows.empty()) {
        throw FormatError("io", path, at_line(std::max<std::size_t>(1, sample.lines)),
                          "no line with three numeric columns: not a point list (expected "
                          "\"x y z ...\" per line)");
    }
    apply_header(sample.header, layout);
    auto stats = column_stats(sample.rows, layout.columns);
    if (layout.role_column[kX] < 0) guess_roles(sample.rows, stats, layout);
    finish_triples(stats, layout);
    return layout;
}

class XyzReader {
public:
    XyzReader(const std::string& path, PointSink& sink, const ReadOptions& options, FileInfo& info,
              const Layout& layout)
        : path_(path), sink_(sink), options_(options), info_(info), layout_(layout) {
        std::fill(std::begin(column_role_), std::end(column_role_), -1);
        max_column_ = 0;
        for (int role = 0; role < kRoles; ++role) {
            int c = layout.role_column[role];
            if (c < 0) continue;
            if ((role == kI && !options.keep_intensities) ||
                ((role == kR || role == kG || role == kB) && !options.keep_colors) ||
                ((role == kNx || role == kNy || role == kNz) && !options.keep_normals)) {
                continue;
            }
            column_role_[c] = role;
            max_column_ = std::max(max_column_, c);
        }
        intensity_ =
            column_role_[std::max(0, layout.role_column[kI])] == kI && layout.role_column[kI] >= 0;
        colors_ = layout.role_column[kR] >= 0 && column_role_[layout.role_column[kR]] == kR;
        normals_ = layout.role_column[kNx] >= 0 && column_role_[layout.role_column[kNx]] == kNx;
        chunk_.positions.reserve(options.chunk_points);
    }

    void line(const char* p, const char* end, std::uint64_t line_no) {
        while (p < end && is_blank(*p)) ++p;
        while (end > p && is_blank(end[-1])) --end;
        if (p == end) return;
        char first = *p;
        if (first == '#' || first == '%' || (first == '/' && end - p > 1 && p[1] == '/')) return;
        if (before_data_) {
            // Lines before the first data line were classified by sniff(): header, count, raster.
            if (!is_data_line(p, end)) return;
            before_data_ = false;
        }
        double v[kRoles];
        const char delimiter = layout_.delimiter;
        int column = 0;
        const char* s = p;
        for (; column <= max_column_; ++column) {
            while (s < end && (*s == ' ' || *s == '\t')) ++s;
            if (s >= end) {
                if (column == 1 && layout_.pts && is_integer_token(std::string_view(p, end - p))) {
                    // A further PTS block starts with its own count line.
                    pts_declared_ += std::stoull(std::string(p, end));
                    return;
                }
                throw FormatError("io", path_, at_line(line_no),
                                  "expected " + std::to_string(max_column_ + 1) +
                                      " columns, found " + std::to_string(column));
            }
            int role = column_role_[column];
            if (role >= 0) {
                const char* after;
                if (layout_.decimal_comma) {
                    after = parse_comma_decimal(s, end, v[role]);
                } else {
                    after = parse_number(s, end, v[role]);
                }
                if (!after || (after < end && !is_blank(*after) && *after != delimiter)) {
                    std::size_t len = 0;
                    while (s + len < end && !is_blank(s[len]) && s[len] != delimiter && len < 24)
                        ++len;
                    throw FormatError("io", path_, at_line(line_no),
                                      "expected a number in column " + std::to_string(column + 1) +
                                          ", found \"" + std::string(s, len) + "\"");
                }
                s = after;
            } else if (delimiter == 0) {
                while (s < end && !is_blank(*s)) ++s;
            } else {
                while (s < end && *s != delimiter) ++s;
            }
            if (delimiter != 0 && column < max_column_) {
                while (s < end && (*s == ' ' || *s == '\t')) ++s;
                if (s >= end || *s != delimiter) {
                    throw FormatError("io", path_, at_line(line_no),
                                      "expected " + std::to_string(max_column_ + 1) +
                                          " columns, found " + std::to_string(column + 1));
                }
                ++s;
            }
        }
        ++lines_;
        if (!std::isfinite(v[kX]) || !std::isfinite(v[kY]) || !std::isfinite(v[kZ])) {
            ++info_.dropped_invalid;
            return;
        }
        if (!origin_set_) {
            origin_set_ = true;
            for (int k = 0; k < 3; ++k) {
                if (std::abs(v[k]) > kOriginThreshold)
                    origin_[k] = std::round(v[k] / 1000.0) * 1000.0;
            }
            chunk_.origin = origin_;
        }
        chunk_.positions.emplace_back(static_cast<float>(v[kX] - origin_.x()),
                                      static_cast<float>(v[kY] - origin_.y()),
                                      static_cast<float>(v[kZ] - origin_.z()));
        if (intensity_) chunk_.intensities.push_back(static_cast<float>(v[kI]));
        if (colors_) {
            double scale = layout_.color_unit ? 255.0 : 1.0;
            chunk_.colors.push_back(
                {to_u8(v[kR] * scale), to_u8(v[kG] * scale), to_u8(v[kB] * scale)});
        }
        if (normals_) {
            chunk_.normals.emplace_back(static_cast<float>(v[kNx]), static_cast<float>(v[kNy]),
                                        static_cast<float>(v[kNz]));
        }
        if (chunk_.positions.size() >= options_.chunk_points) flush();
    }

    void flush() {
        if (chunk_.empty()) return;
        info_.points += chunk_.size();
        sink_.consume(chunk_);
        chunk_.clear();
    }

    std::uint64_t lines() const { return lines_; }
    std::uint64_t pts_declared() const { return pts_declared_; }

private:
    static std::uint8_t to_u8(double v) {
        if (!(v > 0)) return 0;
        if (v >= 255) return 255;
        return static_cast<std::uint8_t>(std::lround(v));
    }

    // The first data line is the first with three numbers (headers and count lines come first).
    bool is_data_line(const char* p, const char* end) const {
        auto tokens =
            split(std::string_view(p, static_cast<std::size_t>(end - p)), layout_.delimiter);
        if (static_cast<int>(tokens.size()) < 3) return false;
        int numeric = 0;
        double v;
        for (auto t : tokens) numeric += token_number(t, layout_.decimal_comma, v);
        return numeric >= 3;
    }

    const char* parse_comma_decimal(const char* s, const char* end, double& v) const {
        char buf[64];
        std::size_t len = 0;
        while (s + len < end && s[len] != ';' && !is_blank(s[len]) && len < sizeof buf) {
            buf[len] = s[len] == ',' ? '.' : s[len];
            ++len;
        }
        const char* after = parse_number(buf, buf + len, v);
        if (!after) return nullptr;
        return s + (after - buf);
    }

    const std::string& path_;
    PointSink& sink_;
    const ReadOptions& options_;
    FileInfo& info_;
    const Layout& layout_;
    int column_role_[256 + 1];
    int max_column_;
    bool intensity_ = false, colors_ = false, normals_ = false;
    bool before_data_ = true;
    bool origin_set_ = false;
    Vec3d origin_ = Vec3d::Zero();
    PointCloud chunk_;
    std::uint64_t lines_ = 0;
    std::uint64_t pts_declared_ = 0;
};

bool has_extension(const std::string& path, const char* ext) {
    std::string p = lower(path);
    if (p.size() > 3 && p.compare(p.size() - 3, 3, ".gz") == 0) p.resize(p.size() - 3);
    std::size_t len = std::strlen(ext);
    return p.size() >= len && p.compare(p.size() - len, len, ext) == 0;
}

}  // namespace

void read_xyz(const std::string& path, PointSink& sink, const ReadOptions& options,
              FileInfo& info) {
    ByteSource source(path);
    info.format = Format::kXyz;
    info.gzip = source.gzip();
    std::string_view block = source.next();
    if (block.empty()) throw InputError("io", path, "", "the file is empty");
    Layout layout = sniff(path, block.substr(0, 64u << 10));
    if (layout.columns > 256) {
        throw FormatError("io", path, "", "more than 256 columns per line");
    }
    std::string delimiter = layout.delimiter == ','   ? "comma-separated"
                            : layout.delimiter == ';' ? "semicolon-separated"
                                                      : "whitespace-separated";
    info.encoding = "ascii " + delimiter;
    if (layout.pts) info.encoding += ", PTS count line";
    if (layout.uos || has_extension(path, ".3d")) {
        // 3DTK's uos format is left-handed with y up (3DTK documentation, scanio).
        info.encoding += ", 3DTK uos";
        info.left_handed = true;
    }
    info.fields = layout.names;
    // A count line is checked against the bytes that could hold it before anyone reserves
    // memory for it: a point line takes at least 6 bytes ("0 0 0\n"), and zlib expands by at
    // most about 1032:1.
    const double max_points =
        static_cast<double>(source.file_size()) / 6.0 * (source.gzip() ? 1032.0 : 1.0);
    if (layout.pts && static_cast<double>(layout.pts_count) > max_points) {
        throw FormatError("io", path, at_line(1),
                          "the PTS count line declares " + std::to_string(layout.pts_count) +
                              " points, more than a file of " + std::to_string(source.file_size()) +
                              " bytes can hold");
    }
    info.declared_points = layout.pts_count;
    XyzReader reader(path, sink, options, info, layout);
    sink.begin(info);

    std::string carry;
    std::uint64_t line_no = 0;
    while (!block.empty()) {
        const char* p = block.data();
        const char* end = p + block.size();
        if (!carry.empty()) {
            const char* nl = static_cast<const char*>(std::memchr(p, '\n', block.size()));
            const char* stop = nl ? nl : end;
            carry.append(p, stop);
            if (carry.size() > (64u << 20)) {
                throw FormatError("io", path, at_line(line_no + 1), "line longer than 64 MiB");
            }
            if (!nl) {
                block = source.next();
                continue;
            }
            reader.line(carry.data(), carry.data() + carry.size(), ++line_no);
            carry.clear();
            p = nl + 1;
        }
        while (p < end) {
            const char* nl =
                static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(end - p)));
            if (!nl) break;
            reader.line(p, nl, ++line_no);
            p = nl + 1;
        }
        if (p < end) carry.assign(p, end);
        block = source.next();
    }
    if (!carry.empty()) reader.line(carry.data(), carry.data() + carry.size(), ++line_no);
    reader.flush();
    std::uint64_t declared = layout.pts_count + reader.pts_declared();
    if (layout.pts && declared != reader.lines()) {
        throw FormatError("io", path, at_line(line_no),
                          "the PTS count line declares " + std::to_string(declared) +
                              " points but the file has " + std::to_string(reader.lines()));
    }
    if (info.points == 0) {
        throw InputError(
            "io", path, at_line(line_no),
            "no valid points (" + std::to_string(info.dropped_invalid) + " dropped as NaN/Inf)");
    }
    sink.end(info);
}

}  // namespace floorscan::io::detail
