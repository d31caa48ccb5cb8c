#pragma once

#include <vector>

#include "floorscan/core/point_cloud.h"
#include "floorscan/model/floor_plan.h"
#include "floorscan/walls/faces.h"
#include "floorscan/walls/walls.h"

namespace floorscan::rooms {

// The thresholds of the openings step, in the order of its parts (docs/plan-algorithm.md step 7).
// Heights are above the storey's floor; offsets are along the face normal, > 0 in front of it.
struct OpeningOptions {
    // The occupancy image along each wall (position x height) and its observed and hidden cells.
    double cell_m = 0.025;            // image cells along the wall and in height
    double face_distance_m = 0.05;    // points up to this far in front of a face are the wall
    double behind_margin_m = 0.02;    // ... and down to max_recess_m + this behind it
    double floor_clearance_m = 0.02;  // points lower than this are floor, not wall
    double occluder_depth_m = 1.0;    // points this far in front of a face hide it
    double min_fill = 0.25;           // share of the local median point count of the occupied
                                      // cells that makes a cell observed (relative, so that
                                      // stray points do not count at any density)
    double fill_window_m = 0.75;      // the local median is over this far either side
    double min_face_fill = 0.15;      // median share of observed cells in a column for a
                                      // wall to be searched at all
    double dense_cell_points = 2;     // cells typically holding this many points or more
                                      // are wall for windows only with a full neighbourhood
    // Face levels: the face line, then the local level of the face above any door's head.
    double fit_margin_m = 0.1;             // rows this close to the floor or ceiling are left out
    double level_band_above_door_m = 0.3;  // the level band starts this far above a door's head
    double min_level_band_m = 0.15;        // no local level from a narrower band
    double level_smoothing_m = 0.3;        // median of the column levels over this far either side
    // Door gaps: columns empty (and not hidden) from just above the floor to door height.
    double min_door_width_m = 0.6;
    double max_door_width_m = 1.6;
    double min_door_height_m = 1.8;        // a door's gap reaches at least this high from the floor
    double max_door_height_m = 2.4;        // a closed door's leaf ends below this (lintel above)
    double door_band_bottom_m = 0.1;       // door columns are checked from this height ...
    double door_band_top_margin_m = 0.05;  // ... to this below min_door_height_m
    double door_gap_tolerance_m = 0.075;   // blocked height a column of a gap may hold
    double door_run_slack_m = 0.1;         // runs of gap columns this much narrower or wider than
                                           // a door are measured (their edges decide)
    double min_lintel_m = 0.1;             // a head this far below the ceiling has a lintel
    double lintel_search_below_m = 0.2;    // a lintel's underside is searched from this below
                                           // min_door_height_m
    // A doorway is walked through: floor (points this close to it) is seen up to this far in
    // front of it (or through a face alone, to twice this behind it) in this share of its
    // stretches this wide; without it (under a stair's flight, or a sparse scan's unseen floor)
    // its head must be level: this share of its columns have their first blocked and their
    // first solid rows this close (or 1.5 cells) to the door's head.
    double floor_band_m = 0.05;
    double floor_front_m = 0.6;
    double min_floor_share = 0.5;
    double floor_bin_m = 0.15;
    double min_level_head_share = 0.6;
    double head_tolerance_m = 0.1;
    // Closed doors: a leaf recessed by a consistent depth, flush face around it.
    double recess_m = 0.015;            // a closed door's leaf lies at least this far behind the
                                        // face ...
    double max_recess_m = 0.08;         // ... and at most this far
    double leaf_column_share = 0.66;    // a column is leaf when its median offset lies this
                                        // share of recess_m behind the face
    double min_leaf_rows_share = 0.35;  // ... and it has this share of a column's typical
                                        // observed rows
    double flush_rows_share = 0.5;      // the other face is flush when it has this share
    double leaf_depth_tolerance_m = 0.008;     // a leaf column within this of the leaf's depth ...
    double leaf_depth_tolerance_share = 0.35;  // ... or this share of the depth is consistent
    double min_consistent_share = 0.7;         // share of a leaf's columns that must be consistent
    double step_search_out_m = 0.4;            // a leaf's edges are the offset steps within this
                                               // outside its run of columns ...
    double step_search_in_m = 0.3;             // ... and this inside
    double flush_near_m = 0.03;                // flush face is measured from this far past a leaf's
                                               // edge or head ...
    double flush_far_m = 0.15;                 // ... to this far beside it
    double leaf_foot_bottom_m = 0.05;          // the leaf reaches the floor: recessed between these
    double leaf_foot_top_m = 0.4;              // heights
    double head_search_below_m = 0.3;          // a leaf's head is searched from this below
                                               // min_door_height_m up to the ceiling
    // Windows.
    double min_window_width_m = 0.4;
    double min_sill_m = 0.3;  // gaps starting higher are windows
    double min_window_height_m = 0.3;
    double window_step_m = 0.2;        // neighbouring columns with sill and head this close are
                                       // one window
    double window_run_slack_m = 0.05;  // runs this much narrower than a window are measured
    // Edges of gaps, by the dense end of the face's points (and a reveal behind it).
    double edge_search_m = 0.35;    // points this far past a gap's rough edges measure it
    double edge_inset_m = 0.05;     // edges across are measured this far inside a gap
    double reveal_depth_m = 0.025;  // points this far behind the face are a reveal's
    // De-duplication of one opening found in two walls of one wall side.
    double duplicate_share = 0.5;  // centres closer than this share of the narrower width
    void validate() const;
    // These options for walls sampled as `spacing` says (walls::SampleSpacing): the image's
    // cells hold a few samples each (an empty cell is a gap, not a missed sample), and for
    // sparse walls (samples over 1.5 cells apart, 3.75 cm) the lengths measured in cells or
    // offsets (the wall's depth, the floor's clearance, the blocked height a gap may hold)
    // follow; dense input (pitch up to half a cell) keeps them as they are.
    OpeningOptions for_spacing(const walls::SampleSpacing& spacing) const;
};

// Doors, windows and lintel-less openings in the wall faces, from an occupancy image along each
// wall (position x height) of the points near either face, a cell observed when it holds a share
// of the local median count (so the result does not depend on the point density), and cells
// hidden by something in front of the face unknown rather than empty. Offsets are taken from a
// line fitted to the face's own column medians, so a slightly misfitted face plane does not
// read as a recess.
// - An open door: a gap from the floor to at least min_door_height_m under a level lintel (no
//   lintel: an opening), with floor seen in front of it or else a level head. Its edges are the
//   median over height rows of the last face point before the gap on each side, corrected by the
//   mean sample spacing; the widest of the two faces counts (a leaf standing in the doorway only
//   narrows it on its own side).
// - A closed door: a region min..max_door_width_m wide from the floor to a top between
//   min_door_height_m and max_door_height_m whose points lie a consistent recess_m..max_recess_m
//   behind the face, with flush face on both sides and above. Its edges and top are least-squares
//   steps between the two offset levels. Furniture stands in front of a face, never behind it.
// - A window: a gap above min_sill_m with wall (or something hiding it) below and wall above;
//   its edges, sill and head as for open doors.
// Ids "d1", "o1", "n1" in wall order.
std::vector<model::Opening> find_openings(const std::vector<walls::WallFaces>& walls,
                                          const std::vector<walls::Face>& faces,
                                          const PointCloud& levelled, double floor_z,
                                          double ceiling_z, const OpeningOptions& options);

}  // namespace floorscan::rooms
