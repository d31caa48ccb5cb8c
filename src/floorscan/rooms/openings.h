#pragma once

#include <vector>

#include "floorscan/core/point_cloud.h"
#include "floorscan/model/floor_plan.h"
#include "floorscan/walls/faces.h"
#include "floorscan/walls/walls.h"

namespace floorscan::rooms {

struct OpeningOptions {
    double cell = 0.025;           // m, along-wall x height cells
    double face_distance = 0.05;   // m, points this close to a face are the wall
    double min_door_width = 0.6;   // m
    double max_door_width = 1.6;   // m
    double min_door_height = 1.8;  // m, a door's gap reaches at least this high from the floor
    double min_window_width = 0.4; // m
    double min_sill = 0.3;         // m, gaps starting higher are windows
    double occluder_depth = 1.0;   // m, points this far in front of a face hide it
    double recess = 0.012;         // m, cells whose points lie this far behind the face are a
                                   // closed door's leaf, not wall
    void validate() const;
};

// Doors, windows and lintel-less openings as gaps in the wall faces: an occupancy image along
// each wall (position x height) from points within face_distance of either face, where cells
// hidden by something in front of the face count as unknown rather than empty. A gap from the
// floor to at least min_door_height under a lintel is a door; without lintel an opening; a gap
// above min_sill with wall below and above is a window. Ids "d1", "o1", "n1" in wall order.
std::vector<model::Opening> find_openings(const std::vector<walls::WallFaces>& walls,
                                          const std::vector<walls::Face>& faces,
                                          const PointCloud& levelled, double floor_z,
                                          double ceiling_z, const OpeningOptions& options);

}  // namespace floorscan::rooms
