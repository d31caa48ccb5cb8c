#pragma once

// The steps of face detection along one dominant direction (faces.cpp runs them per direction):
// the direction's points projected onto its normal, the peaks of their offset histogram, each
// peak's free side, doubled peaks merged, and the supported intervals along each line, refitted.

#include <cstddef>
#include <vector>

#include "floorscan/walls/faces.h"

namespace floorscan::walls::detail {

// A vertical point in a direction's frame: u along the normal (the offset), s along the line.
struct Projected {
    double u, s;
    float z;       // in the band's frame (VerticalPoints::band_z)
    float height;  // z itself
};

// Heights of the wall band.
struct Band {
    double lo = 0, hi = 0;
    bool contains(double z) const { return z >= lo && z <= hi; }
};

// Scatter of face inliers about their own face's mean, pooled per direction, in the direction's
// (u, s) frame: its major axis gives the common wall direction by total least squares.
struct Scatter {
    double uu = 0, ss = 0, us = 0, n = 0;
};

// One face line of a direction before it is split along its length.
struct Candidate {
    double u = 0;
    int side = 0;           // +1: the free side is along the direction's normal, -1: against it
    double lo = 0, hi = 0;  // inlier offset range
    bool by_rays = false;   // free side known only from the rays of a single-position scan
    // m, the face lies this far off the fitted line towards its free side: the two faces of a
    // wall thinner than the sampling resolves share one line of samples (free_sides)
    double shift = 0;
};

// What the steps of one direction share.
struct DirectionFrame {
    int index = 0;  // of the direction
    Vec2d n = Vec2d::UnitX(), t = Vec2d::UnitY();
    std::vector<Projected> pts;  // sorted by u
    Band band;
    double floor_z = 0;
};

// The points whose normal lies within `tolerance_rad` of the direction, sorted by offset.
DirectionFrame project_direction(const VerticalPoints& points, const Direction& direction,
                                 int index, double tolerance_rad, const Band& band);

// Offsets of the peaks of the band points' histogram, each the mean of its band inliers.
std::vector<double> offset_peaks(const DirectionFrame& frame, const WallOptions& options);

// The free side of the line at offset u (+1, -1, or 0 when neither side is free), from the
// free-space image, then the floor/ceiling counts, then the rays.
Candidate free_side(const DirectionFrame& frame, double u, const FaceInput& input,
                    const WallOptions& options);

// The candidates of the line at offset peaks[i]: the one of free_side, or, when no other peak
// lies within max_thickness and the free-space image (or, where it saw nothing next to the line,
// the floor/ceiling counts) shows free floor on both sides (a wall thinner than the sampling
// resolves: its two faces' samples form one line), the two faces of that wall, each half
// default_thickness off the line on its own side. None when no side is free.
std::vector<Candidate> free_sides(const DirectionFrame& frame, const std::vector<double>& peaks,
                                  std::size_t i, const FaceInput& input,
                                  const WallOptions& options);

// Doubled faces (SLAM drift): same side, closer than merge_distance, as one candidate.
std::vector<Candidate> merge_doubled(const std::vector<Candidate>& candidates,
                                     const WallOptions& options);

// The faces of one candidate line: its band support split into intervals along the line, each
// refitted by trimmed least squares on its inliers and kept when long and covered enough. The
// inliers' scatter about each face is added to `scatter`.
void split_along(const DirectionFrame& frame, const Candidate& candidate,
                 const WallOptions& options, std::vector<Face>& faces, Scatter& scatter);

// Faces that are the fronts of soffits, wall cupboards and built-ins rather than walls: where the
// wall behind such a front is seen below the band (a kitchen's splashback between worktop and
// wall cupboards) over behind_share of its length, the face moves back onto that wall, unless a
// face of the other side (a wall of the room behind) lies between. Faces that then coincide
// merge. `faces` are the faces of the frame's direction.
void move_fronts_to_walls(const DirectionFrame& frame, const WallOptions& options,
                          std::vector<Face>& faces);

}  // namespace floorscan::walls::detail
