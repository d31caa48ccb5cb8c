#pragma once

#include <string>

#include "floorscan/model/floor_plan.h"

namespace floorscan::render {

// How plan.svg, plan.png and plan.pdf are drawn. The drawing is laid out in page points
// (1/72 inch) at an architectural scale, so text sizes are true sizes in the PDF at 100 % zoom.
struct RenderOptions {
    std::string units = "m";          // display units of lengths: "m" or "cm" (areas stay in m²)
    int level = -1;                   // index of the level to draw; -1 draws every level
    bool show_dimensions = true;      // wall lengths and the overall extent
    bool show_room_labels = true;     // name, area, width × length, ceiling height
    bool show_ceiling_height = true;  // the "h 2.50 m" line of room labels
    double scale_denominator = 0;     // 1:N drawing scale; 0 picks 1:50 or the next that fits
    double max_drawing_mm = 800;      // automatic scale: the longer side of a level must fit (mm)
    double margin_mm = 12;            // white border around each level's drawing (mm)
    double text_pt = 9;               // body text size (pt); room names are 1 pt larger
    double min_text_pt = 9;           // labels may shrink to this before lines are dropped (pt)
    double default_wall_thickness_m = 0.10;  // drawn (lighter, dashed) when a wall has none (m)
    double png_pixels_per_metre = 100;  // PNG resolution at the plan's scale (px per plan metre)
    int png_max_side_px = 8000;         // the PNG resolution is lowered to keep within this
    double png_max_megapixels = 40;     // ... and within this many pixels
    // "plan": each level turned by its drawing_rotation_deg (plan.json); "building": turned so
    // its dominant wall direction is horizontal; "scan": the scan's frame.
    std::string orientation = "plan";
    bool write_svg = true;
    bool write_png = true;  // plan.png, and plan-level<N>.png per level when there are several
    bool write_pdf = true;
    bool write_plan_over_scan = true;  // plan-over-scan.png, when a scan underlay is given
    bool write_viewer = true;          // plan.html
    int viewer_max_points = 60000;     // scan points in the viewer's 3D view (thinned)

    // Throws UsageError (stage "render") naming the bad field.
    void validate() const;
};

struct PlanDrawing;
struct ScanUnderlay;

// Writes the drawings of a laid-out plan (layout.h: lay_out_plan) into out_dir, each atomically:
// plan.svg (with layers, the scan underlay among them when given), plan.png (all levels side by
// side) and plan-level<N>.png per level when there are several, plan.pdf (one page per level),
// plan-over-scan.png (the scan's wall-height slice under the plan, walls coloured by the share
// seen; only with an underlay) and plan.html (the viewer). A plan with no levels, or a level
// without walls and rooms, is drawn as a page carrying a note rather than refused: the pipeline
// decides whether that is an error. Throws OutputError when a file cannot be written.
void write_drawings(const PlanDrawing& drawing, const model::FloorPlan& plan,
                    const std::string& out_dir, const RenderOptions& options = {},
                    const ScanUnderlay* underlay = nullptr);

// lay_out_plan and write_drawings in one call. Non-finite coordinates (and any beyond 10 000
// km) are dropped with a warning. Throws UsageError for bad options or a level index out of
// range.
void render_plan(const model::FloorPlan& plan, const std::string& out_dir,
                 const RenderOptions& options = {}, const ScanUnderlay* underlay = nullptr);

}  // namespace floorscan::render
