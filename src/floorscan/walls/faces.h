#pragma once

#include <vector>

#include "floorscan/core/point_cloud.h"
#include "floorscan/walls/raster.h"

namespace floorscan::walls {

// How far apart a storey's samples lie (m; 0: not measured), for WallOptions::for_spacing.
struct SampleSpacing {
    double pitch_m = 0;  // the band's vertical points' nearest-neighbour distance (voxel pitch)
    double band_m = 0;   // the surface each of them covers (cloud::surface_spacing)
    double horizontal_m = 0;  // the same for the floor and ceiling points
};

struct WallOptions {
    double vertical_max_nz = 0.3;         // |normal.z| below this: a vertical surface point
    double band_height = 0.6;             // m, the wall band ends this far below the lowest ceiling
    double band_top_margin = 0.06;        // m, gap between band and ceiling (ceiling corner noise)
    double band_min_above_floor = 1.4;    // m, the band never reaches lower (furniture)
    double band_max_above_floor_m = 3.4;  // m, nor higher (tall rooms)
    // Where the band under the ceiling holds fewer wall points per height than this share of the
    // best-seen window of the band's height (no lower than band_min_above_floor), the band reaches
    // down over the highest window holding band_moved_seen_share of that (see seen_band_low).
    double band_min_seen_share = 0.3;
    double band_moved_seen_share = 0.6;
    double direction_bin_deg = 0.5;
    double direction_tolerance_deg = 8;  // a point belongs to a direction within this angle
    double min_direction_share = 0.03;   // of the vertical points, for a dominant direction
    int max_directions = 8;
    double offset_bin = 0.01;        // m, histogram bin across a direction
    double inlier_distance = 0.035;  // m, points this close to a face line fit it
    double merge_distance = 0.07;    // m, parallel same-side faces closer than this merge
    double along_bin = 0.05;         // m, support bins along a face and band coverage cells
    double gap_bridge = 0.3;         // m, band gaps shorter than this are bridged
    double min_length = 0.3;         // m, shorter faces are dropped
    double min_band_coverage = 0.2;  // share of the band a face must cover
    double free_probe = 0.06;        // m, offset at which a face's free side is probed
    double side_cell = 0.02;         // m, cell of the free-space image for side probes
    int side_close_cells = 1;        // that image is closed over this many cells
    // m; when > 0 (sparse floors), that image is made by sparse_free_space instead: floor and
    // ceiling points as discs of this radius, the band points' footprint (side_wall_radius_m)
    // cleared
    double side_floor_radius_m = 0;
    double side_wall_radius_m = 0;
    double min_thickness = 0.04;      // m, opposite faces this far apart form a wall
    double max_thickness = 0.45;      // m
    double default_thickness = 0.1;   // m, single faces: centre line offset by half of this
    double corner_join = 0.35;        // m, wall ends this close to another wall's line join it
    double min_above_floor_m = 0.05;  // vertical points start this far above the floor
    // Fronts of soffits, wall cupboards and built-ins: a face with a parallel line of points
    // behind_min_m..behind_max_m behind it, seen below the band along behind_share of it, is the
    // front of something standing against that wall (see face_behind.cpp).
    double behind_min_m = 0.25;
    double behind_max_m = 0.8;
    double behind_share = 0.5;
    double horizontal_cell_m = 0.05;  // cell of the floor/ceiling counts for sparse side tests
    // m, sampling spacing of the storey's wall band and of its floor and ceiling; 0: measured
    // (cloud::surface_spacing, at least the nearest-neighbour distance). The scale-dependent
    // lengths follow them (for_spacing).
    double point_spacing_m = 0;
    RayOptions rays;  // the single-position scan test and its free space
    void validate() const;
    // These options for points sampled `spacing_m` apart: each scale-dependent length is raised
    // to the multiple of the spacing that one sample needs (see docs/plan-algorithm.md, step 5);
    // dense input (spacing up to 3 cm) keeps them as they are.
    WallOptions for_spacing(double spacing_m) const;
    // The same with the spacing of the points each length is measured on (SampleSpacing).
    WallOptions for_spacing(const SampleSpacing& spacing) const;
};

// A dominant wall direction: the angle of the face normals, modulo 180 degrees.
struct Direction {
    double angle = 0;  // radians in [0, pi)
    double share = 0;  // of the vertical points
    Vec2d normal() const { return {std::cos(angle), std::sin(angle)}; }
};

// One observed wall face: the vertical plane normal . p = offset, seen from the side its normal
// points to (the free side, into a room), supported over [s_min, s_max] along tangent().
struct Face {
    int direction = 0;
    Vec2d normal = Vec2d::UnitX();
    double offset = 0;
    double s_min = 0, s_max = 0;
    double observed_fraction = 0;  // share of [s_min, s_max] with points at any height
    double band_coverage = 0;      // share of the band (along x height) with points
    std::size_t inliers = 0;
    Vec2d tangent() const { return {-normal.y(), normal.x()}; }
    double s_of(const Vec2d& p) const { return p.dot(tangent()); }
    Vec2d at(double s) const { return offset * normal + s * tangent(); }
    Vec2d start() const { return at(s_min); }
    Vec2d end() const { return at(s_max); }
    double length() const { return s_max - s_min; }
};

// The vertical points of one storey, as 2D positions, heights and horizontal normal angles.
struct VerticalPoints {
    std::vector<Vec2d> xy;
    std::vector<float> z;
    std::vector<float> angle;  // normal angle modulo pi, radians
    // Heights in the frame of the storey's wall band (set_band_heights: each point's band lies
    // under the ceiling over it); empty: z itself.
    std::vector<float> band_z;
};

VerticalPoints vertical_points(const PointCloud& levelled, double z_min, double z_max,
                               double vertical_max_nz);

// Peaks of the normal-angle histogram (mod 180 degrees), strongest first.
std::vector<Direction> dominant_directions(const VerticalPoints& points,
                                           const WallOptions& options);

struct FaceInput {
    const VerticalPoints* points = nullptr;
    const std::vector<Direction>* directions = nullptr;
    const Raster* free = nullptr;        // free space at options.side_cell
    const Raster* horizontal = nullptr;  // floor/ceiling point counts (coarser), or null
    const Raster* floor = nullptr;       // floor point counts alone (the same cells), or null
    const Raster* rays = nullptr;  // free space swept by a single-position scan's rays, or null
    double floor_z = 0;
    double ceiling_low_z = 0;
};

// Wall faces: per direction, peaks of the band points' offset histogram, merged when doubled,
// split into supported intervals along the line, each refitted by least squares on its inliers.
// The directions are refined first by total least squares over all faces of each; the refined
// set is stored in `refined` when given (faces refer to it by index).
std::vector<Face> detect_faces(const FaceInput& input, const WallOptions& options,
                               std::vector<Direction>* refined = nullptr);

// The wall band [low, high] for a storey.
std::pair<double, double> wall_band(double floor_z, double ceiling_low_z,
                                    const WallOptions& options);

}  // namespace floorscan::walls
