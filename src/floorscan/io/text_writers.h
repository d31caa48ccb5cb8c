#pragma once

#include <string>

#include "floorscan/core/point_cloud.h"

namespace floorscan::io {

// Text point lists: one point a line, "x y z [r g b] [nx ny nz]" separated by `delimiter`
// (' ' for .xyz/.txt, ',' for .csv), with an optional header line naming the columns.
void write_xyz(const std::string& path, const PointCloud& cloud, char delimiter = ' ',
               bool header = false);
// LAS 1.2 point format 2 (colours) or 0, scale 0.1 mm, offset at the cloud's minimum.
void write_las(const std::string& path, const PointCloud& cloud);
void write_obj(const std::string& path, const TriangleMesh& mesh);

}  // namespace floorscan::io
