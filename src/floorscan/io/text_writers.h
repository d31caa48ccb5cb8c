#pragma once

#include <string>

#include "floorscan/core/point_cloud.h"

namespace floorscan::io {

// Text point lists: one point a line, "x y z [i] [r g b] [nx ny nz]" separated by `delimiter`
// (' ' for .xyz/.txt, ',' for .csv), with an optional header line naming the columns
// ("x y z intensity r g b nx ny nz"). Coordinates are written as origin + position in double
// precision, shortest round-trip form.
void write_xyz(const std::string& path, const PointCloud& cloud, char delimiter = ' ',
               bool header = false);
// LAS 1.2 point format 2 (colours) or 0, scale 0.1 mm, offset at the cloud's minimum.
// Intensities are rounded and clamped to 0..65535; 8-bit colours are stored as 16-bit (c * 257).
void write_las(const std::string& path, const PointCloud& cloud);
// Vertices ("v x y z [r g b]", colours as 0..1) and 1-based triangles.
void write_obj(const std::string& path, const TriangleMesh& mesh);

}  // namespace floorscan::io
