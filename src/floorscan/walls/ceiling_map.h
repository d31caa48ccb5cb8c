#pragma once

#include "floorscan/walls/faces.h"
#include "floorscan/walls/raster.h"

namespace floorscan::walls {

// The height of the ceiling over each part of the plan, where it varies: sloped attic ceilings
// meeting knee walls, soffits and bulkheads. A wall meets the ceiling over it, so the wall band
// of a vertical point lies just below the ceiling above that point rather than below the storey's
// lowest ceiling.
struct CeilingMapOptions {
    double cell_m = 0.1;         // m, cell of the map
    double reach_m = 0.3;        // m, a point takes the highest ceiling this close (in plan)
    double min_height_m = 0.8;   // m above the floor: lower tops are furniture, not ceilings
    double floor_band_m = 0.06;  // m, floor points lie this close to the floor height
    double wall_above_m = 0.3;   // m, wall rising this far above a low surface: a door head
    double strip_m = 0.5;        // m, lower strips this narrow inside seen ceiling are filled
    void validate() const;
};

struct CeilingMap {
    Raster top;  // CV_32F, the lowest ceiling within reach_m of each cell; 0 where none was seen
    // The local ceiling height over a plan point (m), or `fallback` where none was seen.
    double at(const Vec2d& point_in_plan, double fallback) const;
};

// Per cell, the highest non-vertical surface point of the storey (above min_height_m), counted
// only where the floor under it was seen too: a ceiling is seen from the floor below it, and
// stair treads and the tops of cupboards have no floor under them; and not where wall rises
// wall_above_m above it in its 3 x 3 cells (door heads, beams: a ceiling has nothing above it).
// Lower strips up to strip_m wide inside the seen ceiling (an open door's leaf) are filled from
// the ceiling beside them; the map then holds the lowest ceiling within reach_m.
CeilingMap ceiling_map(const FreeSpaceInput& input, double vertical_max_nz,
                       const CeilingMapOptions& options = {});

// Heights of the vertical points in the frame of the storey's wall band: each point's own band
// lies below the ceiling over it (the local ceiling, up to the storey's dominant ceiling
// `ceiling_z`; the storey's lowest ceiling where the map has none) and is mapped linearly onto
// the storey band `band`, so that one band test serves walls under any ceiling height.
void set_band_heights(VerticalPoints& points, const CeilingMap& map, double floor_z,
                      double ceiling_low_z, double ceiling_z, const WallOptions& options);

// The ceiling height along a wall's centre line (the highest the map has within reach of it),
// or 0 when the map has none there.
double ceiling_along(const CeilingMap& map, const Vec2d& start, const Vec2d& end);

}  // namespace floorscan::walls
