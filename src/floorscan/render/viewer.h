#pragma once

#include <string>

#include "floorscan/model/floor_plan.h"
#include "floorscan/render/layout.h"
#include "floorscan/render/render.h"

namespace floorscan::render {

struct ScanUnderlay;

// plan.html: one self-contained page (no network): the plan's SVG (svg_document) with pan, zoom,
// layers and levels to switch, the numbers of a clicked room or wall, a list of the rooms, and a
// 3D view (three.js from Debian's libjs-three, inlined at build time) of the walls extruded with
// their openings over the scan's points thinned to options.viewer_max_points.
// `svg` is svg_document(drawing, underlay), made once for plan.svg and the page.
std::string viewer_html(const PlanDrawing& drawing, const model::FloorPlan& plan,
                        const ScanUnderlay* underlay, const RenderOptions& options,
                        const std::string& svg);

}  // namespace floorscan::render
