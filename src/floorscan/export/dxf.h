#pragma once

#include <string>

#include "floorscan/model/floor_plan.h"

namespace floorscan::exporter {

// How plan.dxf is written. Geometry is always in metres (1 drawing unit = 1 m), in site
// coordinates (plan + model::site_offset_m(plan.frame): a georeferenced scan's own x, y), or in
// the plan frame with `local`.
struct DxfOptions {
    std::string units = "m";                 // of the dimension and label texts: "m" or "cm"
    int level = -1;                          // index of the level to write; -1 writes all
    double level_spacing_m = 3.0;            // gap between levels laid side by side along x (m)
    double default_wall_thickness_m = 0.10;  // outline width when a wall has none (m); DASHED
    double text_height_m = 0.15;             // room labels (m); 3 mm at 1:50
    double dimension_text_height_m = 0.12;   // dimension values (m)
    double dimension_offset_m = 0.40;        // wall face to dimension line (m)
    bool dimensions = true;
    bool room_labels = true;
    bool local = false;  // plan coordinates, around the plan's origin, instead of site coordinates

    // Throws UsageError (stage "dxf") naming the bad field.
    void validate() const;
};

// Writes an ASCII DXF R12 (AC1009) file, atomically: layers WALLS, DOORS, WINDOWS, ROOMS,
// DIMENSIONS, TEXT; walls as closed polyline outlines (gaps at openings, DASHED where the thickness
// is assumed), doors as leaf line + swing ARC, windows as lines, rooms as closed polylines, wall
// and overall dimensions as lines + TEXT, room labels as TEXT. Non-finite geometry (and any beyond
// 10 000 km) is left out with a warning; an empty plan gives a valid file carrying only a note.
// Throws UsageError for bad options or a level index out of range and OutputError when the file
// cannot be written. (The namespace is `exporter`: `export` is a C++ keyword.)
void write_dxf(const model::FloorPlan& plan, const std::string& path,
               const DxfOptions& options = {});

}  // namespace floorscan::exporter
