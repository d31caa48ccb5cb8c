#include "floorscan/rooms/openings.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "floorscan/core/error.h"
#include "floorscan/rooms/openings_image.h"

namespace floorscan::rooms {

OpeningOptions OpeningOptions::for_spacing(const walls::SampleSpacing& spacing) const {
    OpeningOptions o = *this;
    const double h = spacing.band_m, pitch = spacing.pitch_m;
    // Samples up to 1.5 cells apart leave few cells empty where a wall was seen (the fill share
    // is relative to the local median) once a cell spans two nearest-neighbour distances (about
    // four samples, an empty cell by chance e^-4).
    if (!(h > 1.5 * cell_m)) {
        constexpr double kCellPitches = 2;
        if (pitch > 0) o.cell_m = std::min(0.2, std::max(cell_m, kCellPitches * pitch));
        return o;
    }
    o.cell_m = h;
    // Voxel centres lie up to half a pitch off the face and off the floor.
    o.face_distance_m = std::max(face_distance_m, 0.6 * pitch + 0.02);
    o.floor_clearance_m = std::max(floor_clearance_m, 0.6 * pitch);
    o.door_band_bottom_m = std::max(door_band_bottom_m, o.floor_clearance_m + h);
    // A gap's column holds a stray sample or two: a cell of blocked height per sample.
    o.door_gap_tolerance_m = std::max(door_gap_tolerance_m, 1.5 * h);
    return o;
}

void OpeningOptions::validate() const {
    auto bad = [](const char* what) { throw UsageError("openings", "", "", what); };
    if (!(cell_m > 0.005 && cell_m <= 0.2)) bad("cell_m must be in (0.005, 0.2] m");
    if (!(min_door_width_m > 0 && max_door_width_m > min_door_width_m))
        bad("need 0 < min_door_width_m < max_door_width_m");
    if (!(min_door_height_m > 0 && max_door_height_m > min_door_height_m))
        bad("need 0 < min_door_height_m < max_door_height_m");
    if (!(recess_m > 0 && max_recess_m > recess_m)) bad("need 0 < recess_m < max_recess_m");
    const double lengths[] = {face_distance_m,
                              behind_margin_m,
                              floor_clearance_m,
                              occluder_depth_m,
                              fill_window_m,
                              fit_margin_m,
                              level_band_above_door_m,
                              min_level_band_m,
                              level_smoothing_m,
                              door_band_bottom_m,
                              door_band_top_margin_m,
                              door_gap_tolerance_m,
                              door_run_slack_m,
                              head_tolerance_m,
                              floor_front_m,
                              floor_band_m,
                              floor_bin_m,
                              min_lintel_m,
                              lintel_search_below_m,
                              leaf_depth_tolerance_m,
                              step_search_out_m,
                              step_search_in_m,
                              flush_near_m,
                              leaf_foot_bottom_m,
                              head_search_below_m,
                              min_window_width_m,
                              min_sill_m,
                              min_window_height_m,
                              window_step_m,
                              window_run_slack_m,
                              edge_search_m,
                              edge_inset_m,
                              reveal_depth_m,
                              dense_cell_points};
    for (double v : lengths) {
        if (!(v > 0 && std::isfinite(v))) bad("lengths and counts must be finite and > 0");
    }
    if (!(flush_far_m > flush_near_m)) bad("need flush_near_m < flush_far_m");
    if (!(leaf_foot_top_m > leaf_foot_bottom_m)) bad("need leaf_foot_bottom_m < leaf_foot_top_m");
    const double shares[] = {min_fill,
                             min_face_fill,
                             min_level_head_share,
                             min_floor_share,
                             leaf_column_share,
                             min_leaf_rows_share,
                             flush_rows_share,
                             leaf_depth_tolerance_share,
                             min_consistent_share,
                             duplicate_share};
    for (double v : shares) {
        if (!(v > 0 && v <= 1)) bad("shares (min_fill, ...) must be in (0, 1]");
    }
}

namespace {

using openings_detail::Found;
using openings_detail::WallImage;

// What one wall gives: its openings, and whether it has both faces and its length (which of two
// copies of one opening stays).
struct WallOpenings {
    std::vector<model::Opening> openings;
    bool both_faces = false;
    double length_m = 0;
};

// The image of one wall with its observed, hidden and levelled faces; false when the wall is too
// short or too sparsely seen to search.
bool wall_image(const walls::WallFaces& wf, const std::vector<walls::Face>& faces,
                const PointCloud& levelled, double floor_z, double height,
                const OpeningOptions& options, WallImage& image) {
    if (!openings_detail::occupancy_image(wf, faces, levelled, floor_z, height, options, image))
        return false;
    for (auto& f : image.face) {
        openings_detail::observed_and_hidden(image, f, options);
        if (f.present) {
            openings_detail::fit_face_line(image, f, options);
            openings_detail::level_to_local_face(image, f, options);
        }
        openings_detail::mark_deep_cells(image, f, options);
    }
    return openings_detail::densely_observed(image, options);
}

// An opening found in the image, on the wall's centre line.
model::Opening to_opening(const walls::WallFaces& wf, const walls::Face& a, const Found& f) {
    const Vec2d wall_dir = (wf.wall.end - wf.wall.start).normalized();
    const Vec2d p = a.at(0.5 * (f.left + f.right));
    model::Opening o;
    o.type = f.type;
    o.wall = wf.wall.id;
    o.width_m = f.right - f.left;
    o.center = wf.wall.start + (p - wf.wall.start).dot(wall_dir) * wall_dir;
    o.bottom_m = f.bottom;
    o.top_m = f.top;
    return o;
}

WallOpenings openings_of_wall(const walls::WallFaces& wf, const std::vector<walls::Face>& faces,
                              const PointCloud& levelled, double floor_z, double height,
                              const OpeningOptions& options) {
    WallOpenings out;
    out.both_faces = wf.face_b >= 0;
    out.length_m = wf.wall.length_m();
    WallImage image;
    if (!wall_image(wf, faces, levelled, floor_z, height, options, image)) return out;
    std::vector<bool> used(image.cols, false);
    std::vector<Found> found = openings_detail::find_doors(image, options, used);
    std::vector<Found> windows = openings_detail::find_windows(image, options, used);
    found.insert(found.end(), windows.begin(), windows.end());
    for (const Found& f : found) out.openings.push_back(to_opening(wf, *image.a, f));
    return out;
}

// One side of a wall can come out as a wall of its own beside the paired one (the faces that two
// rooms saw of it apart by drift), and then the same opening is found in both: of two openings of
// one type whose centres lie closer than duplicate_share of the narrower width, the one in the
// wall with both faces (else the longer wall) stays. Ids in wall order.
std::vector<model::Opening> deduplicate(const std::vector<WallOpenings>& per_wall,
                                        const OpeningOptions& options) {
    std::vector<model::Opening> all;
    std::vector<std::pair<bool, double>> support;
    for (const auto& w : per_wall) {
        all.insert(all.end(), w.openings.begin(), w.openings.end());
        support.insert(support.end(), w.openings.size(), {w.both_faces, w.length_m});
    }
    std::vector<bool> drop(all.size(), false);
    for (std::size_t i = 0; i < all.size(); ++i) {
        for (std::size_t j = i + 1; j < all.size(); ++j) {
            if (drop[i] || drop[j] || all[i].type != all[j].type || all[i].wall == all[j].wall)
                continue;
            if ((all[i].center - all[j].center).norm() >=
                options.duplicate_share * std::min(all[i].width_m, all[j].width_m))
                continue;
            drop[support[i] >= support[j] ? j : i] = true;
        }
    }
    std::vector<model::Opening> kept;
    int doors = 0, windows = 0, openings = 0;
    for (std::size_t i = 0; i < all.size(); ++i) {
        if (drop[i]) continue;
        model::Opening& o = all[i];
        if (o.type == model::OpeningType::kDoor) o.id = "d" + std::to_string(++doors);
        if (o.type == model::OpeningType::kWindow) o.id = "n" + std::to_string(++windows);
        if (o.type == model::OpeningType::kOpening) o.id = "o" + std::to_string(++openings);
        kept.push_back(o);
    }
    return kept;
}

// Walls shorter than this many image rows in height hold no door or window.
constexpr int kMinRows = 10;
// m, a wall top this close to the storey's lowest ceiling is that ceiling.
constexpr double kSameTop = 0.1;

}  // namespace

std::vector<model::Opening> find_openings(const std::vector<walls::WallFaces>& walls,
                                          const std::vector<walls::Face>& faces,
                                          const PointCloud& levelled, double floor_z,
                                          double ceiling_z, const OpeningOptions& options) {
    options.validate();
    const double height = ceiling_z - floor_z;
    if (static_cast<int>(height / options.cell_m) < kMinRows) return {};
    // Walls are independent: each on its own thread, their openings joined in wall order.
    std::vector<WallOpenings> per_wall(walls.size());
    const long wall_count = static_cast<long>(walls.size());
#pragma omp parallel for schedule(dynamic, 1)
    for (long wl = 0; wl < wall_count; ++wl) {
        const auto wi = static_cast<std::size_t>(wl);
        // A wall under a sloped ceiling (a gable) rises above the storey's lowest ceiling; its
        // doors and windows are searched up to its own top.
        const double top = walls[wi].top_z - floor_z;
        const double wall_height = top > height + kSameTop ? top : height;
        per_wall[wi] = openings_of_wall(walls[wi], faces, levelled, floor_z, wall_height, options);
    }
    return deduplicate(per_wall, options);
}

}  // namespace floorscan::rooms
