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
#include "floorscan/sensor/plot_canvas.h"

namespace floorscan::sensor::plot {

namespace {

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

Color color_of(const Series& s, std::size_t k) {
    return s.rgb ? *s.rgb : palette(s.color >= 0 ? static_cast<std::size_t>(s.color) : k);
}

void legend_entry(Canvas& c, const Series& s, Color col, double x, double yy, bool bars) {
    if (bars) {
        c.rect(x + 8, yy - 10, 18, 10, col);
    } else {
        if (s.line) c.line(x + 6, yy - 4, x + 28, yy - 4, col, 2, s.dashed);
        if (s.markers) c.circle(x + 17, yy - 4, 3.5, col);
    }
    c.text(x + 34, yy, s.name, 12, Anchor::kStart);
}

// The legend goes into whichever corner of the plot covers the fewest drawn points.
void draw_legend(Canvas& c, const Frame& f, const std::vector<Series>& series, bool bars,
                 const std::vector<std::pair<double, double>>& occupied) {
    std::vector<std::size_t> named;  // series without a name (a second band edge) stay out
    for (std::size_t i = 0; i < series.size(); ++i) {
        if (!series[i].name.empty()) named.push_back(i);
    }
    if (named.empty()) return;
    double w = 0;
    for (const auto& s : series) w = std::max(w, 7.5 * s.name.size());
    w += 40;
    double h = 18.0 * named.size() + 8;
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
    for (std::size_t k = 0; k < named.size(); ++k) {
        const std::size_t i = named[k];
        legend_entry(c, series[i], color_of(series[i], i), x, y + 16 + 18.0 * k, bars);
    }
}

// The y range of a chart: padded, on tick marks, never past the cap.
void y_range(Frame& f, double ylo, double yhi, bool from_zero, double cap, double headroom) {
    double ypad = (yhi - ylo) * 0.08;
    auto yt = nice_ticks(ylo - ypad, yhi + ypad);
    f.y0 = from_zero && ylo >= 0 ? 0 : std::min(ylo - ypad, yt.front());
    f.y1 = std::max(yhi + ypad, yt.back()) + headroom;
    if (std::isfinite(cap) && f.y1 > cap && yhi <= cap) f.y1 = cap;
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
    double xpad = (xhi - xlo) * 0.03;
    auto xt = nice_ticks(xlo - xpad, xhi + xpad, 8);
    f.x0 = std::min(xlo - xpad, xt.front());
    f.x1 = std::max(xhi + xpad, xt.back());
    y_range(f, ylo, yhi, chart.y_from_zero, chart.y_cap, (yhi - ylo) * 0.05 * chart.series.size());
    draw_axes(c, f, chart.title, chart.x_label, chart.y_label, true);
    std::vector<std::pair<double, double>> occupied;
    for (std::size_t k = 0; k < chart.series.size(); ++k) {
        const auto& s = chart.series[k];
        Color col = color_of(s, k);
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
    double legend_w = 0;
    for (const auto& s : chart.series) legend_w = std::max(legend_w, 8.0 * s.name.size() + 48);
    f.right = kWidth - 20 - legend_w;
    double yhi = 0;
    for (const auto& s : chart.series) {
        for (double v : s.y) {
            if (std::isfinite(v)) yhi = std::max(yhi, v);
        }
    }
    if (yhi <= 0) yhi = 1;
    f.x0 = 0;
    f.x1 = static_cast<double>(std::max<std::size_t>(1, chart.categories.size()));
    y_range(f, 0, yhi, true, chart.y_cap, 0);
    draw_axes(c, f, chart.title, chart.x_label, chart.y_label, false);
    const double group = (f.right - f.left) / f.x1;
    const double bar = group * 0.8 / std::max<std::size_t>(1, chart.series.size());
    for (std::size_t k = 0; k < chart.categories.size(); ++k) {
        double gx = f.left + group * k + group * 0.1;
        c.text(gx + group * 0.4, f.bottom + 20, chart.categories[k], 12, Anchor::kMiddle);
        for (std::size_t s = 0; s < chart.series.size(); ++s) {
            double v = k < chart.series[s].y.size() ? chart.series[s].y[k] : 0;
            if (!std::isfinite(v) || v <= 0) continue;
            c.rect(gx + bar * s, f.py(v), bar * 0.92, f.bottom - f.py(v),
                   color_of(chart.series[s], s));
        }
    }
    const double lx = f.right + 10, ly = f.top;
    c.rect(lx, ly, legend_w, 18.0 * chart.series.size() + 8, kWhite, true);
    for (std::size_t i = 0; i < chart.series.size(); ++i) {
        legend_entry(c, chart.series[i], color_of(chart.series[i], i), lx, ly + 16 + 18.0 * i,
                     true);
    }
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

std::string pct_text(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, v >= 10 ? "%.0f" : "%.1f", v);
    return buf;
}

// The colour bar; a triangle at each end where pixels were clipped, with their share.
void draw_color_bar(Canvas& c, const HeatMap& map, const ColorRange& r) {
    double bx = kWidth - 130, by = 70, bh = kHeight - 150;
    std::vector<unsigned char> bar(256 * 3);
    for (int i = 0; i < 256; ++i) {
        Color col = colormap(1.0 - i / 255.0);
        bar[3 * i] = static_cast<unsigned char>(col.r * 255);
        bar[3 * i + 1] = static_cast<unsigned char>(col.g * 255);
        bar[3 * i + 2] = static_cast<unsigned char>(col.b * 255);
    }
    c.image(bx, by, 20, bh, bar, 1, 256);
    const double label_step = (r.hi - r.lo) / 100;
    if (r.above_pct > 0) {
        c.polygon({{bx, by}, {bx + 20, by}, {bx + 10, by - 14}}, colormap(1));
        c.text(bx + 10, by - 32, "> " + tick_label(r.hi, label_step) + ":", 11, Anchor::kMiddle);
        c.text(bx + 10, by - 19, pct_text(r.above_pct) + " % clipped", 11, Anchor::kMiddle);
    }
    if (r.below_pct > 0) {
        c.polygon({{bx, by + bh}, {bx + 20, by + bh}, {bx + 10, by + bh + 14}}, colormap(0));
        c.text(bx + 10, by + bh + 27, "< " + tick_label(r.lo, label_step) + ":", 11,
               Anchor::kMiddle);
        c.text(bx + 10, by + bh + 40, pct_text(r.below_pct) + " % clipped", 11, Anchor::kMiddle);
    }
    auto ticks = nice_ticks(r.lo, r.hi, 6);
    double step = ticks.size() > 1 ? ticks[1] - ticks[0] : 1;
    for (double t : ticks) {
        if (t < r.lo || t > r.hi) continue;
        double ty = by + bh - (t - r.lo) / (r.hi - r.lo) * bh;
        c.line(bx + 20, ty, bx + 25, ty, kAxis, 1);
        c.text(bx + 28, ty + 4, tick_label(t, step), 12, Anchor::kStart);
    }
    c.text(bx - 12, by + bh / 2, map.bar_label, 13, Anchor::kMiddle, true);
}

void draw(Canvas& c, const HeatMap& map) {
    c.rect(0, 0, kWidth, kHeight, kWhite);
    c.text(kWidth / 2.0, 28, map.title, 17, Anchor::kMiddle, false, true);
    const ColorRange r = color_range(map);
    const int iw = std::max(1, map.width), ih = std::max(1, map.height);
    std::vector<unsigned char> rgb(static_cast<std::size_t>(iw) * ih * 3, 128);
    for (std::size_t i = 0; i < map.values.size() && i < rgb.size() / 3; ++i) {
        float v = map.values[i];
        Color col = std::isfinite(v) ? colormap((v - r.lo) / (r.hi - r.lo)) : Color{0.6, 0.6, 0.6};
        rgb[3 * i] = static_cast<unsigned char>(col.r * 255);
        rgb[3 * i + 1] = static_cast<unsigned char>(col.g * 255);
        rgb[3 * i + 2] = static_cast<unsigned char>(col.b * 255);
    }
    // Fit the image into the plot area keeping its aspect ratio.
    double area_w = kWidth - 200, area_h = kHeight - 110;
    double scale = std::min(area_w / iw, area_h / ih);
    double w = iw * scale, h = ih * scale;
    double x = 40 + (area_w - w) / 2, y = 50 + (area_h - h) / 2;
    c.image(x, y, w, h, rgb, iw, ih);
    std::string note =
        map.note.empty() ? std::to_string(iw) + " x " + std::to_string(ih) + " px" : map.note;
    c.text(x + w / 2, y + h + 18, note + " (grey: no data)", 12, Anchor::kMiddle);
    if (r.below_pct > 0 || r.above_pct > 0) {
        const bool auto_range = !(map.hi > map.lo);
        c.text(x + w / 2, y + h + 36,
               "colours clipped to " + tick_label(r.lo, (r.hi - r.lo) / 100) + " - " +
                   tick_label(r.hi, (r.hi - r.lo) / 100) +
                   (auto_range ? " (2nd to 98th percentile)" : "") + ": " + pct_text(r.below_pct) +
                   " % below, " + pct_text(r.above_pct) + " % above",
               12, Anchor::kMiddle);
    }
    draw_color_bar(c, map, r);
}

template <typename Chart>
void render_png(const Chart& chart, const std::string& path) {
    cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, kWidth, kHeight);
    cairo_t* cr = cairo_create(surface);
    {
        auto canvas = make_cairo_canvas(cr);
        draw(*canvas, chart);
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
    auto canvas = make_svg_canvas();
    draw(*canvas, chart);
    return svg_document(*canvas);
}

}  // namespace

Color palette(std::size_t i) {
    static const Color colors[] = {
        {0.0, 0.447, 0.698}, {0.835, 0.369, 0.0},   {0.0, 0.620, 0.451},   {0.800, 0.475, 0.655},
        {0.902, 0.624, 0.0}, {0.337, 0.706, 0.914}, {0.941, 0.894, 0.259}, {0.0, 0.0, 0.0}};
    return colors[i % (sizeof colors / sizeof colors[0])];
}

Series make_series(const std::string& name, const std::vector<double>& x,
                   const std::vector<double>& y, bool line, bool markers, bool dashed, int color) {
    return Series{name, x, y, line, markers, dashed, color, std::nullopt};
}

LineChart make_line_chart(const std::string& title, const std::string& x_label,
                          const std::string& y_label, bool y_from_zero, double y_cap) {
    return LineChart{title, x_label, y_label, {}, y_from_zero, y_cap};
}

std::vector<Color> sequential_colors(std::size_t n) {
    std::vector<Color> out;
    for (std::size_t i = 0; i < n; ++i) out.push_back(colormap(n > 1 ? 0.9 * i / (n - 1) : 0.3));
    return out;
}

ColorRange color_range(const HeatMap& map) {
    ColorRange r;
    std::vector<float> v;
    for (float x : map.values) {
        if (std::isfinite(x)) v.push_back(x);
    }
    r.lo = map.lo;
    r.hi = map.hi;
    if (!(r.hi > r.lo)) {
        if (v.empty()) {
            r.lo = 0;
            r.hi = 1;
        } else {
            std::sort(v.begin(), v.end());
            r.lo = v[static_cast<std::size_t>(0.02 * (v.size() - 1))];
            r.hi = v[static_cast<std::size_t>(0.98 * (v.size() - 1))];
        }
        expand(r.lo, r.hi);
    }
    std::size_t below = 0, above = 0;
    for (float x : v) {
        below += x < r.lo;
        above += x > r.hi;
    }
    if (!v.empty()) {
        r.below_pct = 100.0 * below / v.size();
        r.above_pct = 100.0 * above / v.size();
    }
    return r;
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
