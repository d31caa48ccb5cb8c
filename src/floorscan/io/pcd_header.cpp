#include "floorscan/io/pcd_header.h"

#include <cmath>
#include <string_view>

#include "floorscan/core/error.h"
#include "floorscan/io/header_text.h"

namespace floorscan::io::detail {

PcdHeader parse_pcd_header(const std::string& path, const char* data, std::size_t size) {
    PcdHeader h;
    HeaderLines lines(data, size);
    std::string_view line;
    std::uint64_t line_no = 0;
    bool have_size = false, have_type = false, have_count = false, have_width = false;
    bool have_height = false, have_points = false;
    std::uint64_t size_line = 0, type_line = 0, count_line = 0;
    auto fail_at = [&](std::uint64_t line, const std::string& what) -> void {
        throw FormatError("io", path, at_line(line), what);
    };
    auto fail = [&](const std::string& what) -> void { fail_at(line_no, what); };
    std::vector<std::size_t> sizes, counts;
    std::vector<char> types;

    while (true) {
        if (!lines.next(&line)) fail("the PCD header ends without a DATA line");
        line_no = lines.line_no();
        std::size_t first = line.find_first_not_of(" \t");
        if (first == std::string_view::npos) continue;
        if (line[first] == '#') {
            std::string_view c = line.substr(first + 1);
            std::size_t b = c.find_first_not_of(" \t");
            h.comments.emplace_back(b == std::string_view::npos ? std::string_view() : c.substr(b));
            continue;
        }
        auto t = split_words(line);
        const std::string_view key = t[0];
        const std::size_t nargs = t.size() - 1;
        if (key == "VERSION") {
            continue;
        } else if (key == "FIELDS" || key == "COLUMNS") {
            if (nargs == 0) fail("FIELDS names no field");
            if (!h.fields.empty()) fail("second FIELDS line");
            for (std::size_t i = 1; i < t.size(); ++i)
                h.fields.push_back({std::string(t[i]), 4, 'F', 1});
            h.fields_line = line_no;
        } else if (key == "SIZE") {
            sizes.clear();
            for (std::size_t i = 1; i < t.size(); ++i) {
                std::size_t v = 0;
                if (!parse_whole(t[i], v) || (v != 1 && v != 2 && v != 4 && v != 8)) {
                    fail("SIZE " + std::string(t[i].substr(0, 20)) + " is not 1, 2, 4 or 8");
                }
                sizes.push_back(v);
            }
            have_size = true;
            size_line = line_no;
        } else if (key == "TYPE") {
            types.clear();
            for (std::size_t i = 1; i < t.size(); ++i) {
                if (t[i].size() != 1 || (t[i][0] != 'I' && t[i][0] != 'U' && t[i][0] != 'F')) {
                    fail("unknown TYPE \"" + std::string(t[i].substr(0, 20)) +
                         "\" (expected I, U or F)");
                }
                types.push_back(t[i][0]);
            }
            have_type = true;
            type_line = line_no;
        } else if (key == "COUNT") {
            counts.clear();
            for (std::size_t i = 1; i < t.size(); ++i) {
                std::size_t v = 0;
                if (!parse_whole(t[i], v) || v == 0 || v > (1u << 20)) {
                    fail("COUNT " + std::string(t[i].substr(0, 20)) + " is not a positive count");
                }
                counts.push_back(v);
            }
            have_count = true;
            count_line = line_no;
        } else if (key == "WIDTH" || key == "HEIGHT" || key == "POINTS") {
            if (nargs != 1) fail("expected \"" + std::string(key) + " <count>\"");
            std::uint64_t v = 0;
            if (!parse_whole(t[1], v)) {
                fail(std::string(key) + ": expected a non-negative count, found \"" +
                     std::string(t[1].substr(0, 20)) + "\"");
            }
            if (key == "POINTS") {
                h.points = v;
                have_points = true;
            } else {
                if (v > 0xffffffffu)
                    fail(std::string(key) + " " + std::to_string(v) + " is too large");
                (key == "WIDTH" ? h.width : h.height) = static_cast<std::uint32_t>(v);
                (key == "WIDTH" ? have_width : have_height) = true;
            }
        } else if (key == "VIEWPOINT") {
            if (nargs != 7) fail("expected \"VIEWPOINT tx ty tz qw qx qy qz\"");
            for (std::size_t i = 0; i < 7; ++i) {
                double v = 0;
                if (!parse_whole(t[i + 1], v) || !std::isfinite(v)) {
                    fail("VIEWPOINT value \"" + std::string(t[i + 1].substr(0, 20)) +
                         "\" is not a number");
                }
                h.viewpoint[i] = v;
            }
        } else if (key == "DATA") {
            if (nargs != 1) fail("expected \"DATA ascii|binary|binary_compressed\"");
            static const std::pair<const char*, PcdData> kEncodings[] = {
                {"ascii", PcdData::kAscii},
                {"binary", PcdData::kBinary},
                {"binary_compressed", PcdData::kBinaryCompressed}};
            if (!lookup_name(t[1], kEncodings, h.data)) {
                fail("unknown DATA encoding \"" + std::string(t[1].substr(0, 30)) +
                     "\" (expected ascii, binary or binary_compressed)");
            }
            h.data_offset = lines.offset();
            h.data_line = line_no + 1;
            break;
        } else {
            fail("unknown PCD header keyword \"" + std::string(key.substr(0, 30)) + "\"");
        }
    }

    if (h.fields.empty()) fail_at(line_no, "the PCD header has no FIELDS line");
    if (!have_size) fail_at(line_no, "the PCD header has no SIZE line");
    if (!have_type) fail_at(line_no, "the PCD header has no TYPE line");
    auto check_len = [&](std::size_t n, std::uint64_t line, const char* what) {
        if (n != h.fields.size()) {
            fail_at(line, std::string(what) + " lists " + std::to_string(n) + " values for " +
                              std::to_string(h.fields.size()) + " FIELDS");
        }
    };
    check_len(sizes.size(), size_line, "SIZE");
    check_len(types.size(), type_line, "TYPE");
    if (have_count) check_len(counts.size(), count_line, "COUNT");
    for (std::size_t i = 0; i < h.fields.size(); ++i) {
        auto& f = h.fields[i];
        f.size = sizes[i];
        f.type = types[i];
        f.count = have_count ? counts[i] : 1;
        if (f.type == 'F' && f.size != 4 && f.size != 8) {
            fail_at(type_line, "field " + f.name + ": TYPE F needs SIZE 4 or 8, not " +
                                   std::to_string(f.size));
        }
    }
    if (!have_height) h.height = 1;
    if (!have_width) {
        if (!have_points) fail_at(line_no, "the PCD header has neither WIDTH nor POINTS");
        if (h.points > 0xffffffffu)
            fail_at(line_no, "POINTS " + std::to_string(h.points) + " is too large");
        h.width = static_cast<std::uint32_t>(h.points);
        h.height = 1;
    }
    const std::uint64_t wh = std::uint64_t{h.width} * h.height;
    if (!have_points) {
        h.points = wh;
    } else if (h.points != wh) {
        fail_at(line_no, "POINTS " + std::to_string(h.points) +
                             " disagrees with WIDTH x HEIGHT = " + std::to_string(h.width) + " x " +
                             std::to_string(h.height));
    }
    return h;
}

}  // namespace floorscan::io::detail
