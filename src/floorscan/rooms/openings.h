#pragma once

#include <vector>

#include "floorscan/core/point_cloud.h"
#include "floorscan/model/floor_plan.h"
#include "floorscan/walls/faces.h"
#include "floorscan/walls/walls.h"

namespace floorscan::rooms {

struct OpeningOptions {
    double cell = 0.025;            // m, along-wall x height cells
    double face_distance = 0.05;    // m, points up to this far in front of a face are the wall
    double min_door_width = 0.6;    // m
    double max_door_width = 1.6;    // m
    double min_door_height = 1.8;   // m, a door's gap reaches at least this high from the floor
    double max_door_height = 2.4;   // m, a closed door's leaf ends below this (lintel above)
    double min_window_width = 0.4;  // m
    double min_sill = 0.3;          // m, gaps starting higher are windows
    double occluder_depth = 1.0;    // m, points this far in front of a face hide it
    double recess = 0.015;     // m, a closed door's leaf lies at least this far behind the face
    double max_recess = 0.08;  // m, ... and at most this far
    double min_fill = 0.25;    // share of the local median point count that makes a cell
                               // observed (relative, so that stray points do not count
                               // at any density)
    void validate() const;
};

// Doors, windows and lintel-less openings in the wall faces, from an occupancy image along each
// wall (position x height) of the points near either face, a cell observed when it holds a share
// of the local median count (so the result does not depend on the point density), and cells
// hidden by something in front of the face unknown rather than empty. Offsets are taken from a
// line fitted to the face's own column medians, so a slightly misfitted face plane does not
// read as a recess.
// - An open door: a gap from the floor to at least min_door_height under a lintel (no lintel:
//   an opening). Its edges are the median over height rows of the last face point before the gap
//   on each side, corrected by the mean sample spacing; the widest of the two faces counts (a
//   leaf standing in the doorway only narrows it on its own side).
// - A closed door: a region min..max_door_width wide from the floor to a top between
//   min_door_height and max_door_height whose points lie a consistent recess..max_recess behind
//   the face, with flush face on both sides and above. Its edges and top are least-squares steps
//   between the two offset levels. Furniture stands in front of a face, never behind it.
// - A window: a gap above min_sill with wall (or something hiding it) below and wall above; its
//   edges, sill and head as for open doors.
// Ids "d1", "o1", "n1" in wall order.
std::vector<model::Opening> find_openings(const std::vector<walls::WallFaces>& walls,
                                          const std::vector<walls::Face>& faces,
                                          const PointCloud& levelled, double floor_z,
                                          double ceiling_z, const OpeningOptions& options);

}  // namespace floorscan::rooms
