#include "floorscan/io/pcd_header.h"

#include <cmath>
#include <optional>
#include <string_view>

#include "floorscan/core/error.h"
#include "floorscan/io/header_text.h"

namespace floorscan::io::detail {
namespace {

// One per-field list (SIZE, TYPE or COUNT) and the line that declared it.
template <typename T>
struct FieldList {
    std::vector<T> values;
    std::uint64_t line = 0;
    bool seen = false;
};

// Reads the header one keyword line at a time (PCL's PCD v0.7: keywords in any order, comments
// anywhere, DATA last), then checks the lists against FIELDS.
class PcdHeaderParser {
public:
    PcdHeaderParser(const std::string& path, const char* data, std::size_t size)
        : path_(path), lines_(data, size) {}

    PcdHeader parse() {
        while (!read_line()) {
        }
        check_fields();
        check_extent();
        return h_;
    }

private:
    [[noreturn]] void fail_at(std::uint64_t line, const std::string& what) const {
        throw FormatError("io", path_, at_line(line), what);
    }
    [[noreturn]] void fail(const std::string& what) const { fail_at(line_no_, what); }

    // One header line; true at the DATA line, which ends the header.
    bool read_line() {
        std::string_view line;
        if (!lines_.next(&line)) fail("the PCD header ends without a DATA line");
        line_no_ = lines_.line_no();
        std::size_t first = line.find_first_not_of(" \t");
        if (first == std::string_view::npos) return false;
        if (line[first] == '#') {
            std::string_view c = line.substr(first + 1);
            std::size_t b = c.find_first_not_of(" \t");
            h_.comments.emplace_back(b == std::string_view::npos ? std::string_view()
                                                                 : c.substr(b));
            return false;
        }
        auto t = split_words(line);
        const std::string_view key = t[0];
        if (key == "VERSION") return false;
        if (key == "FIELDS" || key == "COLUMNS") {
            read_fields(t);
        } else if (key == "SIZE") {
            read_list(t, sizes_, [&](std::string_view w) { return size_value(w); });
        } else if (key == "TYPE") {
            read_list(t, types_, [&](std::string_view w) { return type_value(w); });
        } else if (key == "COUNT") {
            read_list(t, counts_, [&](std::string_view w) { return count_value(w); });
        } else if (key == "WIDTH" || key == "HEIGHT" || key == "POINTS") {
            read_extent(key, t);
        } else if (key == "VIEWPOINT") {
            read_viewpoint(t);
        } else if (key == "DATA") {
            read_data(t);
            return true;
        } else {
            fail("unknown PCD header keyword \"" + std::string(key.substr(0, 30)) + "\"");
        }
        return false;
    }

    void read_fields(const std::vector<std::string_view>& t) {
        if (t.size() == 1) fail("FIELDS names no field");
        if (!h_.fields.empty()) fail("second FIELDS line");
        for (std::size_t i = 1; i < t.size(); ++i)
            h_.fields.push_back({std::string(t[i]), 4, 'F', 1});
        h_.fields_line = line_no_;
    }

    template <typename T, typename Parse>
    void read_list(const std::vector<std::string_view>& t, FieldList<T>& list, Parse parse) {
        list.values.clear();
        for (std::size_t i = 1; i < t.size(); ++i) list.values.push_back(parse(t[i]));
        list.seen = true;
        list.line = line_no_;
    }

    std::size_t size_value(std::string_view w) const {
        std::size_t v = 0;
        if (!parse_whole(w, v) || (v != 1 && v != 2 && v != 4 && v != 8)) {
            fail("SIZE " + std::string(w.substr(0, 20)) + " is not 1, 2, 4 or 8");
        }
        return v;
    }

    char type_value(std::string_view w) const {
        if (w.size() != 1 || (w[0] != 'I' && w[0] != 'U' && w[0] != 'F')) {
            fail("unknown TYPE \"" + std::string(w.substr(0, 20)) + "\" (expected I, U or F)");
        }
        return w[0];
    }

    std::size_t count_value(std::string_view w) const {
        std::size_t v = 0;
        if (!parse_whole(w, v) || v == 0 || v > (1u << 20)) {
            fail("COUNT " + std::string(w.substr(0, 20)) + " is not a positive count");
        }
        return v;
    }

    void read_extent(std::string_view key, const std::vector<std::string_view>& t) {
        if (t.size() != 2) fail("expected \"" + std::string(key) + " <count>\"");
        std::uint64_t v = 0;
        if (!parse_whole(t[1], v)) {
            fail(std::string(key) + ": expected a non-negative count, found \"" +
                 std::string(t[1].substr(0, 20)) + "\"");
        }
        if (key == "POINTS") {
            points_ = v;
            return;
        }
        if (v > 0xffffffffu) fail(std::string(key) + " " + std::to_string(v) + " is too large");
        (key == "WIDTH" ? width_ : height_) = static_cast<std::uint32_t>(v);
    }

    void read_viewpoint(const std::vector<std::string_view>& t) {
        if (t.size() != 8) fail("expected \"VIEWPOINT tx ty tz qw qx qy qz\"");
        for (std::size_t i = 0; i < 7; ++i) {
            double v = 0;
            if (!parse_whole(t[i + 1], v) || !std::isfinite(v)) {
                fail("VIEWPOINT value \"" + std::string(t[i + 1].substr(0, 20)) +
                     "\" is not a number");
            }
            h_.viewpoint[i] = v;
        }
    }

    void read_data(const std::vector<std::string_view>& t) {
        if (t.size() != 2) fail("expected \"DATA ascii|binary|binary_compressed\"");
        static constexpr std::pair<const char*, PcdData> kEncodings[] = {
            {"ascii", PcdData::kAscii},
            {"binary", PcdData::kBinary},
            {"binary_compressed", PcdData::kBinaryCompressed}};
        if (!lookup_name(t[1], kEncodings, h_.data)) {
            fail("unknown DATA encoding \"" + std::string(t[1].substr(0, 30)) +
                 "\" (expected ascii, binary or binary_compressed)");
        }
        h_.data_offset = lines_.offset();
        h_.data_line = line_no_ + 1;
    }

    template <typename T>
    void check_length(const FieldList<T>& list, const char* what) const {
        if (list.values.size() != h_.fields.size()) {
            fail_at(list.line, std::string(what) + " lists " + std::to_string(list.values.size()) +
                                   " values for " + std::to_string(h_.fields.size()) + " FIELDS");
        }
    }

    void check_fields() {
        if (h_.fields.empty()) fail("the PCD header has no FIELDS line");
        if (!sizes_.seen) fail("the PCD header has no SIZE line");
        if (!types_.seen) fail("the PCD header has no TYPE line");
        check_length(sizes_, "SIZE");
        check_length(types_, "TYPE");
        if (counts_.seen) check_length(counts_, "COUNT");
        for (std::size_t i = 0; i < h_.fields.size(); ++i) {
            auto& f = h_.fields[i];
            f.size = sizes_.values[i];
            f.type = types_.values[i];
            f.count = counts_.seen ? counts_.values[i] : 1;
            if (f.type == 'F' && f.size != 4 && f.size != 8) {
                fail_at(types_.line, "field " + f.name + ": TYPE F needs SIZE 4 or 8, not " +
                                         std::to_string(f.size));
            }
        }
    }

    // WIDTH x HEIGHT and POINTS: either may be missing (an unorganised cloud), never both, and
    // they must agree.
    void check_extent() {
        h_.height = height_.value_or(1);
        if (!width_) {
            if (!points_) fail("the PCD header has neither WIDTH nor POINTS");
            if (*points_ > 0xffffffffu)
                fail("POINTS " + std::to_string(*points_) + " is too large");
            width_ = static_cast<std::uint32_t>(*points_);
            h_.height = 1;
        }
        h_.width = *width_;
        const std::uint64_t wh = std::uint64_t{h_.width} * h_.height;
        h_.points = points_.value_or(wh);
        if (h_.points != wh) {
            fail("POINTS " + std::to_string(h_.points) + " disagrees with WIDTH x HEIGHT = " +
                 std::to_string(h_.width) + " x " + std::to_string(h_.height));
        }
    }

    const std::string& path_;
    HeaderLines lines_;
    std::uint64_t line_no_ = 0;
    PcdHeader h_;
    FieldList<std::size_t> sizes_, counts_;
    FieldList<char> types_;
    std::optional<std::uint32_t> width_, height_;
    std::optional<std::uint64_t> points_;
};

}  // namespace

PcdHeader parse_pcd_header(const std::string& path, const char* data, std::size_t size) {
    return PcdHeaderParser(path, data, size).parse();
}

}  // namespace floorscan::io::detail
