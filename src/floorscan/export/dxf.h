#pragma once

#include <string>

#include "floorscan/model/floor_plan.h"
#include "floorscan/render/layout.h"

namespace floorscan::exporter {

// How plan.dxf is written. Geometry is in metres (1 drawing unit = 1 m), in each level's drawing
// frame (the plan turned by the level's drawing rotation, as on the PDF page), except for a
// georeferenced scan (model::site_offset_m(frame) not 0), which is written in site coordinates:
// plan + the site offset, in the plan's own orientation (the input's x, y). With `local` every
// scan is drawn in the drawing frame around the plan's origin. Levels after the first are laid
// side by side along x.
struct DxfOptions {
    std::string units = "m";                 // of the dimension and label texts: "m" or "cm"
    int level = -1;                          // index of the level to write; -1 writes all
    double level_spacing_m = 3.0;            // gap between levels laid side by side along x (m)
    double default_wall_thickness_m = 0.10;  // outline width when a wall has none (m); DASHED
    bool dimensions = true;
    bool room_labels = true;
    bool local = false;  // the drawing frame around the plan's origin, never site coordinates

    // Throws UsageError (stage "dxf") naming the bad field.
    void validate() const;
};

// Writes the laid-out drawing (render::lay_out_plan) as an ASCII DXF R12 (AC1009) file,
// atomically: layers WALLS, DOORS, WINDOWS, ROOMS, DIMENSIONS, TEXT; walls as closed polyline
// outlines (gaps at openings, DASHED where the thickness is assumed), doors as leaf line + swing
// ARC, windows as lines, rooms as closed polylines, the dimensions as DIMENSION entities (with
// their blocks), room labels and level names as TEXT; the same drawing as plan.pdf. An empty
// plan gives a valid file carrying only a note. Throws UsageError for bad options and
// OutputError when the file cannot be written. (The namespace is `exporter`: `export` is a C++
// keyword.)
void write_dxf(const render::PlanDrawing& drawing, const std::string& path,
               const DxfOptions& options = {});

// Lays the plan out with the drawings' defaults (units, level and wall thickness from
// `options`) and writes it. Non-finite geometry (and any beyond 10 000 km) is left out with a
// warning; throws UsageError for a level index out of range.
void write_dxf(const model::FloorPlan& plan, const std::string& path,
               const DxfOptions& options = {});

}  // namespace floorscan::exporter
