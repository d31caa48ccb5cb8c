#include "floorscan/io/ply_header.h"

#include <string_view>

#include "floorscan/core/error.h"
#include "floorscan/io/header_text.h"

namespace floorscan::io::detail {

namespace {

bool parse_type(std::string_view name, PlyType& out) {
    static constexpr std::pair<const char*, PlyType> kTypes[] = {
        {"char", PlyType::kInt8},      {"int8", PlyType::kInt8},
        {"uchar", PlyType::kUint8},    {"uint8", PlyType::kUint8},
        {"short", PlyType::kInt16},    {"int16", PlyType::kInt16},
        {"ushort", PlyType::kUint16},  {"uint16", PlyType::kUint16},
        {"int", PlyType::kInt32},      {"int32", PlyType::kInt32},
        {"uint", PlyType::kUint32},    {"uint32", PlyType::kUint32},
        {"float", PlyType::kFloat32},  {"float32", PlyType::kFloat32},
        {"double", PlyType::kFloat64}, {"float64", PlyType::kFloat64},
    };
    return lookup_name(name, kTypes, out);
}

std::string_view rest_after_keyword(std::string_view line, std::size_t keyword_len) {
    std::string_view rest = line.substr(keyword_len);
    while (!rest.empty() && (rest.front() == ' ' || rest.front() == '\t')) rest.remove_prefix(1);
    return rest;
}

}  // namespace

PlyHeader parse_ply_header(const std::string& path, const char* data, std::size_t size) {
    PlyHeader header;
    HeaderLines lines(data, size);
    std::string_view line;
    std::uint64_t line_no = 0;
    bool have_format = false;
    auto fail = [&](const std::string& what) -> void {
        throw FormatError("io", path, at_line(line_no), what);
    };
    while (true) {
        if (!lines.next(&line)) fail("the PLY header ends without end_header");
        line_no = lines.line_no();
        if (line_no == 1) {
            if (line != "ply") fail("expected the magic line \"ply\"");
            continue;
        }
        auto tokens = split_words(line);
        if (tokens.empty()) continue;
        const std::string_view key = tokens[0];
        if (key == "comment") {
            header.comments.emplace_back(rest_after_keyword(line, line.find("comment") + 7));
        } else if (key == "obj_info") {
            header.comments.emplace_back(rest_after_keyword(line, line.find("obj_info") + 8));
        } else if (key == "format") {
            if (have_format) fail("second format line");
            if (tokens.size() != 3) fail("expected \"format <encoding> 1.0\"");
            static constexpr std::pair<const char*, PlyEncodingKind> kEncodings[] = {
                {"ascii", PlyEncodingKind::kAscii},
                {"binary_little_endian", PlyEncodingKind::kBinaryLittleEndian},
                {"binary_big_endian", PlyEncodingKind::kBinaryBigEndian}};
            if (!lookup_name(tokens[1], kEncodings, header.encoding)) {
                fail("unknown PLY encoding \"" + std::string(tokens[1]) +
                     "\" (expected ascii, binary_little_endian or binary_big_endian)");
            }
            if (tokens[2] != "1.0" && tokens[2] != "1") {
                fail("unsupported PLY version " + std::string(tokens[2]) + " (expected 1.0)");
            }
            have_format = true;
        } else if (key == "element") {
            if (!have_format) fail("element before the format line");
            if (tokens.size() != 3) fail("expected \"element <name> <count>\"");
            PlyElement e;
            e.name = std::string(tokens[1]);
            e.line = line_no;
            if (!parse_whole(tokens[2], e.count)) {
                fail("element " + e.name + ": expected a non-negative count, found \"" +
                     std::string(tokens[2]) + "\"");
            }
            header.elements.push_back(std::move(e));
        } else if (key == "property") {
            if (header.elements.empty()) fail("property before any element");
            PlyProperty p;
            if (tokens.size() >= 2 && tokens[1] == "list") {
                if (tokens.size() != 5)
                    fail("expected \"property list <count type> <item type> <name>\"");
                if (!parse_type(tokens[2], p.count_type)) {
                    fail("unknown PLY type \"" + std::string(tokens[2]) + "\"");
                }
                if (!ply_type_is_integer(p.count_type))
                    fail("a list count type must be an integer type");
                if (!parse_type(tokens[3], p.type))
                    fail("unknown PLY type \"" + std::string(tokens[3]) + "\"");
                p.is_list = true;
                p.name = std::string(tokens[4]);
            } else {
                if (tokens.size() != 3) fail("expected \"property <type> <name>\"");
                if (!parse_type(tokens[1], p.type))
                    fail("unknown PLY type \"" + std::string(tokens[1]) + "\"");
                p.name = std::string(tokens[2]);
            }
            header.elements.back().properties.push_back(std::move(p));
        } else if (key == "end_header") {
            if (!have_format) fail("end_header before the format line");
            header.data_offset = lines.offset();
            header.data_line = line_no + 1;
            return header;
        } else {
            fail("unknown header keyword \"" + std::string(key.substr(0, 40)) + "\"");
        }
    }
}

}  // namespace floorscan::io::detail
