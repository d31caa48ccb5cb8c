#include "floorscan/render/draw.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "floorscan/render/underlay.h"

namespace floorscan::render {

namespace {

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

Paint stroke(const Rgb& colour, double width, std::vector<double> dashes = {}) {
    Paint p;
    p.stroke = true;
    p.stroke_colour = colour;
    p.width = width;
    p.dashes = std::move(dashes);
    return p;
}

Paint fill(const Rgb& colour) {
    Paint p;
    p.fill = true;
    p.fill_colour = colour;
    return p;
}

void line(Canvas& c, const Vec2& a, const Vec2& b, const Paint& paint) {
    c.path({a, b}, false, paint);
}

const TextMeasure& measure() {
    static const TextMeasure m = cairo_text_measure();
    return m;
}

void text_block(Canvas& c, const TextBlock& block, const Rgb& first, const Rgb& rest,
                bool left_aligned = false) {
    Vec2 along(std::cos(block.angle), std::sin(block.angle));
    for (std::size_t i = 0; i < block.lines.size(); ++i) {
        const TextLine& l = block.lines[i];
        Vec2 at = block.line_center(i);
        if (left_aligned) at -= along * (block.width / 2);
        c.text(l.text, at, block.angle, l.size_pt, l.bold, i == 0 ? first : rest,
               left_aligned ? Align::kStart : Align::kCentre);
    }
}

void draw_dimension(Canvas& c, const DimensionShape& d) {
    if (!((d.line_to - d.line_from).norm() > 0)) return;
    for (const auto& e : extension_lines(d)) line(c, e.a, e.b, stroke(kDimension, 0.35));
    Segment s = dimension_line(d);
    line(c, s.a, s.b, stroke(kDimension, 0.4));
    for (const auto& t : tick_marks(d)) line(c, t.a, t.b, stroke(kDimension, 0.9));
    text_block(c, d.text, kDimension, kDimension);
}

void draw_scale_bar(Canvas& c, const LevelLayout& l) {
    double total = l.scale_bar_metres * l.points_per_metre;
    int n = std::max(1, l.scale_bar_segments);
    double seg = total / n;
    Vec2 o = l.scale_bar_origin;
    for (int i = 0; i < n; ++i) {
        Paint p = stroke(kInk, 0.5);
        p.fill = i % 2 == 0;
        p.fill_colour = kInk;
        double x = o.x() + i * seg;
        c.path({{x, o.y()}, {x + seg, o.y()}, {x + seg, o.y() + 4}, {x, o.y() + 4}}, true, p);
    }
    // Numbers under the ticks, every tick when they fit, and the unit once after the bar.
    auto number = [&](int i) {
        double metres = l.scale_bar_metres * i / n;
        char buf[32];
        std::snprintf(buf, sizeof buf, "%g", l.units == "cm" ? metres * 100 : metres);
        return std::string(buf);
    };
    TextSize widest = measure()({number(n), l.text_pt});
    bool every = seg >= widest.width + 6;
    const double y = o.y() + 6 + widest.height / 2;
    for (int i = 0; i <= n; ++i) {
        if (i == 0 || i == n || every) {
            c.text(number(i), Vec2(o.x() + i * seg, y), 0, l.text_pt, false, kInk, Align::kCentre);
        }
    }
    c.text(l.units == "cm" ? "cm" : "m", Vec2(o.x() + total + widest.width / 2 + 4, y), 0,
           l.text_pt, false, kInk, Align::kStart);
}

void draw_title_block(Canvas& c, const LevelLayout& l) {
    TextBlock block;
    block.lines = l.title_lines;
    block.width = l.title_block_width - 16;
    for (const auto& tl : l.title_lines) block.height += tl.height;
    Vec2 o = l.title_block_origin;
    double h = block.height + 12;
    double w = l.title_block_width;
    c.path({o, o + Vec2(w, 0), o + Vec2(w, h), o + Vec2(0, h)}, true, stroke(kInk, 0.8));
    block.center = o + Vec2(w / 2, h / 2);
    text_block(c, block, kInk, kMuted, true);
}

// The observed-fraction colours, under the scale bar.
void draw_legend(Canvas& c, const LevelLayout& l) {
    Vec2 o = l.scale_bar_origin + Vec2(0, 34);
    double room = std::max(60.0, l.title_block_origin.x() - o.x() - 12);
    double width = std::min(120.0, room);
    const int steps = 10;
    for (int i = 0; i < steps; ++i) {
        double x = o.x() + width * i / steps;
        c.path({{x, o.y()},
                {x + width / steps, o.y()},
                {x + width / steps, o.y() + 5},
                {x, o.y() + 5}},
               true, fill(observed_colour((i + 0.5) / steps)));
    }
    double size = l.text_pt;
    TextSize h = measure()({"0 %", size});
    c.text("Walls: share seen in the scan", Vec2(o.x(), o.y() - 2 - h.height / 2), 0, size, false,
           kInk, Align::kStart);
    c.text("0 %", Vec2(o.x(), o.y() + 7 + h.height / 2), 0, size, false, kInk, Align::kStart);
    TextSize w = measure()({"100 %", size});
    c.text("100 %", Vec2(o.x() + width - w.width, o.y() + 7 + h.height / 2), 0, size, false, kInk,
           Align::kStart);
}

void draw_rooms(Canvas& c, const LevelLayout& l, bool fills) {
    for (std::size_t i = 0; i < l.rooms.size(); ++i) {
        const auto& room = l.rooms[i];
        Paint p = stroke(kRoomEdge, 0.3);
        p.fill = fills;
        p.fill_colour = kRoomFills[room.colour % (sizeof kRoomFills / sizeof kRoomFills[0])];
        c.begin_group("", "", false, {{"class", "room"}, {"data-room", std::to_string(room.room)}});
        c.path(room.polygon, true, p);
        c.end_group();
    }
}

void draw_walls(Canvas& c, const LevelLayout& l, bool observed) {
    for (const auto& wall : l.walls) {
        c.begin_group("", "", false, {{"class", "wall"}, {"data-wall", std::to_string(wall.wall)}});
        Rgb colour = observed ? observed_colour(wall.observed_fraction)
                              : (wall.assumed_thickness ? kAssumedWall : kWall);
        // A hairline of the fill's colour closes the seam where mitred pieces meet; coloured by
        // the share seen, the wall is see-through so the scan under it shows.
        Paint p = stroke(colour, observed ? 0.8 : 0.3);
        p.fill = true;
        p.fill_colour = colour;
        p.fill_opacity = observed ? 0.4 : 1;
        c.path(wall.outline, true, p);
        c.end_group();
    }
    // Outlines after all fills, so a dashed edge is not hidden under its neighbour.
    for (const auto& wall : l.walls) {
        if (wall.assumed_thickness && !observed) {
            c.path(wall.outline, true, stroke(kAssumedEdge, 0.4, {2.5, 1.5}));
        }
    }
}

void draw_openings(Canvas& c, const LevelLayout& l) {
    for (const auto& o : l.openings) {
        line(c, o.jamb_a_in, o.jamb_a_out, stroke(kInk, 0.5));
        line(c, o.jamb_b_in, o.jamb_b_out, stroke(kInk, 0.5));
        switch (o.type) {
            case model::OpeningType::kWindow:
                line(c, o.jamb_a_in, o.jamb_b_in, stroke(kInk, 0.45));
                line(c, o.jamb_a_out, o.jamb_b_out, stroke(kInk, 0.45));
                line(c, 0.5 * (o.jamb_a_in + o.jamb_a_out), 0.5 * (o.jamb_b_in + o.jamb_b_out),
                     stroke(kGlass, 0.9));
                break;
            case model::OpeningType::kDoor:
                line(c, o.hinge, o.leaf_end, stroke(kInk, 1.3));
                c.path(o.swing_arc, false, stroke(kMuted, 0.4));
                break;
            case model::OpeningType::kOpening:
                line(c, o.jamb_a_in, o.jamb_b_in, stroke(kMuted, 0.4, {3, 2}));
                line(c, o.jamb_a_out, o.jamb_b_out, stroke(kMuted, 0.4, {3, 2}));
                break;
        }
    }
}

// The density raster's cells mapped onto the level's page.
void draw_underlay(Canvas& c, const LevelLayout& l, const DensityRaster& raster) {
    Vec2 origin = l.plan_to_page(raster.origin);
    Vec2 columns = l.plan_to_page(raster.origin + Vec2(raster.cell_m, 0)) - origin;
    Vec2 rows = l.plan_to_page(raster.origin + Vec2(0, raster.cell_m)) - origin;
    c.density(raster, origin, columns, rows);
}

}  // namespace

DrawLayers plan_layers() { return {}; }

DrawLayers plan_over_scan_layers() {
    DrawLayers layers;
    layers.room_fills = false;
    layers.underlay = true;
    layers.observed = true;
    layers.dimensions = false;
    return layers;
}

DrawLayers svg_layers() {
    DrawLayers layers;
    layers.all_layers = true;
    return layers;
}

Rgb observed_colour(double fraction) {
    double f = std::isfinite(fraction) ? std::clamp(fraction, 0.0, 1.0) : 0.0;
    const Rgb lo{0.80, 0.16, 0.12}, mid{0.93, 0.60, 0.10}, hi{0.13, 0.55, 0.28};
    auto mix = [](const Rgb& a, const Rgb& b, double t) {
        return Rgb{a.r + (b.r - a.r) * t, a.g + (b.g - a.g) * t, a.b + (b.b - a.b) * t};
    };
    return f < 0.5 ? mix(lo, mid, f / 0.5) : mix(mid, hi, (f - 0.5) / 0.5);
}

void draw_level(Canvas& c, const LevelLayout& l, const Vec2& origin, const DrawLayers& layers,
                const DensityRaster* density) {
    const bool all = layers.all_layers;
    c.push_offset(origin);
    c.begin_group("", "Page", false, {{"class", "page"}});
    text_block(c, l.heading, kInk, kInk);
    draw_title_block(c, l);
    draw_scale_bar(c, l);
    if (layers.observed && !all) draw_legend(c, l);
    c.end_group();

    c.push_offset(l.offset);
    auto layer = [&](const char* id, const char* label, bool shown, auto&& body) {
        if (!shown && !all) return;
        c.begin_group("", label, !shown,
                      {{"class", std::string("layer ") + id}, {"data-layer", id}});
        body();
        c.end_group();
    };
    bool has_density = density && !density->empty();
    layer("underlay", "Scan underlay", layers.underlay && has_density, [&] {
        if (has_density) draw_underlay(c, l, *density);
    });
    layer("rooms", "Rooms", true, [&] { draw_rooms(c, l, layers.room_fills); });
    layer("walls", "Walls", !layers.observed, [&] { draw_walls(c, l, false); });
    layer("observed", "Walls by share seen", layers.observed, [&] { draw_walls(c, l, true); });
    layer("openings", "Doors and windows", true, [&] { draw_openings(c, l); });
    layer("dimensions", "Dimensions", layers.dimensions, [&] {
        for (const auto& d : l.dimensions) draw_dimension(c, d);
    });
    layer("labels", "Room labels", layers.labels, [&] {
        for (const auto& label : l.room_labels) text_block(c, label, kInk, kMuted);
        if (!l.note.lines.empty()) text_block(c, l.note, kMuted, kMuted);
    });
    c.pop_offset();
    c.pop_offset();
}

}  // namespace floorscan::render
