#include <algorithm>
#include <cmath>
#include <memory>

#include "floorscan/render/canvas.h"
#include "floorscan/render/layout.h"
#include "floorscan/render/underlay.h"

namespace floorscan::render {

namespace {

void set(cairo_t* cr, const Rgb& c) { cairo_set_source_rgb(cr, c.r, c.g, c.b); }

// The density at which a cell is drawn fully dark: the 95th percentile of the occupied cells,
// so that a few cells of dense clutter do not wash out the walls, and scattered points stay pale.
float reference_count(const DensityRaster& raster) {
    std::vector<float> occupied;
    for (float c : raster.count) {
        if (c > 0) occupied.push_back(c);
    }
    if (occupied.empty()) return 1;
    auto nth = occupied.begin() + static_cast<long>(occupied.size() * 95 / 100);
    std::nth_element(occupied.begin(), nth, occupied.end());
    return std::max(1.0f, *nth);
}

}  // namespace

void CairoCanvas::path(const Polygon& points, bool closed, const Paint& paint) {
    if (points.empty()) return;
    cairo_move_to(cr_, points[0].x(), points[0].y());
    for (std::size_t i = 1; i < points.size(); ++i)
        cairo_line_to(cr_, points[i].x(), points[i].y());
    if (closed) cairo_close_path(cr_);
    if (paint.fill) {
        const Rgb& c = paint.fill_colour;
        cairo_set_source_rgba(cr_, c.r, c.g, c.b, paint.fill_opacity);
        if (paint.stroke) {
            cairo_fill_preserve(cr_);
        } else {
            cairo_fill(cr_);
        }
    }
    if (paint.stroke) {
        set(cr_, paint.stroke_colour);
        cairo_set_line_width(cr_, paint.width);
        cairo_set_dash(cr_, paint.dashes.data(), static_cast<int>(paint.dashes.size()), 0);
        cairo_stroke(cr_);
        cairo_set_dash(cr_, nullptr, 0, 0);
    }
    cairo_new_path(cr_);
}

void CairoCanvas::text(const std::string& text, const Vec2& at, double angle, double size_pt,
                       bool bold, const Rgb& colour, Align align) {
    cairo_save(cr_);
    cairo_translate(cr_, at.x(), at.y());
    cairo_rotate(cr_, angle);
    select_font(cr_, size_pt, bold);
    cairo_font_extents_t fe;
    cairo_font_extents(cr_, &fe);
    cairo_text_extents_t te;
    cairo_text_extents(cr_, text.c_str(), &te);
    double x = align == Align::kCentre ? -te.x_advance / 2 : 0;
    set(cr_, colour);
    cairo_move_to(cr_, x, -(fe.ascent + fe.descent) / 2 + fe.ascent);
    cairo_show_text(cr_, text.c_str());
    cairo_new_path(cr_);
    cairo_restore(cr_);
}

cairo_surface_t* density_image(const DensityRaster& raster) {
    cairo_surface_t* image =
        cairo_image_surface_create(CAIRO_FORMAT_ARGB32, raster.width, raster.height);
    cairo_surface_flush(image);
    unsigned char* data = cairo_image_surface_get_data(image);
    const int stride = cairo_image_surface_get_stride(image);
    const float reference = reference_count(raster);
    constexpr Rgb kScan{0.16, 0.20, 0.27};
    for (int row = 0; row < raster.height; ++row) {
        auto* px = reinterpret_cast<std::uint32_t*>(data + static_cast<std::size_t>(row) * stride);
        for (int c = 0; c < raster.width; ++c) {
            float count = raster.count[static_cast<std::size_t>(row) * raster.width + c];
            // 16 levels: as legible, and the PNG compresses (and is written) several times faster.
            double v = std::min(1.0, std::sqrt(static_cast<double>(count / reference)));
            v = std::ceil(v * 15) / 15 * 0.85;
            auto channel = [&](double colour) {
                return static_cast<std::uint32_t>(std::lround(colour * v * 255));
            };
            px[c] = (channel(1) << 24) | (channel(kScan.r) << 16) | (channel(kScan.g) << 8) |
                    channel(kScan.b);
        }
    }
    cairo_surface_mark_dirty(image);
    return image;
}

void CairoCanvas::density(const DensityRaster& raster, const Vec2& origin,
                          const Vec2& along_columns, const Vec2& along_rows) {
    if (raster.empty()) return;
    cairo_surface_t* image = density_image(raster);
    cairo_save(cr_);
    cairo_matrix_t m;
    cairo_matrix_init(&m, along_columns.x(), along_columns.y(), along_rows.x(), along_rows.y(),
                      origin.x(), origin.y());
    cairo_transform(cr_, &m);
    cairo_set_source_surface(cr_, image, 0, 0);
    cairo_pattern_set_filter(cairo_get_source(cr_), CAIRO_FILTER_NEAREST);
    cairo_rectangle(cr_, 0, 0, raster.width, raster.height);
    cairo_fill(cr_);
    cairo_restore(cr_);
    cairo_surface_destroy(image);
}

void CairoCanvas::push_offset(const Vec2& offset) {
    cairo_save(cr_);
    cairo_translate(cr_, offset.x(), offset.y());
}

void CairoCanvas::pop_offset() { cairo_restore(cr_); }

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

}  // namespace floorscan::render
