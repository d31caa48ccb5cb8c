#pragma once

#include <vector>

#include "floorscan/core/point_cloud.h"

namespace floorscan::cloud {

// The heights of a cloud along one direction (t = p . direction, metres) as the up-axis test
// reads them: a 2 cm histogram of the points whose normal is along the direction (horizontal
// surfaces if it is up), and of all points.
struct HeightProfile {
    double start = 0;  // t of the first bin's lower edge
    double bin = 0.02;
    std::vector<double> horizontal;  // points with their normal within ~15 degrees of the direction
    std::vector<double> all;         // every point
    double horizontal_total = 0, all_total = 0;

    std::ptrdiff_t size() const { return static_cast<std::ptrdiff_t>(all.size()); }
    double at(std::ptrdiff_t i) const { return start + (static_cast<double>(i) + 0.5) * bin; }
    std::ptrdiff_t index(double t) const;
    // Sum of `hist` over the bins [a, b] (clamped to the histogram).
    static double sum(const std::vector<double>& prefix, std::ptrdiff_t a, std::ptrdiff_t b);
};

// Empty when fewer than 10 points are finite or their 1-99 % extent is under 0.3 m.
HeightProfile height_profile(const PointCloud& cloud, const Vec3d& direction);

// A thin horizontal surface across the whole scan (a floor, a ceiling, a slab's face): its height
// and how far its +-6 cm window stands out over the level 20-50 cm to its emptier side, as a
// share of all horizontal points.
struct Plane {
    double t = 0;
    double strength = 0;
};

// Local maxima of that strength (at least 12 cm apart), strongest first.
std::vector<Plane> profile_planes(const HeightProfile& profile);

// The floor-and-ceiling reading of one direction: the strongest plane and the strongest one at
// least min_separation_m from it.
struct PlanePair {
    Plane low, high;  // low.t < high.t
    bool found = false;
};
PlanePair floor_ceiling_pair(const std::vector<Plane>& planes, double min_separation_m);

// 1 for a floor-to-ceiling distance of 2.15-3.65 m, falling off beyond (slowly above: halls
// and atria are tall; fast below: a corridor's two walls are that close).
double storey_likelihood(double separation_m);

// The 2-98 % extent of the points along the direction (m).
double profile_extent(const HeightProfile& profile);

// How far the thin horizontal surfaces (table tops, seats, counters; window heads and lintels
// excluded: a step in the walls' density stands out from one side only) between two planes lie
// near the lower plane rather than the upper one, in the bands `near_m` from each: their
// strengths, as shares of all horizontal points.
struct ThinSurfaces {
    double near_low = 0, near_high = 0;
};
ThinSurfaces thin_surfaces(const HeightProfile& profile, double low_t, double high_t,
                           double near_m);

// The share of all points in the band [gap_m, gap_m + depth_m] above the lower plane and below
// the upper one: furniture stands on the floor.
struct Clutter {
    double near_low = 0, near_high = 0;
};
Clutter clutter_near(const HeightProfile& profile, double low_t, double high_t, double gap_m,
                     double depth_m);

}  // namespace floorscan::cloud
