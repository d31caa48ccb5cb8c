#pragma once

#include "floorscan/cloud/level.h"
#include "floorscan/cloud/normals.h"
#include "floorscan/cloud/voxel.h"
#include "floorscan/walls/storey_walls.h"

namespace floorscan::walls::testing {

// The pipeline's walls step on a scan, for the walls tests: voxel grid, normals, levelling,
// then the first storey's walls.
inline StoreyWalls walls_step(const PointCloud& scan) {
    PointCloud cloud = cloud::voxel_downsample(scan, 0.015);
    cloud::estimate_normals(cloud);
    auto storey = cloud::level_cloud(cloud).storeys.at(0);
    Bounds3 b = bounds_of(cloud);
    return detect_storey_walls(cloud, storey, {b.min.head<2>(), b.max.head<2>()}, -cloud.origin,
                               WallOptions{}, 0.05);
}

}  // namespace floorscan::walls::testing
