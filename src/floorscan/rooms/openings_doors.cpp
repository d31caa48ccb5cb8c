// Doors in a wall's image: door gaps (open doors and lintel-less openings) and closed doors, a
// leaf recessed behind the face (docs/plan-algorithm.md step 7).
#include <algorithm>
#include <cmath>
#include <optional>

#include "floorscan/rooms/openings_image.h"

namespace floorscan::rooms::openings_detail {

namespace {

// Fewest observed band rows of a face's column for its offset to count, fewest points of a
// column's median, of a leaf's or step's point set, of a flush level, and of a leaf's columns.
constexpr double kMinSeenRows = 5;
constexpr int kMinColumnPoints = 5, kMinLeafColumns = 5;
constexpr std::size_t kMinLeafPoints = 20, kMinFlushPoints = 10;

// The door band (rows from door_band_bottom_m to just below min_door_height_m) and, per column
// of each face, what it holds there.
struct DoorColumns {
    int r0 = 0, r1 = 0;               // band rows [r0, r1)
    double z0 = 0, z1 = 0;            // band heights
    int tolerance = 0;                // blocked rows a gap's column may hold
    std::vector<char> kind;           // 'e' empty, 'a'/'b' recessed behind that face, 0 neither
    std::vector<double> median[2];    // median offset of the band's points
    std::vector<int> points[2];       // their number
    double typical_seen[2] = {0, 0};  // observed band rows of a typical column
};

bool recessed(const OpeningOptions& options, double offset) {
    return offset <= -options.leaf_column_share * options.recess_m;
}

// Per column the median offset of each face in the band, and how many band rows a column of
// each face typically has observed: scanners with sparse scan lines (a laser scanner far away)
// leave rows out everywhere, the leaf included.
DoorColumns column_offsets(const WallImage& image, const OpeningOptions& options) {
    DoorColumns dc;
    dc.r0 = image.row_of(options.door_band_bottom_m);
    dc.r1 = image.row_of(options.min_door_height_m - options.door_band_top_margin_m);
    dc.z0 = dc.r0 * image.cell;
    dc.z1 = dc.r1 * image.cell;
    dc.tolerance =
        std::max(1, static_cast<int>(std::lround(options.door_gap_tolerance_m / image.cell)));
    dc.kind.assign(image.cols, 0);
    for (int k = 0; k < 2; ++k) {
        const FaceImage& f = image.face[k];
        dc.median[k].assign(image.cols, 0);
        dc.points[k].assign(image.cols, 0);
        std::vector<double> seen;
        for (int c = 0; c < image.cols && f.present; ++c) {
            std::vector<double> d =
                f.offsets(image.s_of_col(c), image.s_of_col(c + 1), dc.z0, dc.z1);
            dc.median[k][c] = median(d);
            dc.points[k][c] = static_cast<int>(d.size());
            int n = 0;
            for (int r = dc.r0; r < dc.r1; ++r) n += f.obs[image.at(c, r)];
            if (n > 0) seen.push_back(n);
        }
        dc.typical_seen[k] = median(seen);
    }
    return dc;
}

// Columns empty (and not hidden) from just above the floor to door height, or recessed behind
// one face there while the other face (if any) is not flush.
void classify_door_columns(const WallImage& image, const OpeningOptions& options, DoorColumns& dc) {
    const FaceImage& fa = image.face[0];
    for (int c = 0; c < image.cols; ++c) {
        int blocked = 0, hidden = 0, seen[2] = {0, 0};
        for (int r = dc.r0; r < dc.r1; ++r) {
            // Through a door of a wall seen from both sides the other room shows up in front of
            // the far face, so only an empty gap in both faces counts there; a wall seen from one
            // side needs its gap not hidden by furniture, which hides rows next to each other
            // (a hidden cell alone is a stray point in front).
            const bool hid =
                fa.hid[image.at(c, r)] && ((r > dc.r0 && fa.hid[image.at(c, r - 1)]) ||
                                           (r + 1 < dc.r1 && fa.hid[image.at(c, r + 1)]));
            blocked += image.blocks(c, r) || (!image.b && hid);
            hidden += hid;
            seen[0] += fa.obs[image.at(c, r)];
            if (image.b) seen[1] += image.face[1].obs[image.at(c, r)];
        }
        if (blocked <= dc.tolerance) {
            dc.kind[c] = 'e';
            continue;
        }
        for (int k = 0; k < 2; ++k) {
            if (!image.face[k].present ||
                seen[k] < std::max(kMinSeenRows, options.min_leaf_rows_share * dc.typical_seen[k]))
                continue;
            if (!recessed(options, dc.median[k][c])) continue;
            if (!image.b && hidden > dc.tolerance) continue;
            int other = 1 - k;
            bool other_flush = image.face[other].present &&
                               seen[other] >= options.flush_rows_share * dc.typical_seen[other] &&
                               !recessed(options, dc.median[other][c]);
            if (!other_flush) dc.kind[c] = k ? 'b' : 'a';
        }
    }
    // A single odd column inside a run is noise.
    for (int c = 1; c + 1 < image.cols; ++c) {
        if (!dc.kind[c] && dc.kind[c - 1] && dc.kind[c + 1]) dc.kind[c] = dc.kind[c - 1];
    }
}

// The columns of a door [left, right] at least edge_inset_m inside its edges.
std::pair<int, int> inner_columns(const WallImage& image, const OpeningOptions& options,
                                  double left, double right) {
    return {image.col_of(left + options.edge_inset_m),
            image.col_of(right - options.edge_inset_m - image.cell)};
}

// Whether a gap's head is level: at least min_level_head_share of its inner columns (heads
// `tops` from column c0: the first blocked row; `solid_tops`: the first of two blocked rows) have
// both heads within head_tolerance_m (or 1.5 cells) of the median first blocked row. The
// profile of a stair's flight beside or behind a wall rises and falls instead.
bool level_head(const WallImage& image, const OpeningOptions& options, int c0,
                const std::vector<double>& tops, const std::vector<double>& solid_tops, double left,
                double right) {
    const auto [i0, i1] = inner_columns(image, options, left, right);
    const int first = std::max(i0, c0);
    const int last = std::min(i1, c0 + static_cast<int>(tops.size()) - 1);
    if (last < first) return false;
    const std::vector<double> inner(tops.begin() + (first - c0), tops.begin() + (last - c0 + 1));
    const double head = median(inner);
    const double tolerance = std::max(options.head_tolerance_m, 1.5 * image.cell);
    int level = 0;
    for (int i = first; i <= last; ++i) {
        level += std::abs(tops[i - c0] - head) <= tolerance &&
                 std::abs(solid_tops[i - c0] - head) <= tolerance;
    }
    return level >= options.min_level_head_share * static_cast<double>(inner.size());
}

// Whether floor is seen in front of a gap (either face, up to floor_front_m from it) in
// min_floor_share of its stretches floor_bin_m wide: a doorway is walked through. Under a
// stair's flight behind a wall, or under a desk below a window whose wall is unseen, the floor
// is hidden.
bool floor_in_front(const WallImage& image, const OpeningOptions& options, double left,
                    double right) {
    const auto [i0, i1] = inner_columns(image, options, left, right);
    const int per_bin =
        std::max(1, static_cast<int>(std::lround(options.floor_bin_m / image.cell)));
    int bins = 0, floor_bins = 0;
    for (int c = i0; c <= i1; c += per_bin) {
        bool floor = false;
        for (int k = c; k < std::min(i1 + 1, c + per_bin); ++k) {
            floor =
                floor || image.face[0].n_floor[k] > 0 || (image.b && image.face[1].n_floor[k] > 0);
        }
        ++bins;
        floor_bins += floor;
    }
    return floor_bins >= options.min_floor_share * bins;
}

// An open door (or a lintel-less opening) over the gap columns c0..c1: its head is the lowest
// observed row from below min_door_height_m up, its edges and head measured at the face; the
// head reaches min_door_height_m (within a cell), and floor is seen in front or the head is
// level.
std::optional<Found> open_door(const WallImage& image, const OpeningOptions& options,
                               const DoorColumns& dc, int c0, int c1) {
    const double run_l = image.s_of_col(c0), run_r = image.s_of_col(c1 + 1);
    std::vector<double> tops, solid_tops;
    const int r_search = image.row_of(options.min_door_height_m - options.lintel_search_below_m);
    for (int k = c0; k <= c1; ++k) {
        int r = r_search;
        while (r < image.rows && !image.blocks(k, r)) ++r;
        tops.push_back(r < image.rows ? r * image.cell : image.height);
        // The head of solid face (two rows blocked): a stray point does not lower it.
        r = r_search;
        while (r + 1 < image.rows && !(image.blocks(k, r) && image.blocks(k, r + 1))) ++r;
        solid_tops.push_back(r + 1 < image.rows ? r * image.cell : image.height);
    }
    Found door;
    door.top = median(tops);
    gap_edges(image, options, run_l, run_r, dc.z0, dc.z1, door.left, door.right);
    // Without floor seen in front (a stair's flight hides it, or a sparse scan missed it) the
    // head must be level by both of its measures; with it, a sparsely seen lintel may have holes.
    if (!floor_in_front(image, options, door.left, door.right) &&
        !level_head(image, options, c0, tops, solid_tops, door.left, door.right))
        return {};
    const bool lintel = door.top < image.height - options.min_lintel_m;
    if (lintel) {
        double unused = 0;
        gap_heights(image, options, door.left, door.right, door.top - options.edge_search_m,
                    std::min(image.height, door.top + options.edge_search_m),
                    door.top - options.lintel_search_below_m, unused, door.top);
    }
    const double width = door.right - door.left;
    if (width < options.min_door_width_m || width > options.max_door_width_m) return {};
    if (door.top < options.min_door_height_m - image.cell) return {};
    door.type = door.top < image.height - options.min_lintel_m ? model::OpeningType::kDoor
                                                               : model::OpeningType::kOpening;
    return door;
}

// The leaf's depth behind face k over a run: the median offset of its points, when it lies
// recess_m..max_recess_m behind (or down to the image's depth, max_recess_m + behind_margin_m: a
// leaf at max_recess_m whose noise straddles it) and most columns with points agree with it. NaN
// otherwise.
double leaf_depth(const WallImage& image, const OpeningOptions& options, const DoorColumns& dc,
                  int k, double run_l, double run_r) {
    const double inset = options.edge_inset_m;
    std::vector<double> inner = image.face[k].offsets(run_l + inset, run_r - inset, dc.z0, dc.z1);
    if (inner.size() < kMinLeafPoints) return std::nan("");
    const double depth = median(inner);
    if (depth > -options.recess_m || depth < -(options.max_recess_m + options.behind_margin_m))
        return std::nan("");
    int consistent = 0, inner_cols = 0;
    for (int c = image.col_of(run_l + inset); c <= image.col_of(run_r - inset); ++c) {
        // Columns without points (a leaf seen by few scan lines) neither confirm nor refute.
        if (dc.points[k][c] < kMinColumnPoints) continue;
        ++inner_cols;
        const double tolerance = std::max(options.leaf_depth_tolerance_m,
                                          options.leaf_depth_tolerance_share * std::abs(depth));
        if (std::abs(dc.median[k][c] - depth) <= tolerance) ++consistent;
    }
    if (inner_cols < kMinLeafColumns || consistent < options.min_consistent_share * inner_cols)
        return std::nan("");
    return depth;
}

// The points (position, offset) or (height, offset) of face k in a box, for a step.
std::vector<std::pair<double, double>> step_points(const FaceImage& f, double s_lo, double s_hi,
                                                   double z_lo, double z_hi, bool along_height) {
    std::vector<std::pair<double, double>> pd;
    f.for_near(s_lo, s_hi, z_lo, z_hi, [&](const Near& p) {
        pd.push_back({along_height ? p.z : p.s, p.d});
    });
    return pd;
}

// The median offset of face k in a box, when it holds enough points.
std::optional<double> flush_level(const FaceImage& f, double s_lo, double s_hi, double z_lo,
                                  double z_hi) {
    std::vector<double> d = f.offsets(s_lo, s_hi, z_lo, z_hi);
    if (d.size() < kMinFlushPoints) return {};
    return median(d);
}

// A closed door over the run of leaf columns c0..c1 of face k: a leaf at a consistent depth,
// its edges and head least-squares steps to the face, flush face beside it on both sides and
// above its head, recessed down to the floor.
std::optional<Found> closed_door(const WallImage& image, const OpeningOptions& options,
                                 const DoorColumns& dc, int k, int c0, int c1) {
    const double run_l = image.s_of_col(c0), run_r = image.s_of_col(c1 + 1);
    const double depth = leaf_depth(image, options, dc, k, run_l, run_r);
    if (!std::isfinite(depth)) return {};
    const FaceImage& f = image.face[k];
    const double mid = 0.5 * (run_l + run_r);
    auto pd = step_points(f, run_l - options.step_search_out_m,
                          std::min(run_l + options.step_search_in_m, mid), dc.z0, dc.z1, false);
    if (pd.size() < kMinLeafPoints) return {};
    Found door;
    door.left = step_edge(pd, depth, true);
    pd = step_points(f, std::max(run_r - options.step_search_in_m, mid),
                     run_r + options.step_search_out_m, dc.z0, dc.z1, false);
    if (pd.size() < kMinLeafPoints) return {};
    door.right = step_edge(pd, depth, false);
    const double width = door.right - door.left;
    if (width < options.min_door_width_m || width > options.max_door_width_m) return {};
    // Flush face beside the leaf on both sides (a recessed panel, not the end of a wall or a
    // setback of the face), and reaching down to the floor.
    const double inset = options.edge_inset_m;
    auto beside_l = flush_level(f, door.left - options.flush_far_m,
                                door.left - options.flush_near_m, dc.z0, dc.z1);
    auto beside_r = flush_level(f, door.right + options.flush_near_m,
                                door.right + options.flush_far_m, dc.z0, dc.z1);
    auto low = flush_level(f, door.left + inset, door.right - inset, options.leaf_foot_bottom_m,
                           options.leaf_foot_top_m);
    if (!beside_l || !beside_r || !low) return {};
    if (*beside_l < depth / 2 || *beside_r < depth / 2 || *low > depth / 2) return {};
    // The head: a step in height from the leaf to the lintel.
    pd = step_points(f, door.left + inset, door.right - inset,
                     options.min_door_height_m - options.head_search_below_m, image.height, true);
    if (pd.size() < kMinLeafPoints) return {};
    door.top = step_edge(pd, depth, false);
    if (door.top < options.min_door_height_m || door.top > options.max_door_height_m ||
        door.top > image.height - options.min_lintel_m)
        return {};
    auto lintel = flush_level(f, door.left + inset, door.right - inset,
                              door.top + options.flush_near_m, image.height);
    if (!lintel || *lintel < depth / 2) return {};
    door.type = model::OpeningType::kDoor;
    return door;
}

}  // namespace

std::vector<Found> find_doors(const WallImage& image, const OpeningOptions& options,
                              std::vector<bool>& used) {
    DoorColumns dc = column_offsets(image, options);
    classify_door_columns(image, options, dc);
    std::vector<Found> out;
    const int cols = image.cols;
    for (int c = 1; c < cols - 1;) {
        if (!dc.kind[c]) {
            ++c;
            continue;
        }
        int c1 = c;
        while (c1 + 1 < cols - 1 && dc.kind[c1 + 1]) ++c1;
        int c0 = c;
        c = c1 + 1;
        int counts[3] = {0, 0, 0};
        for (int k = c0; k <= c1; ++k) ++counts[dc.kind[k] == 'e' ? 0 : dc.kind[k] == 'a' ? 1 : 2];
        const int k_face = counts[1] >= counts[2] ? 0 : 1;
        if (counts[0] < counts[1] + counts[2]) {
            // A leaf's columns seen by few scan lines still lie at its depth: take them in.
            auto leaf_like = [&](int k) {
                return k > 0 && k < cols - 1 && dc.points[k_face][k] >= kMinColumnPoints &&
                       recessed(options, dc.median[k_face][k]);
            };
            while (leaf_like(c0 - 1)) --c0, ++counts[1 + k_face];
            while (leaf_like(c1 + 1)) ++c1, ++counts[1 + k_face];
            c = std::max(c, c1 + 1);
        }
        const double run = image.s_of_col(c1 + 1) - image.s_of_col(c0);
        if (run < options.min_door_width_m - options.door_run_slack_m ||
            run > options.max_door_width_m + options.door_run_slack_m)
            continue;
        const int n_run = c1 - c0 + 1;
        std::optional<Found> door;
        if (counts[0] >= 0.5 * n_run) {
            door = open_door(image, options, dc, c0, c1);
        } else if (counts[1 + k_face] >= 0.5 * n_run) {
            door = closed_door(image, options, dc, k_face, c0, c1);
        }
        if (!door) continue;
        out.push_back(*door);
        for (int k = c0; k <= c1; ++k) used[k] = true;
    }
    return out;
}

}  // namespace floorscan::rooms::openings_detail
