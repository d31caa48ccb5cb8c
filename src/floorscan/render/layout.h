#pragma once

#include <functional>
#include <string>
#include <vector>

#include "floorscan/model/floor_plan.h"
#include "floorscan/render/geometry.h"
#include "floorscan/render/render.h"

namespace floorscan::render {

// Everything of one level's drawing, in page points with y down, before the drawing function
// turns it into cairo calls. Built once and drawn on every surface, so SVG, PNG and PDF agree;
// the label placement is exposed here so tests can check it.

struct TextLine {
    std::string text;
    double size_pt = 9;
    bool bold = false;
};

// Width and height of a text line in points, as cairo's toy font API measures it.
struct TextSize {
    double width = 0;
    double height = 0;  // ascent + descent of the font at that size
};
using TextMeasure = std::function<TextSize(const TextLine&)>;
// Measures with cairo and DejaVu Sans (metrics unhinted, so every surface agrees).
TextMeasure cairo_text_measure();

// A block of centred lines, turned by `angle` (radians, page frame) about its centre.
struct TextBlock {
    std::vector<TextLine> lines;
    Vec2 center = Vec2::Zero();
    double angle = 0;
    double width = 0;
    double height = 0;
    Polygon box() const;
};

struct WallShape {
    Polygon outline;  // one solid piece between openings
    bool assumed_thickness = false;
};

struct OpeningShape {
    model::OpeningType type = model::OpeningType::kDoor;
    Vec2 jamb_a_in = Vec2::Zero(), jamb_a_out = Vec2::Zero();  // wall faces at the first jamb
    Vec2 jamb_b_in = Vec2::Zero(), jamb_b_out = Vec2::Zero();
    Vec2 hinge = Vec2::Zero();     // doors: leaf pivot
    Vec2 leaf_end = Vec2::Zero();  // doors: the open leaf's free end
    Polygon swing_arc;             // doors: quarter circle from leaf_end to the closing jamb
    Polygon footprint;             // convex area kept free of labels
};

struct RoomShape {
    std::string id;
    Polygon polygon;
    int colour = 0;
};

struct DimensionShape {
    Vec2 from = Vec2::Zero(), to = Vec2::Zero();            // measured points
    Vec2 line_from = Vec2::Zero(), line_to = Vec2::Zero();  // the dimension line
    double value_m = 0;
    bool overall = false;
    TextBlock text;
};

struct LevelLayout {
    std::string title;
    std::string units = "m";
    double text_pt = 9;
    TextBlock note;  // shown, in the drawing's frame, when the level has nothing to draw
    double scale_denominator = 50;
    double points_per_metre = 0;
    Vec2 offset = Vec2::Zero();  // added to every coordinate below when drawn
    double width = 0;            // of the level's page (pt)
    double height = 0;
    std::vector<RoomShape> rooms;
    std::vector<WallShape> walls;
    std::vector<OpeningShape> openings;
    std::vector<TextBlock> room_labels;
    std::vector<DimensionShape> dimensions;
    std::vector<std::string> dropped;  // labels that found no free place
    TextBlock heading;
    // Title block and scale bar, below the drawing.
    Vec2 title_block_origin = Vec2::Zero();
    double title_block_width = 0;
    std::vector<TextLine> title_lines;
    Vec2 scale_bar_origin = Vec2::Zero();
    double scale_bar_metres = 1;
    int scale_bar_segments = 1;
};

// Plan coordinates (metres, y up) to page points (y down) for one level.
struct PageTransform {
    double points_per_metre = 0;
    Vec2 plan_min = Vec2::Zero();
    Vec2 plan_max = Vec2::Zero();
    Vec2 to_page(const Vec2& p) const {
        return Vec2((p.x() - plan_min.x()) * points_per_metre,
                    (plan_max.y() - p.y()) * points_per_metre);
    }
};

// Lays out one level. `level` must hold only finite coordinates (render_plan filters them).
// A level with no walls and no rooms becomes a page carrying `empty_note`.
LevelLayout layout_level(
    const model::Level& level, const RenderOptions& options, const TextMeasure& measure,
    const std::string& empty_note = "Nothing to draw: no walls or rooms were found on this level.");

// Drops walls, rooms and openings with non-finite coordinates or beyond 10 000 km, logging how
// many.
model::Level finite_level(const model::Level& level);

// Display strings, shared by the labels and the tests.
std::string format_length(double metres, const std::string& units);  // "3.45" or "345"
std::string format_area(double square_metres);                       // "12.35 m²"
std::string units_suffix(const std::string& units);                  // " m" or " cm"

}  // namespace floorscan::render
