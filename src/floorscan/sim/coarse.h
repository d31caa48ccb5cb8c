#pragma once

#include <cstdint>
#include <vector>

#include "floorscan/core/point_cloud.h"
#include "floorscan/sim/raycast.h"

namespace floorscan::sim {

// Coarse representations of a capture, as robots and headsets store rooms: an occupancy-voxel
// map and a surface mesh fused from the depth rays. Both work in the frame of the points they are
// given (metres) and align their grid with its axes.

// Centres of the voxels of edge `voxel_m` that hold at least `min_points` points, with the mean
// colour of those points.
PointCloud occupancy_voxels(const PointCloud& cloud, double voxel_m, int min_points = 1);

struct FusionOptions {
    double voxel_m = 0.08;   // grid spacing: the mesh's edges are about this long
    double front_m = 0.24;   // truncation in front of a surface, along the ray
    double behind_m = 0.08;  // and behind it: short, so that thin walls keep both faces
    void validate() const;
};

// A truncated signed distance field integrated along every point's ray (from
// `origins[point_origin[i]]` to the point; points without an origin are left out), meshed by
// surface nets: one vertex per grid cube that the zero surface crosses (the mean of its edge
// crossings), one quad per crossed grid edge whose four cubes are all observed. Faces look toward
// the side the rays came from. Vertices in the frame of the points; no colours.
TriangleMesh fused_mesh(const PointCloud& cloud, const std::vector<std::uint32_t>& point_origin,
                        const std::vector<Vec3>& origins, const FusionOptions& options);

}  // namespace floorscan::sim
