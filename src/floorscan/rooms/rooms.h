#pragma once

#include <vector>

#include "floorscan/core/point_cloud.h"
#include "floorscan/model/floor_plan.h"
#include "floorscan/walls/faces.h"
#include "floorscan/walls/raster.h"

namespace floorscan::rooms {

struct RoomOptions {
    double cell = 0.05;           // m, raster cell for the free-space segmentation
    int free_close_cells = 2;     // closing of the floor/ceiling evidence (sparse scans)
    double wall_extension = 0.2;  // m, faces are drawn this much longer to close corners
    // m, a longer gap between faces closes up to this where the floor is not seen on both sides
    // of it (the wall was not found there: windows, a coarse mesh, a sparse far wall)
    double max_unseen_gap_m = 2.5;
    int wall_pixels = 2;              // drawn face thickness in cells
    double min_area = 1.0;            // m2, smaller spaces are dropped
    double min_wall_contact = 0.4;    // share of a room's outline along drawn walls
    double min_free_share = 0.15;     // share of an enclosed space seen as floor/ceiling
    double snap_distance = 0.25;      // m, an outline edge snaps to a face this close
    double snap_angle_deg = 15;       // and this parallel
    double corridor_max_width = 1.8;  // m, a narrow long room is named "Corridor"
    double corridor_min_aspect = 2.5;
    double open_side_reach = 2.5;  // m, an open space's side moves out onto a face this far
    double open_side_clip = 1.5;   // m, or in onto a face this long (or half the side)
    double min_lobe_face = 0.3;    // m, or onto a shorter face past which only a side lobe lies
    double lobe_fill = 0.5;        // share of the rectangle beyond that face a lobe fills
    double ceiling_search_above_m = 0.2;  // ceiling points up to this above the highest ceiling
    void validate() const;
    // These options for samples `spacing` apart (walls::SampleSpacing): the floor evidence is
    // closed over its own sampling gaps, and faces, which end up to a couple of band samples
    // short of a corner (the normals there mix both walls), are drawn that much longer. Dense
    // input keeps them as they are.
    RoomOptions for_spacing(const walls::SampleSpacing& spacing) const;
};

struct RoomSegmentation {
    std::vector<model::Room> rooms;
    walls::Raster labels;  // CV_32S: 0 = not a room, k = rooms[k - 1]
    walls::Raster walls;   // CV_8U, the drawn faces
    walls::Raster free;    // CV_8U, free space before the walls were cut out
};

// Rooms as the connected free-space regions that walls (faces drawn over their supported
// length, lintels included, so doorways stay closed) separate; each outline is regularised by
// snapping its edges to the least-squares face lines and intersecting consecutive lines.
// Spaces the walls do not close become the rectangle of their solidly seen floor, each side moved
// onto the wall face that runs along it. `viewpoint`: where a single-position scan was taken (or
// null); open spaces that do not contain it are dropped.
RoomSegmentation segment_rooms(const std::vector<walls::Face>& faces,
                               const std::vector<walls::Direction>& directions,
                               const walls::Raster& free_space, const RoomOptions& options,
                               const Vec2d* viewpoint = nullptr);

// Ceiling height per room (median, 5th and 95th percentile above floor_z) from the near-horizontal
// points above the wall band that fall inside the room's label.
void assign_ceilings(RoomSegmentation& segmentation, const PointCloud& levelled, double floor_z,
                     double z_from, double z_to);

}  // namespace floorscan::rooms
