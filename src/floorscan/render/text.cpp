#include <cmath>
#include <cstdio>

#include "floorscan/render/layout.h"

namespace floorscan::render {

Polygon TextBlock::box() const {
    return oriented_rect(center, Vec2(std::cos(angle), std::sin(angle)), width, height);
}

Vec2 TextBlock::line_center(std::size_t i) const {
    double y = -height / 2;
    for (std::size_t k = 0; k < i && k < lines.size(); ++k) y += lines[k].height;
    if (i < lines.size()) y += lines[i].height / 2;
    double c = std::cos(angle), s = std::sin(angle);
    return center + Vec2(-s * y, c * y);
}

TextBlock make_block(std::vector<TextLine> lines, const TextMeasure& measure) {
    TextBlock block;
    for (auto& line : lines) {
        TextSize size = measure(line);
        line.width = size.width;
        line.height = size.height;
        block.width = std::max(block.width, size.width);
        block.height += size.height;
    }
    block.lines = std::move(lines);
    return block;
}

std::string format_length(double metres, const std::string& units) {
    if (!std::isfinite(metres)) return "?";
    char buf[64];
    if (units == "cm") {
        std::snprintf(buf, sizeof buf, "%.0f", metres * 100);
    } else {
        std::snprintf(buf, sizeof buf, "%.2f", metres);
    }
    std::string s = buf;
    if (s == "-0" || s == "-0.00") s.erase(0, 1);
    return s;
}

std::string format_area(double square_metres) {
    if (!std::isfinite(square_metres)) return "? m\u00b2";
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.2f m\u00b2", square_metres);
    return buf;
}

std::string units_suffix(const std::string& units) { return units == "cm" ? " cm" : " m"; }

}  // namespace floorscan::render
