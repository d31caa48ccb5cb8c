#pragma once

#include "floorscan/render/canvas.h"
#include "floorscan/render/layout.h"

namespace floorscan::render {

struct DensityRaster;

// Which layers a drawing shows. plan.png and plan.pdf: the plan; plan-over-scan.png: the scan
// underlay, walls coloured by the share seen, no dimensions; plan.svg: every layer, the
// underlay and the colouring switched off (as SVG layers a viewer can switch on).
struct DrawLayers {
    bool room_fills = true;
    bool underlay = false;
    bool observed = false;  // walls coloured by their observed fraction, with a legend
    bool dimensions = true;
    bool labels = true;
    bool all_layers = false;  // every layer, those not listed above hidden (SVG)
};
DrawLayers plan_layers();
DrawLayers plan_over_scan_layers();
DrawLayers svg_layers();

// The one drawing function of every image output: draws `layout` with its page's top-left
// corner at `origin` (points). `density` is the level's scan slice, or null.
void draw_level(Canvas& canvas, const LevelLayout& layout, const Vec2& origin,
                const DrawLayers& layers, const DensityRaster* density = nullptr);

// The colour of a wall seen over `fraction` (0-1) of its length: red, through amber, to green.
Rgb observed_colour(double fraction);

}  // namespace floorscan::render
