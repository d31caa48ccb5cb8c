#pragma once

#include <vector>

#include "floorscan/core/point_cloud.h"

namespace floorscan::cloud {

// Doorways in the walls: gaps 0.6-1.6 m wide that run from the floor up to 1.6-2.4 m, with wall
// above them and jambs beside them reaching down to the floor; nothing of that shape hangs from
// a ceiling. Measured, for the space between the planes at `low_t` and `high_t` along `up`, on
// the walls facing `wall_directions` (unit, across up): the total width (m) of such gaps that
// touch the lower plane, and of those that touch the upper one.
struct DoorGaps {
    double from_low_m = 0, from_high_m = 0;
};
DoorGaps door_gaps(const PointCloud& sample, const Vec3d& up, double low_t, double high_t,
                   const std::vector<Vec3d>& wall_directions);

}  // namespace floorscan::cloud
