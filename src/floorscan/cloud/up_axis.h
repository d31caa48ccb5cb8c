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
};

// Finds the up axis of an indoor scan (coordinates in metres, any axes) from its floor and
// ceiling. For each axis, the coordinate histogram (2 cm bins) is searched for the strongest
// thin peak in its lowest and in its highest third; the axis whose two end peaks hold the most
// points above the local background, with the fewest points beyond them (walls have openings,
// floors and ceilings have nothing past them), wins. Surface normals, when the cloud has them,
// add the fraction of normals along each axis. The sign comes from the normals at the two
// peaks when they are consistently oriented (a floor faces up), otherwise from where the rest
// of the scan lies: furniture, and the sensor's own dense near field, sit in the lower half.
UpGuess detect_up_axis(const PointCloud& cloud_in_m);

}  // namespace floorscan::cloud
