#include "floorscan/sensor/plot.h"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <sstream>

#include "floorscan/core/atomic_file.h"
#include "floorscan/core/error.h"

namespace floorscan::sensor::plot {

namespace {

enum class Anchor { kStart, kMiddle, kEnd };

// The drawing operations the charts need, with a cairo and an SVG-text implementation.
class Canvas {
public:
    virtual ~Canvas() = default;
    virtual void line(double x1, double y1, double x2, double y2, Color c, double w,
                      bool dashed = false) = 0;
    virtual void polyline(const std::vector<std::pair<double, double>>& pts, Color c, double w,
                          bool dashed) = 0;
    virtual void rect(double x, double y, double w, double h, Color fill, bool stroke = false) = 0;
    virtual void circle(double x, double y, double r, Color c) = 0;
    virtual void text(double x, double y, const std::string& s, double size, Anchor a,
                      bool vertical = false, bool bold = false) = 0;
    // RGB image, iw x ih pixels, scaled into the rectangle.
    virtual void image(double x, double y, double w, double h,
                       const std::vector<unsigned char>& rgb, int iw, int ih) = 0;
};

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

const Color kAxis{0.2, 0.2, 0.2};
const Color kGrid{0.88, 0.88, 0.88};
const Color kWhite{1, 1, 1};

std::string tick_label(double v, double step) {
    char buf[32];
    int decimals = step >= 1 ? 0 : static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
    std::snprintf(buf, sizeof buf, "%.*f", std::min(decimals, 6),
                  std::abs(v) < step * 1e-6 ? 0.0 : v);
    return buf;
}

struct Frame {
    double left = 80, right = kWidth - 30, top = 50, bottom = kHeight - 65;
    double x0 = 0, x1 = 1, y0 = 0, y1 = 1;
    double px(double x) const { return left + (x - x0) / (x1 - x0) * (right - left); }
    double py(double y) const { return bottom - (y - y0) / (y1 - y0) * (bottom - top); }
};

void expand(double& lo, double& hi) {
    if (!std::isfinite(lo) || !std::isfinite(hi)) {
        lo = 0;
        hi = 1;
    }
    if (hi - lo < 1e-12) {
        double pad = std::max(1e-3, std::abs(hi) * 0.05);
        lo -= pad;
        hi += pad;
    }
}

void draw_axes(Canvas& c, const Frame& f, const std::string& title, const std::string& xl,
               const std::string& yl, bool x_ticks) {
    c.rect(0, 0, kWidth, kHeight, kWhite);
    c.text(kWidth / 2.0, 28, title, 17, Anchor::kMiddle, false, true);
    auto yt = nice_ticks(f.y0, f.y1);
    double ystep = yt.size() > 1 ? yt[1] - yt[0] : 1;
    for (double v : yt) {
        c.line(f.left, f.py(v), f.right, f.py(v), kGrid, 1);
        c.text(f.left - 8, f.py(v) + 4, tick_label(v, ystep), 12, Anchor::kEnd);
    }
    if (x_ticks) {
        auto xt = nice_ticks(f.x0, f.x1, 8);
        double xstep = xt.size() > 1 ? xt[1] - xt[0] : 1;
        for (double v : xt) {
            c.line(f.px(v), f.top, f.px(v), f.bottom, kGrid, 1);
            c.line(f.px(v), f.bottom, f.px(v), f.bottom + 5, kAxis, 1);
            c.text(f.px(v), f.bottom + 20, tick_label(v, xstep), 12, Anchor::kMiddle);
        }
    }
    c.line(f.left, f.bottom, f.right, f.bottom, kAxis, 1.5);
    c.line(f.left, f.top, f.left, f.bottom, kAxis, 1.5);
    c.text((f.left + f.right) / 2, kHeight - 18, xl, 14, Anchor::kMiddle);
    c.text(22, (f.top + f.bottom) / 2, yl, 14, Anchor::kMiddle, true);
}

// The legend goes into whichever corner of the plot covers the fewest drawn points.
void draw_legend(Canvas& c, const Frame& f, const std::vector<Series>& series, bool bars,
                 const std::vector<std::pair<double, double>>& occupied) {
    if (series.empty()) return;
    double w = 0;
    for (const auto& s : series) w = std::max(w, 7.5 * s.name.size());
    w += 40;
    double h = 18.0 * series.size() + 8;
    double x = f.right - w - 8, y = f.top + 8;
    std::size_t best = SIZE_MAX;
    for (double cx : {f.right - w - 8, f.left + 8}) {
        for (double cy : {f.top + 8, f.bottom - h - 8}) {
            std::size_t n = 0;
            for (const auto& [px, py] : occupied) {
                n += px >= cx - 4 && px <= cx + w + 4 && py >= cy - 4 && py <= cy + h + 4;
            }
            if (n < best) {
                best = n;
                x = cx;
                y = cy;
            }
        }
    }
    c.rect(x, y, w, h, Color{1, 1, 1}, true);
    for (std::size_t i = 0; i < series.size(); ++i) {
        const auto& s = series[i];
        Color col = palette(s.color >= 0 ? s.color : i);
        double yy = y + 16 + 18.0 * i;
        if (bars) {
            c.rect(x + 8, yy - 10, 18, 10, col);
        } else {
            if (s.line) c.line(x + 6, yy - 4, x + 28, yy - 4, col, 2, s.dashed);
            if (s.markers) c.circle(x + 17, yy - 4, 3.5, col);
        }
        c.text(x + 34, yy, s.name, 12, Anchor::kStart);
    }
}

void draw(Canvas& c, const LineChart& chart) {
    Frame f;
    double xlo = INFINITY, xhi = -INFINITY, ylo = INFINITY, yhi = -INFINITY;
    for (const auto& s : chart.series) {
        for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
            if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
            xlo = std::min(xlo, s.x[i]);
            xhi = std::max(xhi, s.x[i]);
            ylo = std::min(ylo, s.y[i]);
            yhi = std::max(yhi, s.y[i]);
        }
    }
    if (chart.y_from_zero && ylo > 0) ylo = 0;
    expand(xlo, xhi);
    expand(ylo, yhi);
    double ypad = (yhi - ylo) * 0.08, xpad = (xhi - xlo) * 0.03;
    auto xt = nice_ticks(xlo - xpad, xhi + xpad, 8);
    auto yt = nice_ticks(ylo - ypad, yhi + ypad);
    f.x0 = std::min(xlo - xpad, xt.front());
    f.x1 = std::max(xhi + xpad, xt.back());
    f.y0 = chart.y_from_zero && ylo >= 0 ? 0 : std::min(ylo - ypad, yt.front());
    f.y1 = std::max(yhi + ypad, yt.back()) + (yhi - ylo) * 0.05 * chart.series.size();
    draw_axes(c, f, chart.title, chart.x_label, chart.y_label, true);
    std::vector<std::pair<double, double>> occupied;
    for (std::size_t k = 0; k < chart.series.size(); ++k) {
        const auto& s = chart.series[k];
        Color col = palette(s.color >= 0 ? s.color : k);
        std::vector<std::pair<double, double>> pts;
        for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
            if (std::isfinite(s.x[i]) && std::isfinite(s.y[i]))
                pts.emplace_back(f.px(s.x[i]), f.py(s.y[i]));
        }
        if (s.line) c.polyline(pts, col, 2, s.dashed);
        if (s.markers) {
            for (const auto& [x, y] : pts) c.circle(x, y, 4, col);
        }
        for (std::size_t i = 0; i < pts.size(); ++i) {
            occupied.push_back(pts[i]);
            if (i + 1 < pts.size() && s.line) {
                for (int t = 1; t < 20; ++t) {
                    occupied.emplace_back(
                        pts[i].first + (pts[i + 1].first - pts[i].first) * t / 20.0,
                        pts[i].second + (pts[i + 1].second - pts[i].second) * t / 20.0);
                }
            }
        }
    }
    draw_legend(c, f, chart.series, false, occupied);
}

void draw(Canvas& c, const BarChart& chart) {
    Frame f;
    double yhi = 0;
    for (const auto& s : chart.series) {
        for (double v : s.y) {
            if (std::isfinite(v)) yhi = std::max(yhi, v);
        }
    }
    if (yhi <= 0) yhi = 1;
    auto yt = nice_ticks(0, yhi * 1.1);
    f.x0 = 0;
    f.x1 = static_cast<double>(std::max<std::size_t>(1, chart.categories.size()));
    f.y0 = 0;
    f.y1 = std::max(yhi * 1.1, yt.back()) * (1.0 + 0.06 * chart.series.size());
    draw_axes(c, f, chart.title, chart.x_label, chart.y_label, false);
    const double group = (f.right - f.left) / f.x1;
    const double bar = group * 0.8 / std::max<std::size_t>(1, chart.series.size());
    std::vector<std::pair<double, double>> occupied;
    for (std::size_t k = 0; k < chart.categories.size(); ++k) {
        double gx = f.left + group * k + group * 0.1;
        c.text(gx + group * 0.4, f.bottom + 20, chart.categories[k], 12, Anchor::kMiddle);
        for (std::size_t s = 0; s < chart.series.size(); ++s) {
            double v = k < chart.series[s].y.size() ? chart.series[s].y[k] : 0;
            if (!std::isfinite(v) || v <= 0) continue;
            Color col = palette(chart.series[s].color >= 0 ? chart.series[s].color : s);
            c.rect(gx + bar * s, f.py(v), bar * 0.92, f.bottom - f.py(v), col);
            for (double yy = f.py(v); yy <= f.bottom; yy += 8)
                occupied.emplace_back(gx + bar * s, yy);
        }
    }
    draw_legend(c, f, chart.series, true, occupied);
}

// A perceptually ordered map from dark blue through green to yellow (viridis-like, by its
// published anchor colours at 0, 0.25, 0.5, 0.75, 1).
Color colormap(double t) {
    static const Color anchors[] = {{0.267, 0.005, 0.329},
                                    {0.229, 0.322, 0.546},
                                    {0.128, 0.567, 0.551},
                                    {0.369, 0.789, 0.383},
                                    {0.993, 0.906, 0.144}};
    t = std::clamp(t, 0.0, 1.0) * 4;
    int i = std::min(3, static_cast<int>(t));
    double u = t - i;
    const Color& a = anchors[i];
    const Color& b = anchors[i + 1];
    return {a.r + (b.r - a.r) * u, a.g + (b.g - a.g) * u, a.b + (b.b - a.b) * u};
}

void draw(Canvas& c, const HeatMap& map) {
    c.rect(0, 0, kWidth, kHeight, kWhite);
    c.text(kWidth / 2.0, 28, map.title, 17, Anchor::kMiddle, false, true);
    double lo = map.lo, hi = map.hi;
    if (!(hi > lo)) {
        std::vector<float> v;
        for (float x : map.values) {
            if (std::isfinite(x)) v.push_back(x);
        }
        if (v.empty()) {
            lo = 0;
            hi = 1;
        } else {
            std::sort(v.begin(), v.end());
            lo = v[static_cast<std::size_t>(0.02 * (v.size() - 1))];
            hi = v[static_cast<std::size_t>(0.98 * (v.size() - 1))];
        }
        expand(lo, hi);
    }
    const int iw = std::max(1, map.width), ih = std::max(1, map.height);
    std::vector<unsigned char> rgb(static_cast<std::size_t>(iw) * ih * 3, 128);
    for (std::size_t i = 0; i < map.values.size() && i < rgb.size() / 3; ++i) {
        float v = map.values[i];
        Color col = std::isfinite(v) ? colormap((v - lo) / (hi - lo)) : Color{0.6, 0.6, 0.6};
        rgb[3 * i] = static_cast<unsigned char>(col.r * 255);
        rgb[3 * i + 1] = static_cast<unsigned char>(col.g * 255);
        rgb[3 * i + 2] = static_cast<unsigned char>(col.b * 255);
    }
    // Fit the image into the plot area keeping its aspect ratio.
    double area_w = kWidth - 200, area_h = kHeight - 90;
    double scale = std::min(area_w / iw, area_h / ih);
    double w = iw * scale, h = ih * scale;
    double x = 40 + (area_w - w) / 2, y = 50 + (area_h - h) / 2;
    c.image(x, y, w, h, rgb, iw, ih);
    std::string note =
        map.note.empty() ? std::to_string(iw) + " x " + std::to_string(ih) + " px" : map.note;
    c.text(x + w / 2, y + h + 18, note + " (grey: no data)", 12, Anchor::kMiddle);
    // Colour bar.
    double bx = kWidth - 130, by = 60, bh = kHeight - 130;
    std::vector<unsigned char> bar(256 * 3);
    for (int i = 0; i < 256; ++i) {
        Color col = colormap(1.0 - i / 255.0);
        bar[3 * i] = static_cast<unsigned char>(col.r * 255);
        bar[3 * i + 1] = static_cast<unsigned char>(col.g * 255);
        bar[3 * i + 2] = static_cast<unsigned char>(col.b * 255);
    }
    c.image(bx, by, 20, bh, bar, 1, 256);
    auto ticks = nice_ticks(lo, hi, 6);
    double step = ticks.size() > 1 ? ticks[1] - ticks[0] : 1;
    for (double t : ticks) {
        if (t < lo || t > hi) continue;
        double ty = by + bh - (t - lo) / (hi - lo) * bh;
        c.line(bx + 20, ty, bx + 25, ty, kAxis, 1);
        c.text(bx + 28, ty + 4, tick_label(t, step), 12, Anchor::kStart);
    }
    c.text(bx - 12, by + bh / 2, map.bar_label, 13, Anchor::kMiddle, true);
}

template <typename Chart>
void render_png(const Chart& chart, const std::string& path) {
    cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, kWidth, kHeight);
    cairo_t* cr = cairo_create(surface);
    {
        CairoCanvas canvas(cr);
        draw(canvas, chart);
    }
    cairo_destroy(cr);
    AtomicPath out(path);
    cairo_status_t status = cairo_surface_write_to_png(surface, out.temp_path().c_str());
    cairo_surface_destroy(surface);
    if (status != CAIRO_STATUS_SUCCESS) {
        throw OutputError("sensor", path, "",
                          std::string("cannot write PNG: ") + cairo_status_to_string(status));
    }
    out.commit();
}

template <typename Chart>
std::string render_svg(const Chart& chart) {
    SvgCanvas canvas;
    draw(canvas, chart);
    return canvas.finish();
}

}  // namespace

Color palette(std::size_t i) {
    static const Color colors[] = {
        {0.0, 0.447, 0.698}, {0.835, 0.369, 0.0},   {0.0, 0.620, 0.451},   {0.800, 0.475, 0.655},
        {0.902, 0.624, 0.0}, {0.337, 0.706, 0.914}, {0.941, 0.894, 0.259}, {0.0, 0.0, 0.0}};
    return colors[i % (sizeof colors / sizeof colors[0])];
}

std::vector<double> nice_ticks(double lo, double hi, int target) {
    expand(lo, hi);
    double raw = (hi - lo) / std::max(1, target);
    double mag = std::pow(10.0, std::floor(std::log10(raw)));
    double step = mag;
    for (double m : {1.0, 2.0, 5.0, 10.0}) {
        step = m * mag;
        if (step >= raw) break;
    }
    std::vector<double> ticks;
    for (double v = std::ceil(lo / step - 1e-9) * step; v <= hi + step * 1e-9; v += step) {
        ticks.push_back(std::abs(v) < step * 1e-9 ? 0.0 : v);
        if (ticks.size() > 100) break;
    }
    if (ticks.empty()) ticks.push_back(lo);
    return ticks;
}

std::string to_svg(const LineChart& chart) { return render_svg(chart); }
std::string to_svg(const BarChart& chart) { return render_svg(chart); }
std::string to_svg(const HeatMap& map) { return render_svg(map); }
void write_png(const LineChart& chart, const std::string& path) { render_png(chart, path); }
void write_png(const BarChart& chart, const std::string& path) { render_png(chart, path); }
void write_png(const HeatMap& map, const std::string& path) { render_png(map, path); }

template <typename Chart>
std::string save(const Chart& chart, const std::string& base) {
    std::string svg = to_svg(chart);
    write_file_atomic(base + ".svg", svg);
    write_png(chart, base + ".png");
    return svg;
}

template std::string save<LineChart>(const LineChart&, const std::string&);
template std::string save<BarChart>(const BarChart&, const std::string&);
template std::string save<HeatMap>(const HeatMap&, const std::string&);

}  // namespace floorscan::sensor::plot
