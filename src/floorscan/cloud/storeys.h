#pragma once

#include <vector>

#include "floorscan/cloud/level.h"
#include "floorscan/core/point_cloud.h"

namespace floorscan::cloud {

// A horizontal plane of a levelled cloud: a peak of the height histogram of its horizontal
// points (normals within options.horizontal_tolerance_deg of vertical).
struct HorizontalPlane {
    double z = 0;
    double mass = 0;     // horizontal points within +-3 bins
    double area_m2 = 0;  // of its footprint (0.25 m cells holding its points)
    // Vertical surface points over its footprint within 1 m above it and below it, per m2:
    // a floor has walls and furniture above it, a ceiling below it.
    double above = 0, below = 0;
    std::vector<long> cells;  // footprint cells, sorted
    bool floor_like() const { return above > 1.5 * below; }
    bool ceiling_like() const { return below > 1.5 * above; }
};

// The planes whose mass is at least options.significant_fraction of the largest (and 20
// points), lowest first; with footprints only when `footprints` is set.
std::vector<HorizontalPlane> horizontal_planes(const PointCloud& levelled,
                                               const LevelOptions& options, bool footprints);

// The storeys of a levelled cloud, bottom first. The lowest plane is a floor. A storey ends at
// a slab: a ceiling-like plane at least min_storey_height above its floor, then within
// max_slab_thickness above it a floor-like plane whose footprint overlaps the ceiling's. The
// planes between a floor and its slab (or the top of the scan) that are not floor-like are its
// ceilings: the largest is its ceiling height, the lowest of those of at least 2 m2 (and 3 % of the
// floor) its low ceiling (sloped ceilings, lowered bathroom ceilings: the wall band lies below it).
// Storeys without a flat ceiling take the 5/50/98 % quantiles of their high horizontal points.
// Throws ProcessingError when there is no floor or nothing above it.
std::vector<Storey> find_storeys(const PointCloud& levelled, const LevelOptions& options);

}  // namespace floorscan::cloud
