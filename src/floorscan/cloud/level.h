#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "floorscan/core/point_cloud.h"

namespace floorscan::cloud {

struct LevelOptions {
    double horizontal_tolerance_deg =
        15;                              // normals within this of vertical are horizontal surfaces
    double bin = 0.02;                   // m, z histogram bin
    double significant_fraction = 0.12;  // a floor/ceiling peak holds this share of the largest
    double max_tilt_deg = 6;             // larger tilts are left alone (the up axis is wrong)
    double min_storey_height = 1.8;      // m, floor to ceiling
    double max_storey_height = 15.0;     // m (halls, churches, warehouses)
    double max_slab_thickness = 1.3;     // m, ceiling of one storey to the floor of the next
    double flat_ceiling_share = 0.5;     // ceiling peaks holding less of the high horizontal
                                         // points than this: a sloped ceiling (quantiles used)
    // Floor to ceiling of rooms: outside this range the plan is made and a warning names the
    // storey (a hall or a loft, or a table top or a void taken for a floor or ceiling).
    double usual_ceiling_min_m = 2.0;
    double usual_ceiling_max_m = 4.5;
    void validate() const;
};

// One storey of the levelled cloud, heights in the levelled frame.
struct Storey {
    double floor_z = 0;
    double ceiling_z = 0;      // the dominant ceiling height (median where it varies)
    double ceiling_low_z = 0;  // the lowest ceiling in the storey (walls reach at least this high)
    double ceiling_high_z = 0;
};

struct LevelResult {
    Eigen::Matrix3d levelled_from_input = Eigen::Matrix3d::Identity();  // a pure rotation
    double tilt_deg = 0;                                                // correction applied
    std::vector<Storey> storeys;                                        // bottom first
};

// Levels a cloud whose z is roughly up and whose normals are set: fits the floor plane to the
// horizontal points of the lowest significant height peak, rotates points and normals so that it
// is horizontal, then splits the height range into storeys at their floor slabs. Throws
// ProcessingError when no floor or no storey can be found.
LevelResult level_cloud(PointCloud& cloud, const LevelOptions& options = {});

// "" when the storey's ceiling height is in the usual range of options, else what to check.
std::string unusual_ceiling(const Storey& storey, const LevelOptions& options);

}  // namespace floorscan::cloud
