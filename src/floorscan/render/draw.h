#pragma once

#include <cairo.h>

#include <string>
#include <vector>

#include "floorscan/render/layout.h"

namespace floorscan::render {

// A text the drawing showed, in page points: the SVG gets these as real (invisible) <text>
// elements, because cairo turns text into glyph outlines there and it could not be searched.
struct DrawnText {
    std::string text;
    Vec2 center = Vec2::Zero();  // of the line's box
    double angle = 0;            // radians
    double size_pt = 9;
    bool bold = false;
};

// The one drawing function of plan.svg, plan.png and plan.pdf: draws `layout` with its page's
// top-left corner at `origin` (points) on any cairo context.
void draw_level(cairo_t* cr, const LevelLayout& layout, const Vec2& origin,
                std::vector<DrawnText>* texts = nullptr);

// Sets DejaVu Sans at `size_pt` with unhinted metrics, as both measuring and drawing use it.
void select_font(cairo_t* cr, double size_pt, bool bold);

}  // namespace floorscan::render
