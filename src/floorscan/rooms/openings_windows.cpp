// Windows in a wall's image: per column the longest gap above the sill with wall (or something
// hiding it) below and wall above, columns with the same gap joined (docs/plan-algorithm.md
// step 7).
#include <cmath>

#include "floorscan/rooms/openings_image.h"

namespace floorscan::rooms::openings_detail {

namespace {

// The 3 x 3 sum of `count` around each cell, from the summed counts over [0, c) x [0, r).
std::vector<std::uint32_t> box_sums(const WallGrid& g, const std::vector<std::uint32_t>& count) {
    const int cols = g.cols, rows = g.rows;
    std::vector<std::uint32_t> sat(static_cast<std::size_t>(cols + 1) * (rows + 1), 0);
    auto sat_at = [&](int c, int r) { return static_cast<std::size_t>(c) * (rows + 1) + r; };
    for (int c = 0; c < cols; ++c) {
        for (int r = 0; r < rows; ++r) {
            sat[sat_at(c + 1, r + 1)] = count[g.at(c, r)] + sat[sat_at(c, r + 1)] +
                                        sat[sat_at(c + 1, r)] - sat[sat_at(c, r)];
        }
    }
    std::vector<std::uint32_t> sum(g.cells(), 0);
    for (int c = 0; c < cols; ++c) {
        const int ca = std::max(0, c - 1), cb = std::min(cols, c + 2);
        for (int r = 0; r < rows; ++r) {
            const int ra = std::max(0, r - 1), rb = std::min(rows, r + 2);
            sum[g.at(c, r)] = sat[sat_at(cb, rb)] - sat[sat_at(ca, rb)] - sat[sat_at(cb, ra)] +
                              sat[sat_at(ca, ra)];
        }
    }
    return sum;
}

// Cells that are wall for windows (either face's, or hidden) and cells of a face.
struct WindowCells {
    std::vector<std::uint8_t> wall, face;
};

// Stray points in a window's gap (mixed pixels, outliers, returns from outside) would cut the gap
// of their column short. Where the wall has several points a cell, the more strays the denser the
// scan, and a cell's own count hardly tells them from the wall (one point is a quarter of the
// median already at four a cell); so there a blocked cell is wall for windows only when its 3 x 3
// neighbourhood holds min_fill of the neighbourhood's expected count, which grows with the
// density as the strays do. Where a cell holds one point typically, the median no longer
// measures the density (a sparsely seen wall has empty cells between its points) and strays are
// rare: there the cell's own count decides.
WindowCells window_cells(const WallImage& image, const OpeningOptions& options) {
    WindowCells wc;
    wc.wall.assign(image.cells(), 0);
    wc.face.assign(image.cells(), 0);
    for (const auto& f : image.face) {
        if (!f.present) continue;
        const std::vector<std::uint32_t> near_sum = box_sums(image, f.n_near);
        const std::vector<std::uint32_t> front_sum = box_sums(image, f.n_front);
        for (int c = 0; c < image.cols; ++c) {
            const bool dense = f.ref[c] >= options.dense_cell_points;
            const double threshold = options.min_fill * 9 * f.ref[c];
            for (int r = 0; r < image.rows; ++r) {
                const std::size_t i = image.at(c, r);
                const bool near = f.obs[i] && (!dense || near_sum[i] >= threshold);
                const bool front = f.hid[i] && (!dense || front_sum[i] >= threshold);
                wc.face[i] |= near;
                wc.wall[i] |= near || front;
            }
        }
    }
    return wc;
}

// Per column not used by a door the longest run of open rows starting above the sill with wall
// below and face above, as rows [lo, hi]; -1 where there is none.
void window_columns(const WallImage& image, const OpeningOptions& options, const WindowCells& wc,
                    const std::vector<bool>& used, std::vector<int>& lo, std::vector<int>& hi) {
    const int rows = image.rows;
    const int sill_row = image.row_of(options.min_sill_m);
    lo.assign(image.cols, -1);
    hi.assign(image.cols, -1);
    auto blocked = [&](int c, int r) { return wc.wall[image.at(c, r)] != 0; };
    for (int c = 0; c < image.cols; ++c) {
        if (used[c]) continue;
        int best = 0;
        for (int r = sill_row; r < rows - 2;) {
            if (blocked(c, r)) {
                ++r;
                continue;
            }
            int r1 = r;
            while (r1 + 1 < rows && !blocked(c, r1 + 1)) ++r1;
            bool below = false, above = false;
            for (int k = 0; k < r; ++k) below = below || blocked(c, k);
            for (int k = r1 + 1; k < rows; ++k) above = above || wc.face[image.at(c, k)];
            if (below && above && (r1 - r + 1) * image.cell >= options.min_window_height_m &&
                r1 - r + 1 > best) {
                best = r1 - r + 1;
                lo[c] = r;
                hi[c] = r1;
            }
            r = r1 + 1;
        }
    }
}

}  // namespace

std::vector<Found> find_windows(const WallImage& image, const OpeningOptions& options,
                                const std::vector<bool>& used) {
    std::vector<int> lo, hi;
    window_columns(image, options, window_cells(image, options), used, lo, hi);
    const int cols = image.cols;
    const double cell = image.cell;
    std::vector<Found> out;
    for (int c = 1; c < cols - 1;) {
        if (lo[c] < 0) {
            ++c;
            continue;
        }
        const int c0 = c;
        auto same_gap = [&](int k) {
            return lo[k] >= 0 && std::abs(lo[k] - lo[c0]) * cell <= options.window_step_m &&
                   std::abs(hi[k] - hi[c0]) * cell <= options.window_step_m;
        };
        // One odd column (a clump of strays, a thin mullion) does not split a window.
        int c1 = c;
        while (c1 + 1 < cols - 1) {
            if (same_gap(c1 + 1)) {
                ++c1;
            } else if (c1 + 2 < cols - 1 && same_gap(c1 + 2)) {
                c1 += 2;
            } else {
                break;
            }
        }
        c = c1 + 1;
        if ((c1 - c0 + 1) * cell < options.min_window_width_m - options.window_run_slack_m)
            continue;
        std::vector<double> bottoms, tops;
        for (int k = c0; k <= c1; ++k) {
            if (!same_gap(k)) continue;
            bottoms.push_back(lo[k] * cell);
            tops.push_back((hi[k] + 1) * cell);
        }
        Found w;
        w.type = model::OpeningType::kWindow;
        const double bottom = median(bottoms), top = median(tops);
        gap_edges(image, options, image.s_of_col(c0), image.s_of_col(c1 + 1),
                  bottom + options.edge_inset_m, top - options.edge_inset_m, w.left, w.right);
        if (w.right - w.left < options.min_window_width_m) continue;
        w.bottom = bottom;
        w.top = top;
        gap_heights(image, options, w.left, w.right, bottom - options.edge_search_m,
                    std::min(image.height, top + options.edge_search_m), 0.5 * (bottom + top),
                    w.bottom, w.top);
        out.push_back(w);
    }
    return out;
}

}  // namespace floorscan::rooms::openings_detail
