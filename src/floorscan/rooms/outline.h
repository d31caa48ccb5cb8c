#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "floorscan/core/point_cloud.h"
#include "floorscan/rooms/rooms.h"
#include "floorscan/walls/faces.h"
#include "floorscan/walls/raster.h"

namespace floorscan::rooms {

// Snaps a raster outline (counter-clockwise) to the face lines: every edge to the nearest face
// within options.snap_distance and snap_angle_deg whose free side faces the room, consecutive
// snapped lines intersected for the corners, raster chamfers between crossing snapped lines
// removed. Returns the regularised polygon.
std::vector<Vec2d> regularise(const std::vector<Vec2d>& outline,
                              const std::vector<walls::Face>& faces,
                              const std::vector<walls::Direction>& directions,
                              const RoomOptions& options);

// The outline of a space the walls do not close: the rectangle along the first dominant direction
// over the robust extent (1 to 99 %) of its observed cells (`mask` over `raster`), so that
// partial scans still give a room whose open sides run along the edge of the seen floor; each
// side then moves onto the parallel face that runs along it (in, or out onto a far wall seen
// sparsely), never out through a wall. regularise() then moves the sides onto their faces.
std::vector<Vec2d> observed_rectangle(const cv::Mat& mask, const walls::Raster& raster,
                                      const std::vector<walls::Direction>& directions,
                                      const std::vector<walls::Face>& faces,
                                      const RoomOptions& options);

}  // namespace floorscan::rooms
