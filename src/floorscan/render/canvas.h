#pragma once

#include <cairo.h>

#include <string>
#include <utility>
#include <vector>

#include "floorscan/render/geometry.h"

namespace floorscan::render {

struct DensityRaster;

struct Rgb {
    double r = 0, g = 0, b = 0;
};

struct Paint {
    bool fill = false;
    Rgb fill_colour;
    double fill_opacity = 1;
    bool stroke = false;
    Rgb stroke_colour;
    double width = 0.5;          // pt
    std::vector<double> dashes;  // pt, on/off; empty: solid
};

enum class Align { kCentre, kStart };

// What the one drawing function (draw.h) draws on: cairo surfaces (PNG, PDF) and the SVG writer,
// which keeps the groups as named layers and writes texts as real text.
class Canvas {
public:
    virtual ~Canvas() = default;
    // A named group (an SVG layer, `hidden` ones start switched off); cairo ignores groups.
    // `attributes` are written on the SVG element (data-* for the viewer).
    virtual void begin_group(
        const std::string& id, const std::string& label, bool hidden,
        const std::vector<std::pair<std::string, std::string>>& attributes) = 0;
    virtual void end_group() = 0;
    virtual void path(const Polygon& points, bool closed, const Paint& paint) = 0;
    // One line of text; `at` is its box's centre (kCentre) or the middle of its left edge
    // (kStart), `angle` turns it about that point (radians, page frame).
    virtual void text(const std::string& text, const Vec2& at, double angle, double size_pt,
                      bool bold, const Rgb& colour, Align align) = 0;
    // A density raster drawn through the affine map from cell (column, row) coordinates to the
    // page: page = origin + column * along_columns + row * along_rows.
    virtual void density(const DensityRaster& raster, const Vec2& origin, const Vec2& along_columns,
                         const Vec2& along_rows) = 0;
    // Moves everything drawn after it by `offset` (pt) until the matching pop.
    virtual void push_offset(const Vec2& offset) = 0;
    virtual void pop_offset() = 0;
};

class CairoCanvas : public Canvas {
public:
    explicit CairoCanvas(cairo_t* cr) : cr_(cr) {}
    void begin_group(const std::string&, const std::string&, bool,
                     const std::vector<std::pair<std::string, std::string>>&) override {}
    void end_group() override {}
    void path(const Polygon& points, bool closed, const Paint& paint) override;
    void text(const std::string& text, const Vec2& at, double angle, double size_pt, bool bold,
              const Rgb& colour, Align align) override;
    void density(const DensityRaster& raster, const Vec2& origin, const Vec2& along_columns,
                 const Vec2& along_rows) override;
    void push_offset(const Vec2& offset) override;
    void pop_offset() override;

private:
    cairo_t* cr_;
};

// The image of a density raster: dark where the scan has many points, transparent where none,
// as premultiplied ARGB32 (row 0 at the raster's origin row). Shared by cairo and the SVG.
cairo_surface_t* density_image(const DensityRaster& raster);

// Sets DejaVu Sans at `size_pt` with unhinted metrics, as both measuring and drawing use it.
void select_font(cairo_t* cr, double size_pt, bool bold);

}  // namespace floorscan::render
