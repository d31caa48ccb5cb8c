#pragma once

#include <string>

#include "floorscan/model/floor_plan.h"
#include "floorscan/render/layout.h"

namespace floorscan::render {

struct ScanUnderlay;

// Levels side by side, in rows of up to three, each row as tall as its tallest level.
struct Sheet {
    std::vector<Vec2> origins;  // of each level on the combined page
    double width = 0;
    double height = 0;
};
Sheet arrange(const std::vector<LevelLayout>& levels);

// plan.svg: the drawing as SVG with one group per level (class "level", data-level) and, in
// each, one Inkscape layer per kind of content (class "layer <name>": underlay, rooms, walls,
// observed, openings, dimensions, labels); rooms and walls carry data-room / data-wall (their
// index in the level). Texts are real <text>. The underlay and the observed-fraction colouring
// are present but hidden. Coordinates in points.
std::string svg_document(const PlanDrawing& drawing, const ScanUnderlay* underlay);

}  // namespace floorscan::render
