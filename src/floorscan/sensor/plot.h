#pragma once

#include <cmath>
#include <optional>
#include <string>
#include <vector>

namespace floorscan::sensor::plot {

struct Color {
    double r = 0, g = 0, b = 0;
};
// A qualitative palette (Okabe & Ito 2008, colour-blind safe) for series i.
Color palette(std::size_t i);
// n distinct colours in order along the heat-map colour scale (one per distance: nearer darker).
std::vector<Color> sequential_colors(std::size_t n);

struct Series {
    std::string name;
    std::vector<double> x, y;
    bool line = true;
    bool markers = true;
    bool dashed = false;
    int color = -1;            // palette index, -1 = the series' position
    std::optional<Color> rgb;  // an explicit colour (overrides `color`)
};

Series make_series(const std::string& name, const std::vector<double>& x,
                   const std::vector<double>& y, bool line = true, bool markers = true,
                   bool dashed = false, int color = -1);

// Lines and markers on linear axes with units in the labels, ticks at 1-2-5 steps and a legend.
struct LineChart {
    std::string title, x_label, y_label;
    std::vector<Series> series;
    bool y_from_zero = false;
    double y_cap = NAN;  // the y axis ends here at most (100 for shares in %)
};
LineChart make_line_chart(const std::string& title, const std::string& x_label,
                          const std::string& y_label, bool y_from_zero, double y_cap = NAN);

// Grouped bars: one group per category, one bar per series (values aligned with categories).
// The legend stands right of the plot area, so that no headroom is needed above the bars.
struct BarChart {
    std::string title, x_label, y_label;
    std::vector<std::string> categories;
    std::vector<Series> series;  // y only, one value per category
    double y_cap = NAN;          // the y axis ends here at most (100 for shares in %)
};

// An image of values (row-major, NaN = no data, drawn grey) with a colour bar. Values outside the
// colour range take its end colours; the bar then ends in a triangle labelled with the share of
// pixels clipped there, and the note under the image says so.
struct HeatMap {
    std::string title, bar_label;
    int width = 0, height = 0;
    std::vector<float> values;
    double lo = 0, hi = 0;  // colour range; equal = from the data (2nd to 98th percentile)
    std::string note;       // under the image; default: its size
};

// The colour range of a heat map and the shares of its valid pixels below and above it.
struct ColorRange {
    double lo = 0, hi = 1;
    double below_pct = 0, above_pct = 0;
};
ColorRange color_range(const HeatMap& map);

// Every chart renders through cairo to PNG and as plain SVG text (no ids, so several can be
// inlined in one HTML page). Size in pixels.
constexpr int kWidth = 800;
constexpr int kHeight = 500;

std::string to_svg(const LineChart& chart);
std::string to_svg(const BarChart& chart);
std::string to_svg(const HeatMap& map);
void write_png(const LineChart& chart, const std::string& path);
void write_png(const BarChart& chart, const std::string& path);
void write_png(const HeatMap& map, const std::string& path);

// Writes BASE.svg and BASE.png; returns the SVG text.
template <typename Chart>
std::string save(const Chart& chart, const std::string& base);

// Ticks at 1, 2 or 5 times a power of ten covering [lo, hi], about `target` of them.
std::vector<double> nice_ticks(double lo, double hi, int target = 6);

}  // namespace floorscan::sensor::plot
