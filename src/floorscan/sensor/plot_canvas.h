#pragma once

// The drawing surface of the sensor plots (an internal header of plot.cpp): the operations the
// charts need, drawn through cairo (PNG) or written as SVG text.

#include <cairo.h>

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "floorscan/sensor/plot.h"

namespace floorscan::sensor::plot {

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
    virtual void polygon(const std::vector<std::pair<double, double>>& pts, Color fill) = 0;
    virtual void text(double x, double y, const std::string& s, double size, Anchor a,
                      bool vertical = false, bool bold = false) = 0;
    // RGB image, iw x ih pixels, scaled into the rectangle.
    virtual void image(double x, double y, double w, double h,
                       const std::vector<unsigned char>& rgb, int iw, int ih) = 0;
};

std::unique_ptr<Canvas> make_cairo_canvas(cairo_t* cr);
std::unique_ptr<Canvas> make_svg_canvas();
// The SVG document drawn on a canvas made by make_svg_canvas().
std::string svg_document(Canvas& svg_canvas);

}  // namespace floorscan::sensor::plot
