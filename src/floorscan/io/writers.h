#pragma once

#include <string>

#include "floorscan/core/point_cloud.h"

namespace floorscan::io {

// Writers for debug clouds, simulator output and round-trip tests. All write atomically
// (temporary name, then rename) and carry normals, colours and intensities when present.
enum class PlyEncoding { kBinaryLittleEndian, kBinaryBigEndian, kAscii };
enum class PcdEncoding { kAscii, kBinary, kBinaryCompressed };

void write_ply(const std::string& path, const PointCloud& cloud,
               PlyEncoding encoding = PlyEncoding::kBinaryLittleEndian);
// A mesh as PLY with a face element (vertex_indices as uchar count + int32 indices).
void write_ply_mesh(const std::string& path, const TriangleMesh& mesh,
                    PlyEncoding encoding = PlyEncoding::kBinaryLittleEndian);
void write_pcd(const std::string& path, const PointCloud& cloud,
               PcdEncoding encoding = PcdEncoding::kBinary);

}  // namespace floorscan::io
