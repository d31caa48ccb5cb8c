#include "floorscan/sensor/plot_canvas.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <sstream>

namespace floorscan::sensor::plot {

namespace {

cairo_surface_t* rgb_surface(const std::vector<unsigned char>& rgb, int iw, int ih) {
    cairo_surface_t* s = cairo_image_surface_create(CAIRO_FORMAT_RGB24, iw, ih);
    unsigned char* data = cairo_image_surface_get_data(s);
    int stride = cairo_image_surface_get_stride(s);
    cairo_surface_flush(s);
    for (int y = 0; y < ih; ++y) {
        auto* row = reinterpret_cast<std::uint32_t*>(data + static_cast<std::size_t>(y) * stride);
        for (int x = 0; x < iw; ++x) {
            const unsigned char* p = &rgb[(static_cast<std::size_t>(y) * iw + x) * 3];
            row[x] = (0xFFu << 24) | (p[0] << 16) | (p[1] << 8) | p[2];
        }
    }
    cairo_surface_mark_dirty(s);
    return s;
}

class CairoCanvas : public Canvas {
public:
    explicit CairoCanvas(cairo_t* cr) : cr_(cr) {
        cairo_select_font_face(cr_, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL,
                               CAIRO_FONT_WEIGHT_NORMAL);
    }
    void line(double x1, double y1, double x2, double y2, Color c, double w, bool dashed) override {
        polyline({{x1, y1}, {x2, y2}}, c, w, dashed);
    }
    void polyline(const std::vector<std::pair<double, double>>& pts, Color c, double w,
                  bool dashed) override {
        if (pts.size() < 2) return;
        cairo_set_source_rgb(cr_, c.r, c.g, c.b);
        cairo_set_line_width(cr_, w);
        double dash[] = {6.0, 4.0};
        cairo_set_dash(cr_, dash, dashed ? 2 : 0, 0);
        cairo_move_to(cr_, pts[0].first, pts[0].second);
        for (std::size_t i = 1; i < pts.size(); ++i)
            cairo_line_to(cr_, pts[i].first, pts[i].second);
        cairo_stroke(cr_);
        cairo_set_dash(cr_, dash, 0, 0);
    }
    void rect(double x, double y, double w, double h, Color fill, bool stroke) override {
        cairo_rectangle(cr_, x, y, w, h);
        cairo_set_source_rgb(cr_, fill.r, fill.g, fill.b);
        if (stroke) {
            cairo_fill_preserve(cr_);
            cairo_set_source_rgb(cr_, 0.3, 0.3, 0.3);
            cairo_set_line_width(cr_, 1);
            cairo_stroke(cr_);
        } else {
            cairo_fill(cr_);
        }
    }
    void polygon(const std::vector<std::pair<double, double>>& pts, Color fill) override {
        if (pts.size() < 3) return;
        cairo_move_to(cr_, pts[0].first, pts[0].second);
        for (std::size_t i = 1; i < pts.size(); ++i)
            cairo_line_to(cr_, pts[i].first, pts[i].second);
        cairo_close_path(cr_);
        cairo_set_source_rgb(cr_, fill.r, fill.g, fill.b);
        cairo_fill_preserve(cr_);
        cairo_set_source_rgb(cr_, 0.3, 0.3, 0.3);
        cairo_set_line_width(cr_, 1);
        cairo_stroke(cr_);
    }
    void circle(double x, double y, double r, Color c) override {
        cairo_new_sub_path(cr_);
        cairo_arc(cr_, x, y, r, 0, 2 * M_PI);
        cairo_set_source_rgb(cr_, c.r, c.g, c.b);
        cairo_fill(cr_);
    }
    void text(double x, double y, const std::string& s, double size, Anchor a, bool vertical,
              bool bold) override {
        cairo_select_font_face(cr_, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL,
                               bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
        cairo_set_font_size(cr_, size);
        cairo_text_extents_t ext;
        cairo_text_extents(cr_, s.c_str(), &ext);
        double dx = a == Anchor::kStart    ? 0
                    : a == Anchor::kMiddle ? -ext.x_advance / 2
                                           : -ext.x_advance;
        cairo_save(cr_);
        cairo_translate(cr_, x, y);
        if (vertical) cairo_rotate(cr_, -M_PI / 2);
        cairo_move_to(cr_, dx, 0);
        cairo_set_source_rgb(cr_, 0.1, 0.1, 0.1);
        cairo_show_text(cr_, s.c_str());
        cairo_restore(cr_);
    }
    void image(double x, double y, double w, double h, const std::vector<unsigned char>& rgb,
               int iw, int ih) override {
        cairo_surface_t* s = rgb_surface(rgb, iw, ih);
        cairo_save(cr_);
        cairo_translate(cr_, x, y);
        cairo_scale(cr_, w / iw, h / ih);
        cairo_set_source_surface(cr_, s, 0, 0);
        cairo_pattern_set_filter(cairo_get_source(cr_), CAIRO_FILTER_NEAREST);
        cairo_rectangle(cr_, 0, 0, iw, ih);
        cairo_fill(cr_);
        cairo_restore(cr_);
        cairo_surface_destroy(s);
    }

private:
    cairo_t* cr_;
};

std::string hex(Color c) {
    char buf[8];
    auto b = [](double v) { return static_cast<int>(std::lround(std::clamp(v, 0.0, 1.0) * 255)); };
    std::snprintf(buf, sizeof buf, "#%02x%02x%02x", b(c.r), b(c.g), b(c.b));
    return buf;
}

std::string escape(const std::string& s) {
    std::string out;
    for (char c : s) {
        if (c == '<')
            out += "&lt;";
        else if (c == '>')
            out += "&gt;";
        else if (c == '&')
            out += "&amp;";
        else if (c == '"')
            out += "&quot;";
        else
            out += c;
    }
    return out;
}

cairo_status_t append_png(void* closure, const unsigned char* data, unsigned int length) {
    static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
    return CAIRO_STATUS_SUCCESS;
}

std::string base64(const std::string& in) {
    static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    std::size_t i = 0;
    for (; i + 2 < in.size(); i += 3) {
        unsigned v = (static_cast<unsigned char>(in[i]) << 16) |
                     (static_cast<unsigned char>(in[i + 1]) << 8) |
                     static_cast<unsigned char>(in[i + 2]);
        out += t[v >> 18];
        out += t[(v >> 12) & 63];
        out += t[(v >> 6) & 63];
        out += t[v & 63];
    }
    if (i < in.size()) {
        unsigned v = static_cast<unsigned char>(in[i]) << 16;
        if (i + 1 < in.size()) v |= static_cast<unsigned char>(in[i + 1]) << 8;
        out += t[v >> 18];
        out += t[(v >> 12) & 63];
        out += i + 1 < in.size() ? t[(v >> 6) & 63] : '=';
        out += '=';
    }
    return out;
}

class SvgCanvas : public Canvas {
public:
    SvgCanvas() {
        out_ << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << kWidth << "\" height=\""
             << kHeight << "\" viewBox=\"0 0 " << kWidth << " " << kHeight
             << "\" font-family=\"DejaVu Sans, Arial, sans-serif\">\n";
    }
    std::string finish() { return out_.str() + "</svg>\n"; }
    void line(double x1, double y1, double x2, double y2, Color c, double w, bool dashed) override {
        out_ << "<line x1=\"" << x1 << "\" y1=\"" << y1 << "\" x2=\"" << x2 << "\" y2=\"" << y2
             << "\" stroke=\"" << hex(c) << "\" stroke-width=\"" << w << "\""
             << (dashed ? " stroke-dasharray=\"6 4\"" : "") << "/>\n";
    }
    void polyline(const std::vector<std::pair<double, double>>& pts, Color c, double w,
                  bool dashed) override {
        if (pts.size() < 2) return;
        out_ << "<polyline fill=\"none\" stroke=\"" << hex(c) << "\" stroke-width=\"" << w << "\""
             << (dashed ? " stroke-dasharray=\"6 4\"" : "") << " points=\"";
        for (const auto& [x, y] : pts) out_ << x << "," << y << " ";
        out_ << "\"/>\n";
    }
    void rect(double x, double y, double w, double h, Color fill, bool stroke) override {
        out_ << "<rect x=\"" << x << "\" y=\"" << y << "\" width=\"" << w << "\" height=\"" << h
             << "\" fill=\"" << hex(fill) << "\"" << (stroke ? " stroke=\"#4d4d4d\"" : "")
             << "/>\n";
    }
    void polygon(const std::vector<std::pair<double, double>>& pts, Color fill) override {
        if (pts.size() < 3) return;
        out_ << "<polygon fill=\"" << hex(fill) << "\" stroke=\"#4d4d4d\" points=\"";
        for (const auto& [x, y] : pts) out_ << x << "," << y << " ";
        out_ << "\"/>\n";
    }
    void circle(double x, double y, double r, Color c) override {
        out_ << "<circle cx=\"" << x << "\" cy=\"" << y << "\" r=\"" << r << "\" fill=\"" << hex(c)
             << "\"/>\n";
    }
    void text(double x, double y, const std::string& s, double size, Anchor a, bool vertical,
              bool bold) override {
        const char* anchor = a == Anchor::kStart    ? "start"
                             : a == Anchor::kMiddle ? "middle"
                                                    : "end";
        out_ << "<text x=\"" << x << "\" y=\"" << y << "\" font-size=\"" << size
             << "\" text-anchor=\"" << anchor << "\" fill=\"#1a1a1a\""
             << (bold ? " font-weight=\"bold\"" : "");
        if (vertical) out_ << " transform=\"rotate(-90 " << x << " " << y << ")\"";
        out_ << ">" << escape(s) << "</text>\n";
    }
    void image(double x, double y, double w, double h, const std::vector<unsigned char>& rgb,
               int iw, int ih) override {
        cairo_surface_t* s = rgb_surface(rgb, iw, ih);
        std::string png;
        cairo_surface_write_to_png_stream(s, append_png, &png);
        cairo_surface_destroy(s);
        out_ << "<image x=\"" << x << "\" y=\"" << y << "\" width=\"" << w << "\" height=\"" << h
             << "\" preserveAspectRatio=\"none\" style=\"image-rendering:pixelated\" "
                "href=\"data:image/png;base64,"
             << base64(png) << "\"/>\n";
    }

private:
    std::ostringstream out_;
};

}  // namespace

std::unique_ptr<Canvas> make_cairo_canvas(cairo_t* cr) { return std::make_unique<CairoCanvas>(cr); }
std::unique_ptr<Canvas> make_svg_canvas() { return std::make_unique<SvgCanvas>(); }
std::string svg_document(Canvas& svg_canvas) {
    return dynamic_cast<SvgCanvas&>(svg_canvas).finish();
}

}  // namespace floorscan::sensor::plot
