#include "floorscan/render/draw.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

namespace floorscan::render {

namespace {

struct Rgb {
    double r, g, b;
};

constexpr Rgb kInk{0.10, 0.10, 0.11};
constexpr Rgb kWall{0.15, 0.15, 0.16};
constexpr Rgb kAssumedWall{0.62, 0.62, 0.64};
constexpr Rgb kAssumedEdge{0.30, 0.30, 0.32};
constexpr Rgb kRoomEdge{0.62, 0.67, 0.72};
constexpr Rgb kGlass{0.16, 0.42, 0.68};
constexpr Rgb kDimension{0.20, 0.29, 0.38};
constexpr Rgb kMuted{0.35, 0.35, 0.38};
// Pale fills that stay distinct side by side and print well in greyscale.
constexpr Rgb kRoomFills[] = {{0.91, 0.95, 0.99}, {0.99, 0.95, 0.89}, {0.92, 0.97, 0.92},
                              {0.97, 0.92, 0.97}, {1.00, 0.98, 0.88}, {0.93, 0.94, 0.96}};

void set(cairo_t* cr, const Rgb& c) { cairo_set_source_rgb(cr, c.r, c.g, c.b); }

void path(cairo_t* cr, const Polygon& polygon, bool close) {
    if (polygon.empty()) return;
    cairo_move_to(cr, polygon[0].x(), polygon[0].y());
    for (std::size_t i = 1; i < polygon.size(); ++i)
        cairo_line_to(cr, polygon[i].x(), polygon[i].y());
    if (close) cairo_close_path(cr);
}

void line(cairo_t* cr, const Vec2& a, const Vec2& b, double width) {
    cairo_set_line_width(cr, width);
    cairo_move_to(cr, a.x(), a.y());
    cairo_line_to(cr, b.x(), b.y());
    cairo_stroke(cr);
}

void text_block(cairo_t* cr, const TextBlock& block, const Vec2& origin, const Rgb& first,
                const Rgb& rest, std::vector<DrawnText>* texts, bool left_aligned = false) {
    cairo_save(cr);
    cairo_translate(cr, block.center.x(), block.center.y());
    cairo_rotate(cr, block.angle);
    double y = -block.height / 2;
    bool is_first = true;
    for (const auto& line : block.lines) {
        select_font(cr, line.size_pt, line.bold);
        cairo_font_extents_t fe;
        cairo_font_extents(cr, &fe);
        cairo_text_extents_t te;
        cairo_text_extents(cr, line.text.c_str(), &te);
        double x = left_aligned ? -block.width / 2 : -te.x_advance / 2;
        set(cr, is_first ? first : rest);
        cairo_move_to(cr, x, y + fe.ascent);
        cairo_show_text(cr, line.text.c_str());
        if (texts) {
            double cx = x + te.x_advance / 2, cy = y + fe.height / 2;
            double c = std::cos(block.angle), s = std::sin(block.angle);
            Vec2 center = origin + block.center + Vec2(c * cx - s * cy, s * cx + c * cy);
            texts->push_back({line.text, center, block.angle, line.size_pt, line.bold});
        }
        y += fe.ascent + fe.descent;
        is_first = false;
    }
    cairo_restore(cr);
}

void draw_dimension(cairo_t* cr, const DimensionShape& d) {
    Vec2 along = d.line_to - d.line_from;
    double length = along.norm();
    if (!(length > 0)) return;
    along /= length;
    Vec2 out = d.line_from - d.from;
    double reach = out.norm();
    out = reach > 0 ? Vec2(out / reach) : Vec2(-along.y(), along.x());
    set(cr, kDimension);
    line(cr, d.from, d.line_from + out * 3, 0.35);
    line(cr, d.to, d.line_to + out * 3, 0.35);
    line(cr, d.line_from - along * 3, d.line_to + along * 3, 0.4);
    // Architectural ticks: short 45° strokes through the ends of the dimension line.
    Vec2 tick = (along + out).normalized() * 3;
    line(cr, d.line_from - tick, d.line_from + tick, 0.9);
    line(cr, d.line_to - tick, d.line_to + tick, 0.9);
}

void draw_scale_bar(cairo_t* cr, const LevelLayout& l, std::vector<DrawnText>* texts) {
    double ppm = l.points_per_metre;
    double total = l.scale_bar_metres * ppm;
    int n = std::max(1, l.scale_bar_segments);
    double seg = total / n;
    Vec2 o = l.scale_bar_origin;
    cairo_set_line_width(cr, 0.5);
    for (int i = 0; i < n; ++i) {
        cairo_rectangle(cr, o.x() + i * seg, o.y(), seg, 4);
        if (i % 2 == 0) {
            set(cr, kInk);
            cairo_fill_preserve(cr);
        }
        set(cr, kInk);
        cairo_stroke(cr);
    }
    auto label = [&](const std::string& text, const Vec2& center) {
        TextBlock block;
        block.lines = {{text, l.text_pt, false}};
        select_font(cr, l.text_pt, false);
        cairo_text_extents_t te;
        cairo_text_extents(cr, text.c_str(), &te);
        cairo_font_extents_t fe;
        cairo_font_extents(cr, &fe);
        block.width = te.x_advance;
        block.height = fe.ascent + fe.descent;
        block.center = center + Vec2(0, block.height / 2);
        text_block(cr, block, Vec2::Zero(), kInk, kInk, texts);
        return block.width;
    };
    // Numbers under the ticks, every tick when they fit, and the unit once after the bar.
    auto number = [&](int i) {
        double metres = l.scale_bar_metres * i / n;
        char buf[32];
        std::snprintf(buf, sizeof buf, "%g", l.units == "cm" ? metres * 100 : metres);
        return std::string(buf);
    };
    select_font(cr, l.text_pt, false);
    cairo_text_extents_t widest;
    cairo_text_extents(cr, number(n).c_str(), &widest);
    bool every = seg >= widest.x_advance + 6;
    for (int i = 0; i <= n; ++i) {
        if (i == 0 || i == n || every) label(number(i), Vec2(o.x() + i * seg, o.y() + 6));
    }
    std::string unit = l.units == "cm" ? "cm" : "m";
    select_font(cr, l.text_pt, false);
    cairo_text_extents_t te;
    cairo_text_extents(cr, unit.c_str(), &te);
    label(unit, Vec2(o.x() + total + widest.x_advance / 2 + 4 + te.x_advance / 2, o.y() + 6));
}

void draw_title_block(cairo_t* cr, const LevelLayout& l, std::vector<DrawnText>* texts) {
    TextBlock block;
    block.lines = l.title_lines;
    block.width = l.title_block_width - 16;
    for (const auto& tl : l.title_lines) {
        select_font(cr, tl.size_pt, tl.bold);
        cairo_font_extents_t fe;
        cairo_font_extents(cr, &fe);
        block.height += fe.ascent + fe.descent;
    }
    Vec2 o = l.title_block_origin;
    double h = block.height + 12;
    set(cr, kInk);
    cairo_set_line_width(cr, 0.8);
    cairo_rectangle(cr, o.x(), o.y(), l.title_block_width, h);
    cairo_stroke(cr);
    block.center = o + Vec2(l.title_block_width / 2, h / 2);
    text_block(cr, block, Vec2::Zero(), kInk, kMuted, texts, true);
}

}  // namespace

TextMeasure cairo_text_measure() {
    // One scratch context serves every measurement; the metrics are unhinted, so they do not
    // depend on the surface a text is later drawn on.
    std::shared_ptr<cairo_surface_t> surface(cairo_image_surface_create(CAIRO_FORMAT_A8, 4, 4),
                                             cairo_surface_destroy);
    std::shared_ptr<cairo_t> cr(cairo_create(surface.get()), cairo_destroy);
    return [surface, cr](const TextLine& line) {
        select_font(cr.get(), line.size_pt, line.bold);
        cairo_font_extents_t fe;
        cairo_font_extents(cr.get(), &fe);
        cairo_text_extents_t te;
        cairo_text_extents(cr.get(), line.text.c_str(), &te);
        return TextSize{te.x_advance, fe.ascent + fe.descent};
    };
}

void select_font(cairo_t* cr, double size_pt, bool bold) {
    cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL,
                           bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr, size_pt);
    std::unique_ptr<cairo_font_options_t, decltype(&cairo_font_options_destroy)> fo(
        cairo_font_options_create(), cairo_font_options_destroy);
    cairo_font_options_set_hint_metrics(fo.get(), CAIRO_HINT_METRICS_OFF);
    cairo_font_options_set_hint_style(fo.get(), CAIRO_HINT_STYLE_NONE);
    cairo_set_font_options(cr, fo.get());
}

void draw_level(cairo_t* cr, const LevelLayout& l, const Vec2& origin,
                std::vector<DrawnText>* texts) {
    cairo_save(cr);
    cairo_translate(cr, origin.x(), origin.y());
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_MITER);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);

    text_block(cr, l.heading, origin, kInk, kInk, texts);
    draw_title_block(cr, l, texts);
    draw_scale_bar(cr, l, texts);

    cairo_save(cr);
    cairo_translate(cr, l.offset.x(), l.offset.y());
    Vec2 drawing_origin = origin + l.offset;

    for (const auto& room : l.rooms) {
        const Rgb& fill = kRoomFills[room.colour % (sizeof kRoomFills / sizeof kRoomFills[0])];
        path(cr, room.polygon, true);
        set(cr, fill);
        cairo_fill_preserve(cr);
        set(cr, kRoomEdge);
        cairo_set_line_width(cr, 0.3);
        cairo_stroke(cr);
    }

    for (const auto& wall : l.walls) {
        path(cr, wall.outline, true);
        set(cr, wall.assumed_thickness ? kAssumedWall : kWall);
        cairo_fill(cr);
    }
    // Outlines after all fills, so a dashed edge is not hidden under its neighbour.
    const double dashes[] = {2.5, 1.5};
    for (const auto& wall : l.walls) {
        if (!wall.assumed_thickness) continue;
        path(cr, wall.outline, true);
        set(cr, kAssumedEdge);
        cairo_set_line_width(cr, 0.4);
        cairo_set_dash(cr, dashes, 2, 0);
        cairo_stroke(cr);
        cairo_set_dash(cr, nullptr, 0, 0);
    }

    for (const auto& o : l.openings) {
        set(cr, kInk);
        line(cr, o.jamb_a_in, o.jamb_a_out, 0.5);
        line(cr, o.jamb_b_in, o.jamb_b_out, 0.5);
        switch (o.type) {
            case model::OpeningType::kWindow: {
                line(cr, o.jamb_a_in, o.jamb_b_in, 0.45);
                line(cr, o.jamb_a_out, o.jamb_b_out, 0.45);
                set(cr, kGlass);
                line(cr, 0.5 * (o.jamb_a_in + o.jamb_a_out), 0.5 * (o.jamb_b_in + o.jamb_b_out),
                     0.9);
                break;
            }
            case model::OpeningType::kDoor: {
                line(cr, o.hinge, o.leaf_end, 1.3);
                set(cr, kMuted);
                cairo_set_line_width(cr, 0.4);
                path(cr, o.swing_arc, false);
                cairo_stroke(cr);
                break;
            }
            case model::OpeningType::kOpening: {
                const double lintel[] = {3, 2};
                set(cr, kMuted);
                cairo_set_dash(cr, lintel, 2, 0);
                line(cr, o.jamb_a_in, o.jamb_b_in, 0.4);
                line(cr, o.jamb_a_out, o.jamb_b_out, 0.4);
                cairo_set_dash(cr, nullptr, 0, 0);
                break;
            }
        }
    }

    for (const auto& d : l.dimensions) {
        draw_dimension(cr, d);
        text_block(cr, d.text, drawing_origin, kDimension, kDimension, texts);
    }
    for (const auto& label : l.room_labels) {
        text_block(cr, label, drawing_origin, kInk, kMuted, texts);
    }
    if (!l.note.lines.empty()) text_block(cr, l.note, drawing_origin, kMuted, kMuted, texts);
    cairo_restore(cr);
    cairo_restore(cr);
}

}  // namespace floorscan::render
