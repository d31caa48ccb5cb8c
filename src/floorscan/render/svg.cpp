#include "floorscan/render/svg.h"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "floorscan/core/base64.h"
#include "floorscan/render/canvas.h"
#include "floorscan/render/draw.h"
#include "floorscan/render/underlay.h"

namespace floorscan::render {

namespace {

constexpr double kLevelGapPt = 24;

std::string num(double v, int decimals = 2) {
    if (!std::isfinite(v)) v = 0;
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
    std::string s = buf;
    s.erase(s.find_last_not_of('0') + 1);
    if (!s.empty() && s.back() == '.') s.pop_back();
    return s == "-0" ? "0" : s;
}

std::string colour(const Rgb& c) {
    char buf[8];
    auto byte = [](double v) {
        return static_cast<int>(std::lround(std::clamp(v, 0.0, 1.0) * 255));
    };
    std::snprintf(buf, sizeof buf, "#%02x%02x%02x", byte(c.r), byte(c.g), byte(c.b));
    return buf;
}

std::string escape(const std::string& text) {
    std::string out;
    for (char c : text) {
        switch (c) {
            case '&':
                out += "&amp;";
                break;
            case '<':
                out += "&lt;";
                break;
            case '>':
                out += "&gt;";
                break;
            case '"':
                out += "&quot;";
                break;
            default:
                out += c;
        }
    }
    return out;
}

cairo_status_t append_bytes(void* closure, const unsigned char* data, unsigned int length) {
    static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
    return CAIRO_STATUS_SUCCESS;
}

// Half the difference of DejaVu Sans's ascent and descent per point of size: the baseline's
// distance below the centre of a text line's box.
double baseline_offset_per_pt() {
    static const double offset = [] {
        cairo_surface_t* s = cairo_image_surface_create(CAIRO_FORMAT_A8, 4, 4);
        cairo_t* cr = cairo_create(s);
        select_font(cr, 100, false);
        cairo_font_extents_t fe;
        cairo_font_extents(cr, &fe);
        cairo_destroy(cr);
        cairo_surface_destroy(s);
        return (fe.ascent - fe.descent) / 2 / 100;
    }();
    return offset;
}

class SvgCanvas : public Canvas {
public:
    std::string out;

    void begin_group(const std::string& id, const std::string& label, bool hidden,
                     const std::vector<std::pair<std::string, std::string>>& attributes) override {
        out += "<g";
        if (!id.empty()) out += " id=\"" + escape(id) + "\"";
        if (!label.empty()) {
            out += " inkscape:groupmode=\"layer\" inkscape:label=\"" + escape(label) + "\"";
        }
        for (const auto& [key, value] : attributes) out += " " + key + "=\"" + escape(value) + "\"";
        if (hidden) out += " style=\"display:none\"";
        out += ">\n";
    }
    void end_group() override { out += "</g>\n"; }

    void path(const Polygon& points, bool closed, const Paint& paint) override {
        if (points.empty()) return;
        out += "<path d=\"M" + num(points[0].x()) + " " + num(points[0].y());
        for (std::size_t i = 1; i < points.size(); ++i) {
            out += "L" + num(points[i].x()) + " " + num(points[i].y());
        }
        if (closed) out += "Z";
        out += "\" fill=\"" + (paint.fill ? colour(paint.fill_colour) : std::string("none")) + "\"";
        if (paint.fill && paint.fill_opacity < 1)
            out += " fill-opacity=\"" + num(paint.fill_opacity) + "\"";
        if (paint.stroke) {
            out += " stroke=\"" + colour(paint.stroke_colour) + "\" stroke-width=\"" +
                   num(paint.width) + "\"";
            if (!paint.dashes.empty()) {
                out += " stroke-dasharray=\"";
                for (std::size_t i = 0; i < paint.dashes.size(); ++i) {
                    out += (i ? " " : "") + num(paint.dashes[i]);
                }
                out += "\"";
            }
        }
        out += "/>\n";
    }

    void text(const std::string& text, const Vec2& at, double angle, double size_pt, bool bold,
              const Rgb& c, Align align) override {
        double drop = baseline_offset_per_pt() * size_pt;
        Vec2 base = at + Vec2(-std::sin(angle), std::cos(angle)) * drop;
        out += "<text x=\"" + num(base.x()) + "\" y=\"" + num(base.y()) + "\"";
        if (angle != 0) {
            out += " transform=\"rotate(" + num(angle * 180 / 3.14159265358979323846) + " " +
                   num(base.x()) + " " + num(base.y()) + ")\"";
        }
        out += " font-size=\"" + num(size_pt) + "\"";
        if (bold) out += " font-weight=\"bold\"";
        if (align == Align::kCentre) out += " text-anchor=\"middle\"";
        out += " fill=\"" + colour(c) + "\">" + escape(text) + "</text>\n";
    }

    void density(const DensityRaster& raster, const Vec2& origin, const Vec2& along_columns,
                 const Vec2& along_rows) override {
        if (raster.empty()) return;
        cairo_surface_t* image = density_image(raster);
        std::string png;
        cairo_surface_write_to_png_stream(image, append_bytes, &png);
        cairo_surface_destroy(image);
        out += "<image width=\"" + std::to_string(raster.width) + "\" height=\"" +
               std::to_string(raster.height) +
               "\" preserveAspectRatio=\"none\" transform=\"matrix(" + num(along_columns.x()) +
               " " + num(along_columns.y()) + " " + num(along_rows.x()) + " " +
               num(along_rows.y()) + " " + num(origin.x()) + " " + num(origin.y()) +
               ")\" href=\"data:image/png;base64," + base64_encode(png) + "\"/>\n";
    }

    void push_offset(const Vec2& offset) override {
        out += "<g transform=\"translate(" + num(offset.x()) + " " + num(offset.y()) + ")\">\n";
    }
    void pop_offset() override { out += "</g>\n"; }
};

}  // namespace

Sheet arrange(const std::vector<LevelLayout>& layouts) {
    Sheet sheet;
    std::size_t columns = std::min<std::size_t>(3, layouts.size());
    double y = 0;
    for (std::size_t row_start = 0; row_start < layouts.size(); row_start += columns) {
        double x = 0, row_height = 0;
        for (std::size_t i = row_start; i < std::min(layouts.size(), row_start + columns); ++i) {
            sheet.origins.push_back(Vec2(x, y));
            x += layouts[i].width + kLevelGapPt;
            row_height = std::max(row_height, layouts[i].height);
        }
        sheet.width = std::max(sheet.width, x - kLevelGapPt);
        y += row_height + kLevelGapPt;
    }
    sheet.height = std::max(0.0, y - kLevelGapPt);
    return sheet;
}

std::string svg_document(const PlanDrawing& drawing, const ScanUnderlay* underlay) {
    Sheet sheet = arrange(drawing.levels);
    SvgCanvas canvas;
    std::string title = "floorscan plan";
    for (const auto& l : drawing.levels) title += " \u2013 " + l.title;
    canvas.out =
        "<svg xmlns=\"http://www.w3.org/2000/svg\" "
        "xmlns:inkscape=\"http://www.inkscape.org/namespaces/inkscape\" width=\"" +
        num(sheet.width, 3) + "pt\" height=\"" + num(sheet.height, 3) + "pt\" viewBox=\"0 0 " +
        num(sheet.width, 3) + " " + num(sheet.height, 3) +
        "\" font-family=\"DejaVu Sans, Verdana, sans-serif\">\n<title>" + escape(title) +
        "</title>\n<rect width=\"" + num(sheet.width) + "\" height=\"" + num(sheet.height) +
        "\" fill=\"#fff\"/>\n";
    for (std::size_t i = 0; i < drawing.levels.size(); ++i) {
        const LevelLayout& l = drawing.levels[i];
        const DensityRaster* density =
            underlay && l.level < underlay->levels.size() ? &underlay->levels[l.level] : nullptr;
        canvas.begin_group("", l.title, false,
                           {{"class", "level"}, {"data-level", std::to_string(l.level)}});
        draw_level(canvas, l, sheet.origins[i], svg_layers(), density);
        canvas.end_group();
    }
    canvas.out += "</svg>\n";
    return canvas.out;
}

}  // namespace floorscan::render
