#pragma once

#include <functional>
#include <string>
#include <vector>

#include "floorscan/model/floor_plan.h"
#include "floorscan/render/geometry.h"
#include "floorscan/render/render.h"

namespace floorscan::render {

// The laid-out drawing of one level: everything that is drawn, in page points with y down, with
// the boxes of its texts. Built once and fed to every output (plan.png, plan.svg, plan.pdf,
// plan.dxf, plan-over-scan.png, plan.html), so they all show the same drawing; the drawing check
// (drawing_check.h) tests it, not the pixels.

struct TextLine {
    std::string text;
    double size_pt = 9;
    bool bold = false;
    double width = 0;   // pt, as measured (make_block fills it in)
    double height = 0;  // pt: ascent + descent of the font at that size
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
    // Centre of line i's box, page frame.
    Vec2 line_center(std::size_t i) const;
};
TextBlock make_block(std::vector<TextLine> lines, const TextMeasure& measure);

struct WallShape {
    Polygon outline;  // one solid piece between openings (mitred at L corners)
    bool assumed_thickness = false;
    std::size_t wall = 0;          // index into the level's walls
    double observed_fraction = 1;  // of the wall's length, supported by scan points
};

struct OpeningShape {
    model::OpeningType type = model::OpeningType::kDoor;
    std::size_t opening = 0;                                   // index into the level's openings
    Vec2 jamb_a_in = Vec2::Zero(), jamb_a_out = Vec2::Zero();  // wall faces at the first jamb
    Vec2 jamb_b_in = Vec2::Zero(), jamb_b_out = Vec2::Zero();
    Vec2 hinge = Vec2::Zero();       // doors: leaf pivot
    Vec2 leaf_end = Vec2::Zero();    // doors: the open leaf's free end
    Vec2 closed_end = Vec2::Zero();  // doors: where the leaf's end rests when closed
    Polygon swing_arc;               // doors: quarter circle from leaf_end to closed_end
    Polygon swing;                   // doors: the swept quarter disc (hinge + arc), convex
};

struct RoomShape {
    std::size_t room = 0;  // index into the level's rooms
    Polygon polygon;
    int colour = 0;
};

enum class DimensionKind {
    kChain,     // one span of a side's chain (corners and openings) outside the walls
    kOverall,   // the building's extent on one side, outermost
    kWall,      // an oblique exterior wall's length, outside it
    kInterior,  // a room's side inside the room, where it fits
};

struct DimensionShape {
    DimensionKind kind = DimensionKind::kChain;
    int chain = -1;  // dimensions of one chain share it
    Vec2 measured_from = Vec2::Zero(), measured_to = Vec2::Zero();  // on the faces measured
    Vec2 from = Vec2::Zero(), to = Vec2::Zero();  // extension lines start here, just off them
    Vec2 line_from = Vec2::Zero(), line_to = Vec2::Zero();  // the dimension line
    double value_m = 0;
    bool overshoot = true;  // the line runs on past its extension lines (not inside rooms)
    TextBlock text;
};

// Extension lines of a dimension (from its measured points to just beyond its line) and the
// dimension line itself, with its short overshoot: what is drawn, and what the check tests.
struct Segment {
    Vec2 a = Vec2::Zero(), b = Vec2::Zero();
};
constexpr double kDimensionOvershootPt = 3;
std::vector<Segment> extension_lines(const DimensionShape& d);
Segment dimension_line(const DimensionShape& d);
// The architectural ticks: short 45° strokes through the ends of the dimension line.
std::vector<Segment> tick_marks(const DimensionShape& d);

// Drawing-frame coordinates (metres, y up; the plan turned by the level's drawing rotation) to
// page points (y down), and back.
struct PageTransform {
    double points_per_metre = 0;
    Vec2 drawing_min = Vec2::Zero();
    Vec2 drawing_max = Vec2::Zero();
    Vec2 to_page(const Vec2& p) const {
        return Vec2((p.x() - drawing_min.x()) * points_per_metre,
                    (drawing_max.y() - p.y()) * points_per_metre);
    }
    Vec2 to_drawing(const Vec2& page) const {
        return Vec2(drawing_min.x() + page.x() / points_per_metre,
                    drawing_max.y() - page.y() / points_per_metre);
    }
};

struct LevelLayout {
    std::size_t level = 0;  // index into the plan's levels
    std::string title;
    std::string units = "m";
    double text_pt = 9;
    double drawing_rotation_deg = 0;  // plan frame to drawing frame (the level's rotation)
    TextBlock note;  // shown, in the drawing's frame, when the level has nothing to draw
    double scale_denominator = 50;
    double points_per_metre = 0;
    PageTransform transform;
    Vec2 offset = Vec2::Zero();  // added to every coordinate below when drawn
    double width = 0;            // of the level's page (pt)
    double height = 0;
    std::vector<RoomShape> rooms;
    std::vector<WallShape> walls;
    std::vector<OpeningShape> openings;
    std::vector<TextBlock> room_labels;  // room_labels[i] belongs to rooms[label_room[i]]
    std::vector<std::size_t> label_room;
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

    // A plan-frame point on the level's page (before `offset`).
    Vec2 plan_to_page(const Vec2& point_in_plan) const;
};

// The laid-out drawing of a plan: one layout per drawn level, in plan order.
struct PlanDrawing {
    std::vector<LevelLayout> levels;
    model::Frame frame;  // the plan's frame (plan.json): where the input's coordinates are
};

// Lays out one level (turned by its drawing_rotation_deg). `level` must hold only finite
// coordinates (lay_out_plan filters them). A level with no walls and no rooms becomes a page
// carrying `empty_note`.
LevelLayout layout_level(
    const model::Level& level, const RenderOptions& options, const TextMeasure& measure,
    const std::string& empty_note = "Nothing to draw: no walls or rooms were found on this level.");

// Lays out the plan's levels (`options.level` selects one), dropping non-finite geometry with a
// warning; a plan without levels gives one page with a note. Throws UsageError for bad options
// or a level index out of range.
PlanDrawing lay_out_plan(const model::FloorPlan& plan, const RenderOptions& options);

// Drops walls, rooms and openings with non-finite coordinates or beyond 10 000 km, logging how
// many.
model::Level finite_level(const model::Level& level);

// Display strings, shared by the labels, every output and the tests; non-finite values show "?".
std::string format_length(double metres, const std::string& units);  // "3.45" or "345"
std::string format_area(double square_metres);                       // "12.35 m²"
std::string units_suffix(const std::string& units);                  // " m" or " cm"

}  // namespace floorscan::render
