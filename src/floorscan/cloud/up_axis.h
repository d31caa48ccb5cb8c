#pragma once

#include <Eigen/Core>
#include <string>

#include "floorscan/core/point_cloud.h"

namespace floorscan::cloud {

// The proper rotation (det +1) that takes `axis` ("+x", "-x", "+y", "-y", "+z", "-z") to +z by
// the shortest turn: a quarter turn about a horizontal axis, or a half turn about x for "-z".
// Throws UsageError for other strings.
Eigen::Matrix3d up_rotation(const std::string& axis);

struct UpGuess {
    std::string axis = "+z";
    Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
    std::string evidence;
    // Coordinates (m) of the floor and ceiling peaks along the up axis, as input coordinates
    // along that axis, and the fraction of the surface they hold; 0 when not found.
    double floor_at = 0, ceiling_at = 0;
    double peak_fraction = 0;
};

// Finds the up axis of an indoor scan (coordinates in metres, any axes) from its floor and
// ceiling. The cloud is first reduced to one point per 5 cm voxel, so that counts measure
// surface area rather than closeness to the sensor. For each axis, the coordinate histogram
// (2 cm bins) gives each position a peak strength: the points within +-6 cm minus the level
// 20-50 cm to the emptier side. The two strongest peaks at least 1.5 m apart are the floor and
// ceiling candidates; their strength, reduced when they are much further apart than a storey
// (2.2-3.6 m), scores the axis, and the best axis wins. Surface normals, when the cloud has
// them, weigh each axis by the fraction of normals along it. The sign comes from the normals of
// horizontal surfaces between floor and ceiling when they agree (table tops and seats face
// up; floors and ceilings both face into the room, so they cannot tell), otherwise from where
// the rest of the surface lies: furniture stands in the lower half.
UpGuess detect_up_axis(const PointCloud& cloud_in_m);

}  // namespace floorscan::cloud
