#pragma once

// The parts of the openings step (openings.h), shared by its files: the occupancy image of one
// wall and the searches on it. Internal to rooms/.

#include <algorithm>
#include <cstdint>
#include <vector>

#include "floorscan/rooms/openings.h"

namespace floorscan::rooms::openings_detail {

// A point near one face: position along the wall, height above the floor, offset from the face
// (> 0 in front of it), after the face levels measured from the face's local level.
struct Near {
    float s, z, d;
};

// What one face of a wall holds, cell by cell of the wall's image (column-major).
struct FaceImage {
    bool present = false;
    std::vector<Near> near;  // sorted by s
    std::vector<std::uint32_t> n_near, n_front;
    std::vector<std::uint32_t> n_floor;  // per column, floor points in front of the face
    std::vector<std::uint8_t> obs, hid;
    std::vector<std::uint8_t> deep;  // observed cells whose points lie mostly deeper than
                                     // max_recess_m behind the face: seen through an opening
    std::vector<double> ref;         // per column, the local median count of the occupied cells

    // The near points with s in [s_lo, s_hi) and z in [z_lo, z_hi).
    template <typename F>
    void for_near(double s_lo, double s_hi, double z_lo, double z_hi, F&& fn) const {
        auto it = std::lower_bound(near.begin(), near.end(), s_lo,
                                   [](const Near& p, double s) { return p.s < s; });
        for (; it != near.end() && it->s < s_hi; ++it) {
            if (it->z >= z_lo && it->z < z_hi) fn(*it);
        }
    }
    std::vector<double> offsets(double s_lo, double s_hi, double z_lo, double z_hi) const;
};

// The cells of one wall's image: columns along the face `a` from s0, rows from the floor.
struct WallGrid {
    double s0 = 0, s1 = 0, cell = 0, height = 0;
    int cols = 0, rows = 0;

    std::size_t at(int c, int r) const { return static_cast<std::size_t>(c) * rows + r; }
    std::size_t cells() const { return static_cast<std::size_t>(cols) * rows; }
    int col_of(double s) const {
        return std::clamp(static_cast<int>((s - s0) / cell), 0, cols - 1);
    }
    int row_of(double z) const { return std::clamp(static_cast<int>(z / cell), 0, rows - 1); }
    double s_of_col(int c) const { return s0 + c * cell; }
};

// The occupancy image of one wall: what each of its faces holds.
struct WallImage : WallGrid {
    const walls::Face* a = nullptr;
    const walls::Face* b = nullptr;  // the opposite face, or null
    FaceImage face[2];

    bool obs_any(int c, int r) const {
        return face[0].obs[at(c, r)] || (b && face[1].obs[at(c, r)]);
    }
    // Observed at the face or a leaf's recess (not seen through the wall).
    bool blocks(int c, int r) const {
        const std::size_t i = at(c, r);
        return (face[0].obs[i] && !face[0].deep[i]) || (b && face[1].obs[i] && !face[1].deep[i]);
    }
};

// An opening found in one wall, in the wall's image coordinates (s along face a, heights).
struct Found {
    model::OpeningType type = model::OpeningType::kDoor;
    double left = 0, right = 0, bottom = 0, top = 0;
};

double median(std::vector<double> v);

// Occupancy image: the points from behind_margin_m past max_recess_m behind to face_distance_m
// in front of either face (each point to the nearer face) as near points and counts, the points
// up to occluder_depth_m in front as hiding counts. False when the wall is too short for one.
bool occupancy_image(const walls::WallFaces& wall, const std::vector<walls::Face>& faces,
                     const PointCloud& levelled, double floor_z, double height,
                     const OpeningOptions& options, WallImage& image);
// Observed and hidden cells: counts against min_fill of the local median count.
void observed_and_hidden(const WallGrid& grid, FaceImage& f, const OpeningOptions& options);
// Face levels: offsets from a trimmed line fit of the column medians, then from the local level
// of the face above any door's head.
void fit_face_line(const WallGrid& grid, FaceImage& f, const OpeningOptions& options);
void level_to_local_face(const WallGrid& grid, FaceImage& f, const OpeningOptions& options);
// Deep cells: most of their points lie deeper behind the face than a closed door's leaf can
// (max_recess_m), so the face has an opening there (a leaf at the far side of a thick wall, or
// what lies beyond).
void mark_deep_cells(const WallGrid& grid, FaceImage& f, const OpeningOptions& options);
// Whether the face is observed densely enough for its empty cells to mean anything.
bool densely_observed(const WallImage& image, const OpeningOptions& options);

// Edges of a gap [left, right] (in s) over heights [z_lo, z_hi), the widest of the faces.
void gap_edges(const WallImage& image, const OpeningOptions& options, double left, double right,
               double z_lo, double z_hi, double& out_l, double& out_r);
// Sill and head of a gap over [left, right] around z_mid (either may stay as it was).
void gap_heights(const WallImage& image, const OpeningOptions& options, double left, double right,
                 double z_lo, double z_hi, double z_mid, double& sill, double& head);
// Least-squares step between the face (offset 0) and a level `level` along the first of the
// pairs; the flush side is at the low end when flush_low.
double step_edge(std::vector<std::pair<double, double>> pos_d, double level, bool flush_low);

// Door gaps and closed doors; `used` marks the columns of the doors found.
std::vector<Found> find_doors(const WallImage& image, const OpeningOptions& options,
                              std::vector<bool>& used);
// Windows in the columns not used by doors.
std::vector<Found> find_windows(const WallImage& image, const OpeningOptions& options,
                                const std::vector<bool>& used);

}  // namespace floorscan::rooms::openings_detail
