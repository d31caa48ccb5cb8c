#pragma once

#include <Eigen/Core>
#include <string>

#include "floorscan/core/point_cloud.h"

namespace floorscan::cloud {

// The proper rotation (det +1) that takes the up direction to +z by the shortest turn. `up` is
// an axis ("+x", "-x", "+y", "-y", "+z", "-z": a quarter turn about a horizontal axis, or a half
// turn about x for "-z") or a vector "x,y,z" (any length > 0). Throws UsageError for anything
// else.
Eigen::Matrix3d up_rotation(const std::string& up);
Eigen::Matrix3d up_rotation(const Vec3d& up);

// What the file or its format says about up, as evidence beside the scan's own: scanners and
// their formats (LAS, E57, PCD) write z up; graphics and AR meshes are y up (glTF by its
// specification) or z up.
struct UpPrior {
    double z_axis_factor = 1.1;  // the z axis's score is multiplied by this
    double z_sign = 0.3;         // sign evidence for +z when z is the axis (units of the cues)
    double y_sign = 0.2;         // ... for +y when y is
    std::string why = "point clouds and meshes are mostly z or y up";
};

struct UpGuess {
    std::string axis = "+z";  // "+y", or the vector when it is no file axis
    Vec3d direction = Vec3d::UnitZ();
    Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
    std::string evidence;
    // 0..1: how clearly the readings (axis, then sign) win; below 0.5 the answer is a guess and
    // a warning names --up.
    double confidence = 0;
    bool ambiguous = false;
    // Coordinates (m) of the floor and ceiling along the up direction, as input coordinates
    // projected on it, and the fraction of the surface they hold; 0 when not found.
    double floor_at = 0, ceiling_at = 0;
    double peak_fraction = 0;
    // m, the lowest distance between consecutive floor and ceiling planes at least 1.8 m apart
    // (a multi-storey scan's storey, not its whole height), else floor to ceiling; 0: none.
    double storey_height = 0;
    // m, total width of doorway-shaped gaps (0.6-1.6 m wide, 1.6-2.4 m high, jambs beside) in the
    // walls across the direction: metric features, so also evidence for the units.
    double doorways_m = 0;
};

// Finds the up direction of an indoor scan (coordinates in metres, any frame, tilted too).
// The cloud is reduced to one point per 5 cm voxel, so that counts measure surface area rather
// than closeness to the sensor, and its normals are estimated. Candidate directions are the most
// common normal directions (floor and ceiling share one, each wall direction another). Along
// each, the heights of the points facing that way give planes; the two strongest at least
// 1.5 m apart are a floor and a ceiling, scored by their strength (less when much further apart
// than a storey) and by how many normals lie along or across the direction (walls at every
// angle, furniture turned any way and open door leaves all stand upright: across the true up,
// but not across a wall's normal), and by the share of the scan the floor and ceiling enclose
// (nothing lies below a floor or above a ceiling but further storeys stacked over slabs; a pair of
// walls encloses one room of several). The z axis is preferred by a factor where readings are
// close.
// The sign comes from gravity, summed over every storey: with oriented normals (meshes), the
// horizontal surfaces between floor and ceiling (table tops, seats) face the same way as the
// floor and the opposite way to the ceiling; thin horizontal surfaces lie within 1.2 m of the
// floor; more clutter stands near the floor than hangs near the ceiling; and the prior.
UpGuess detect_up_axis(const PointCloud& cloud_in_m, const UpPrior& prior = {});

}  // namespace floorscan::cloud
