#include "floorscan/export/dxf_entities.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "floorscan/core/version.h"

namespace floorscan::exporter {

namespace {

struct Layer {
    const char* name;
    int colour;  // AutoCAD Colour Index
};
// ACI 7 is black on a white sheet, white on a dark one.
constexpr Layer kLayers[] = {{"WALLS", 7}, {"DOORS", 30},     {"WINDOWS", 4},
                             {"ROOMS", 8}, {"DIMENSIONS", 5}, {"TEXT", 7}};

void header_var(std::ostringstream& out, const char* name) { out << "  9\n" << name << "\n"; }

void table_start(std::ostringstream& out, const char* name, int count) {
    out << "  0\nTABLE\n  2\n" << name << "\n 70\n" << count << "\n";
}

void header(std::ostringstream& out, const Vec2& lo, const Vec2& hi, const DimensionStyle& s) {
    out << "  0\nSECTION\n  2\nHEADER\n";
    header_var(out, "$ACADVER");
    out << "  1\nAC1009\n";
    header_var(out, "$INSBASE");
    out << " 10\n0.0\n 20\n0.0\n 30\n0.0\n";
    header_var(out, "$EXTMIN");
    out << " 10\n" << dxf_number(lo.x()) << "\n 20\n" << dxf_number(lo.y()) << "\n 30\n0.0\n";
    header_var(out, "$EXTMAX");
    out << " 10\n" << dxf_number(hi.x()) << "\n 20\n" << dxf_number(hi.y()) << "\n 30\n0.0\n";
    header_var(out, "$LIMMIN");
    out << " 10\n" << dxf_number(lo.x()) << "\n 20\n" << dxf_number(lo.y()) << "\n";
    header_var(out, "$LIMMAX");
    out << " 10\n" << dxf_number(hi.x()) << "\n 20\n" << dxf_number(hi.y()) << "\n";
    header_var(out, "$LUNITS");  // 2 = decimal
    out << " 70\n2\n";
    header_var(out, "$LUPREC");
    out << " 70\n3\n";
    header_var(out, "$LTSCALE");
    out << " 40\n1.0\n";
    header_var(out, "$TEXTSTYLE");
    out << "  7\nSTANDARD\n";
    header_var(out, "$CLAYER");
    out << "  8\n0\n";
    // Dimensions: text along the line (DIMTIH/DIMTOH 0) and above it (DIMTAD 1), ticks.
    const std::pair<const char*, double> dims[] = {{"$DIMSCALE", 1.0},
                                                   {"$DIMTXT", s.text_height_m},
                                                   {"$DIMTSZ", s.tick_m},
                                                   {"$DIMASZ", s.tick_m},
                                                   {"$DIMEXO", s.extension_offset_m},
                                                   {"$DIMEXE", s.extension_beyond_m},
                                                   {"$DIMGAP", s.text_gap_m}};
    for (const auto& [name, value] : dims) {
        header_var(out, name);
        out << " 40\n" << dxf_number(value) << "\n";
    }
    for (const char* name : {"$DIMTIH", "$DIMTOH"}) {
        header_var(out, name);
        out << " 70\n0\n";
    }
    header_var(out, "$DIMTAD");
    out << " 70\n1\n";
    out << "  0\nENDSEC\n";
}

void tables(std::ostringstream& out, const DimensionStyle& s) {
    out << "  0\nSECTION\n  2\nTABLES\n";
    // LTYPE: 72 = 65 ('A' alignment), 73 = dash count, 40 = pattern length, 49 = dash lengths.
    table_start(out, "LTYPE", 2);
    out << "  0\nLTYPE\n  2\nCONTINUOUS\n 70\n0\n  3\nSolid line\n 72\n65\n 73\n0\n 40\n0.0\n";
    out << "  0\nLTYPE\n  2\nDASHED\n 70\n0\n  3\nDashed __ __ __\n 72\n65\n 73\n2\n"
           " 40\n0.15\n 49\n0.1\n 49\n-0.05\n";
    out << "  0\nENDTAB\n";
    table_start(out, "LAYER", 1 + static_cast<int>(std::size(kLayers)));
    out << "  0\nLAYER\n  2\n0\n 70\n0\n 62\n7\n  6\nCONTINUOUS\n";
    for (const auto& layer : kLayers) {
        out << "  0\nLAYER\n  2\n"
            << layer.name << "\n 70\n0\n 62\n"
            << layer.colour << "\n  6\nCONTINUOUS\n";
    }
    out << "  0\nENDTAB\n";
    table_start(out, "STYLE", 1);
    out << "  0\nSTYLE\n  2\nSTANDARD\n 70\n0\n 40\n0.0\n 41\n1.0\n 50\n0.0\n 71\n0\n"
           " 42\n0.2\n  3\ntxt\n  4\n\n";
    out << "  0\nENDTAB\n";
    // DIMSTYLE STANDARD: 40 DIMSCALE, 41 DIMASZ, 42 DIMEXO, 44 DIMEXE, 140 DIMTXT, 142 DIMTSZ,
    // 147 DIMGAP, 73 DIMTIH, 74 DIMTOH, 77 DIMTAD.
    table_start(out, "DIMSTYLE", 1);
    out << "  0\nDIMSTYLE\n  2\nSTANDARD\n 70\n0\n 40\n1.0\n 41\n"
        << dxf_number(s.tick_m) << "\n 42\n"
        << dxf_number(s.extension_offset_m) << "\n 44\n"
        << dxf_number(s.extension_beyond_m) << "\n140\n"
        << dxf_number(s.text_height_m) << "\n142\n"
        << dxf_number(s.tick_m) << "\n147\n"
        << dxf_number(s.text_gap_m) << "\n 73\n0\n 74\n0\n 77\n1\n";
    out << "  0\nENDTAB\n";
    out << "  0\nENDSEC\n";
}

}  // namespace

std::string dxf_number(double v) {
    if (!std::isfinite(v)) v = 0;
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.6f", v);
    std::string s = buf;
    if (s == "-0.000000") s = "0.000000";
    return s;
}

// DXF R12 text is in the drawing's code page; anything outside ASCII goes as \U+XXXX, which
// AutoCAD and LibreCAD decode in every version. Bytes that are not valid UTF-8 become '?'.
std::string dxf_text(const std::string& utf8) {
    std::string out;
    for (std::size_t i = 0; i < utf8.size();) {
        unsigned char c = utf8[i];
        unsigned code = 0;
        std::size_t len = 1;
        if (c < 0x80) {
            out += (c < 0x20) ? ' ' : static_cast<char>(c);
            ++i;
            continue;
        } else if ((c & 0xE0) == 0xC0) {
            code = c & 0x1F, len = 2;
        } else if ((c & 0xF0) == 0xE0) {
            code = c & 0x0F, len = 3;
        } else if ((c & 0xF8) == 0xF0) {
            code = c & 0x07, len = 4;
        } else {
            out += '?';
            ++i;
            continue;
        }
        bool ok = i + len <= utf8.size();
        for (std::size_t k = 1; ok && k < len; ++k) {
            unsigned char cc = utf8[i + k];
            ok = (cc & 0xC0) == 0x80;
            code = (code << 6) | (cc & 0x3F);
        }
        if (!ok || code > 0xFFFF) {
            out += '?';
            i += ok ? len : 1;
            continue;
        }
        char buf[16];
        std::snprintf(buf, sizeof buf, "\\U+%04X", code);
        out += buf;
        i += len;
    }
    return out;
}

void DxfEntities::pair(int code, const std::string& value) {
    char buf[8];
    std::snprintf(buf, sizeof buf, "%3d\n", code);
    *sink_ += buf;
    *sink_ += value;
    *sink_ += '\n';
}

void DxfEntities::start(const char* type, const char* layer, const char* linetype) {
    pair(0, type);
    pair(8, layer);
    if (linetype) pair(6, linetype);
}

void DxfEntities::point(int code, const Vec2& p) {
    Vec2 q = p + offset_;
    pair(code, dxf_number(q.x()));
    pair(code + 10, dxf_number(q.y()));
    pair(code + 20, dxf_number(0));
    extend(p);
}

void DxfEntities::extend(const Vec2& p) {
    Vec2 q = p + offset_;
    lo_ = lo_.cwiseMin(q);
    hi_ = hi_.cwiseMax(q);
}

void DxfEntities::line(const char* layer, const Vec2& a, const Vec2& b, const char* linetype) {
    start("LINE", layer, linetype);
    point(10, a);
    point(11, b);
}

void DxfEntities::polyline(const char* layer, const std::vector<Vec2>& points, bool closed,
                           const char* linetype) {
    // R12 POLYLINE: header with the "vertices follow" flag, VERTEX entities, SEQEND.
    start("POLYLINE", layer, linetype);
    pair(66, "1");
    pair(10, dxf_number(0));
    pair(20, dxf_number(0));
    pair(30, dxf_number(0));
    pair(70, closed ? "1" : "0");
    for (const auto& p : points) {
        start("VERTEX", layer, linetype);
        point(10, p);
    }
    start("SEQEND", layer, nullptr);
}

void DxfEntities::arc(const char* layer, const Vec2& centre, double radius, double start_deg,
                      double end_deg) {
    start("ARC", layer, nullptr);
    point(10, centre);
    pair(40, dxf_number(radius));
    pair(50, dxf_number(start_deg));
    pair(51, dxf_number(end_deg));
    Vec2 r = Vec2::Constant(radius);
    extend(centre - r);
    extend(centre + r);
}

void DxfEntities::text(const char* layer, const Vec2& at, double height, const std::string& text,
                       double degrees) {
    start("TEXT", layer, nullptr);
    point(10, at);
    pair(40, dxf_number(height));
    pair(1, dxf_text(text));
    if (degrees != 0) pair(50, dxf_number(degrees));
    pair(72, "1");
    point(11, at);
    pair(73, "2");
}

void DxfEntities::dimension(const char* layer, const Vec2& from, const Vec2& to,
                            const Vec2& line_to, double line_degrees, const Vec2& text_at,
                            double text_height, double text_degrees, const std::string& value,
                            const std::vector<std::pair<Vec2, Vec2>>& lines) {
    const std::string block = "*D" + std::to_string(++dimensions_);
    sink_ = &blocks_;
    pair(0, "BLOCK");
    pair(8, layer);
    pair(2, block);
    pair(70, "1");  // anonymous
    pair(10, dxf_number(0));
    pair(20, dxf_number(0));
    pair(30, dxf_number(0));
    pair(3, block);
    for (const auto& [a, b] : lines) line(layer, a, b);
    text(layer, text_at, text_height, value, text_degrees);
    pair(0, "ENDBLK");
    pair(8, layer);
    sink_ = &out_;
    start("DIMENSION", layer, nullptr);
    pair(2, block);
    pair(3, "STANDARD");
    point(10, line_to);
    point(11, text_at);
    pair(70, "128");  // 0 rotated (linear along 50) + 128 text where given
    pair(1, dxf_text(value));
    point(13, from);
    point(14, to);
    pair(50, dxf_number(line_degrees));
}

std::string dxf_document(const DxfEntities& entities, const DimensionStyle& style,
                         const Vec2& site) {
    Vec2 lo = entities.has_extent() ? entities.lo() : Vec2(0, 0);
    Vec2 hi = entities.has_extent() ? entities.hi() : Vec2(1, 1);
    std::ostringstream out;
    out << "999\nfloorscan " << kVersion << " plan; drawing units are metres\n";
    // The offset that takes plan.json coordinates to these (the input's own, for a
    // georeferenced scan); 0 0 with --local or for a scan without one.
    out << "999\nsite offset " << dxf_number(site.x()) << " " << dxf_number(site.y()) << "\n";
    header(out, lo, hi, style);
    tables(out, style);
    out << "  0\nSECTION\n  2\nBLOCKS\n" << entities.blocks() << "  0\nENDSEC\n";
    out << "  0\nSECTION\n  2\nENTITIES\n" << entities.entities() << "  0\nENDSEC\n";
    out << "  0\nEOF\n";
    return out.str();
}

}  // namespace floorscan::exporter
