#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "floorscan/rooms/rooms.h"
#include "floorscan/walls/faces.h"
#include "floorscan/walls/raster.h"

namespace floorscan::rooms {

// The faces drawn over their supported length (CV_8U, 255 on walls), each end drawn on into
// walls and outside (convex corners, faces stopping short of the corner) up to
// options.wall_extension, but not on into open floor (reflex corners, open ends).
cv::Mat draw_faces(const std::vector<walls::Face>& faces, const walls::Raster& free,
                   const RoomOptions& options);

// Closures (CV_8U, 255) of the gaps between faces, so that rooms stay apart where their walls
// were not seen whole: a doorway-sized gap ahead of a face's end (to the next face on its line,
// or across to the face it points at) where the floor narrows there; and a gap up to
// options.max_unseen_gap_m where the floor is not seen on both sides along it (the wall's face
// was missed there), along the line to the next face, across to the face it points at, or round
// a convex corner to the face whose line it meets.
cv::Mat draw_closures(const std::vector<walls::Face>& faces, const cv::Mat& walls,
                      const walls::Raster& free, const RoomOptions& options);

}  // namespace floorscan::rooms
