#pragma once

#include <vector>

#include "floorscan/core/point_cloud.h"

namespace floorscan::cloud {

// A direction many surface normals share (the sign of a normal does not count), with the share
// of the normals within 10 degrees of it.
struct NormalMode {
    Vec3d direction = Vec3d::UnitZ();  // unit
    double share = 0;
};

// The most common directions of the (unoriented) normals, strongest first, at least 25 degrees
// apart: on a cube map of the sphere (each normal counted at n and -n), the fullest cells, each
// refined to the principal axis of the normals within 10 degrees. Floors and ceilings give one,
// each wall direction another, whatever the scan's frame. Zero normals are skipped.
std::vector<NormalMode> normal_modes(const std::vector<Vec3f>& normals, std::size_t max_modes);

}  // namespace floorscan::cloud
