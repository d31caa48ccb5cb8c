#pragma once

#include <string>
#include <vector>

#include "floorscan/model/floor_plan.h"

namespace floorscan::exporter {

using model::Vec2;

// How LibreCAD and AutoCAD draw the DIMENSION entities (header variables and the STANDARD
// dimension style), in drawing units (m).
struct DimensionStyle {
    double text_height_m = 0.12;        // DIMTXT
    double tick_m = 0.05;               // DIMTSZ: architectural ticks instead of arrows
    double extension_offset_m = 0.035;  // DIMEXO: gap between the measured point and its line
    double extension_beyond_m = 0.05;   // DIMEXE: extension lines run on past the dimension line
    double text_gap_m = 0.03;           // DIMGAP
};

// The ENTITIES (and the BLOCKS of the dimensions) of an ASCII DXF R12 file, each point moved by
// `offset`, with the extent of all of them.
class DxfEntities {
public:
    void set_offset(const Vec2& offset) { offset_ = offset; }
    void line(const char* layer, const Vec2& a, const Vec2& b, const char* linetype = nullptr);
    void polyline(const char* layer, const std::vector<Vec2>& points, bool closed,
                  const char* linetype = nullptr);
    // Counter-clockwise from start to end, in degrees (DXF ARC groups 50/51).
    void arc(const char* layer, const Vec2& centre, double radius, double start_deg,
             double end_deg);
    // Centred on `at` both ways (72 = 1 centre, 73 = 2 middle; the alignment point is 11/21).
    void text(const char* layer, const Vec2& at, double height, const std::string& text,
              double degrees = 0);
    // A linear DIMENSION (type 0 with its line at `line_degrees`, text at a given place: 70 =
    // 128) of the measured points `from` and `to` projected on its line through `line_to`, its
    // text `value` centred at `text_at`; its anonymous block *D<n> holds `lines` and the text,
    // so that a program that does not rebuild dimensions draws the same.
    void dimension(const char* layer, const Vec2& from, const Vec2& to, const Vec2& line_to,
                   double line_degrees, const Vec2& text_at, double text_height,
                   double text_degrees, const std::string& value,
                   const std::vector<std::pair<Vec2, Vec2>>& lines);

    const std::string& entities() const { return out_; }
    const std::string& blocks() const { return blocks_; }
    bool has_extent() const { return lo_.x() <= hi_.x(); }
    Vec2 lo() const { return lo_; }
    Vec2 hi() const { return hi_; }

private:
    void pair(int code, const std::string& value);
    void start(const char* type, const char* layer, const char* linetype);
    void point(int code, const Vec2& p);
    void extend(const Vec2& p);

    Vec2 offset_ = Vec2::Zero();
    std::string out_;
    std::string blocks_;
    std::string* sink_ = &out_;  // where pair() writes: the entities, or a block
    int dimensions_ = 0;
    Vec2 lo_ = Vec2::Constant(1e300);
    Vec2 hi_ = Vec2::Constant(-1e300);
};

// The whole file: header, tables (linetypes, the six layers, text and dimension styles), the
// dimension blocks, the entities; a comment records `site`, the offset from plan.json's
// coordinates to the file's.
std::string dxf_document(const DxfEntities& entities, const DimensionStyle& style,
                         const Vec2& site = Vec2::Zero());

// A DXF group value: fixed 6 decimals, non-finite as 0.
std::string dxf_number(double v);
// DXF R12 text: ASCII, anything else as \U+XXXX.
std::string dxf_text(const std::string& utf8);

}  // namespace floorscan::exporter
