// The occupancy image of a wall, its observed and hidden cells, and the face levels its offsets
// are measured from (docs/plan-algorithm.md step 7).
#include "floorscan/rooms/openings_image.h"

#include <cmath>

namespace floorscan::rooms::openings_detail {

namespace {

// Columns sharing one local median count: the median over the window hardly changes from one
// column to the next, and it is the step's costliest part.
constexpr int kReferenceStride = 4;
// Points a column needs for its median offset in the face fit, and in the band of the levels.
constexpr std::size_t kMinFitPoints = 8, kMinLevelPoints = 3;
// The trimmed fit of the face line: rounds, residual limit (a multiple of the MAD's sigma, never
// below a few millimetres of noise), and the columns it needs.
constexpr int kFitRounds = 4;
constexpr double kMadSigma = 1.4826, kTrimSigmas = 3, kMinTrim = 0.004;
constexpr double kMinFitColumns = 5;

// The wall's extent along face a: both faces and the faces joined to the wall (their points
// count to the nearer face).
void wall_extent(const walls::WallFaces& wf, const std::vector<walls::Face>& faces, double& s0,
                 double& s1) {
    const walls::Face& a = faces[wf.face_a];
    s0 = a.s_min;
    s1 = a.s_max;
    if (wf.face_b >= 0) {
        s0 = std::min(s0, -faces[wf.face_b].s_max);
        s1 = std::max(s1, -faces[wf.face_b].s_min);
    }
    for (int j : wf.joined) {
        const walls::Face& f = faces[j];
        const bool same_side = f.normal.dot(a.normal) > 0;
        s0 = std::min(s0, same_side ? f.s_min : -f.s_max);
        s1 = std::max(s1, same_side ? f.s_max : -f.s_min);
    }
}

}  // namespace

double median(std::vector<double> v) {
    if (v.empty()) return 0;
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
}

std::vector<double> FaceImage::offsets(double s_lo, double s_hi, double z_lo, double z_hi) const {
    std::vector<double> d;
    for_near(s_lo, s_hi, z_lo, z_hi, [&](const Near& p) { d.push_back(p.d); });
    return d;
}

bool occupancy_image(const walls::WallFaces& wf, const std::vector<walls::Face>& faces,
                     const PointCloud& levelled, double floor_z, double height,
                     const OpeningOptions& options, WallImage& image) {
    image.cell = options.cell_m;
    image.height = height;
    image.rows = static_cast<int>(height / image.cell);
    wall_extent(wf, faces, image.s0, image.s1);
    image.cols = static_cast<int>((image.s1 - image.s0) / image.cell) + 1;
    if (image.cols < 3) return false;
    const walls::Face& a = faces[wf.face_a];
    const walls::Face* b = wf.face_b >= 0 ? &faces[wf.face_b] : nullptr;
    image.a = &a;
    image.b = b;
    const Vec2d t = a.tangent();
    const double thickness = b ? a.offset + b->offset : 0.0;
    const double back = options.max_recess_m + options.behind_margin_m;
    image.face[0].present = true;
    image.face[1].present = b != nullptr;
    for (auto& f : image.face) {
        f.n_near.assign(image.cells(), 0);
        f.n_front.assign(image.cells(), 0);
        f.n_floor.assign(image.cols, 0);
    }
    for (std::size_t i = 0; i < levelled.size(); ++i) {
        const Vec3f& p = levelled.positions[i];
        double zr = p.z() - floor_z;
        const double floor_band = std::max(options.floor_band_m, options.floor_clearance_m);
        if (zr < -floor_band || zr >= height) continue;
        Vec2d xy(p.x(), p.y());
        double s = t.dot(xy);
        if (s < image.s0 || s > image.s1) continue;
        double da = a.normal.dot(xy) - a.offset;  // > 0 in front of a
        double db = -(da + thickness);            // > 0 in front of b
        // Each point belongs to the nearer face, so points inside a thin wall count once.
        int k = b && std::abs(db) < std::abs(da) ? 1 : 0;
        double d = k ? db : da;
        // Floor in front of a face, or (a face alone) seen through it: up to floor_front_m past
        // a wall as thick again.
        const bool in_front = d > options.face_distance_m && d <= options.floor_front_m;
        const bool through = !b && d < -back && d >= -2 * options.floor_front_m;
        if (zr < floor_band && (in_front || through)) ++image.face[k].n_floor[image.col_of(s)];
        if (zr < options.floor_clearance_m) continue;
        std::size_t idx = image.at(image.col_of(s), image.row_of(zr));
        FaceImage& f = image.face[k];
        if (d >= -back && d <= options.face_distance_m) {
            f.near.push_back(
                {static_cast<float>(s), static_cast<float>(zr), static_cast<float>(d)});
            ++f.n_near[idx];
        } else if (d > options.face_distance_m && d < options.occluder_depth_m) {
            ++f.n_front[idx];
        }
    }
    for (auto& f : image.face) {
        std::sort(f.near.begin(), f.near.end(),
                  [](const Near& p, const Near& q) { return p.s < q.s; });
    }
    return true;
}

// Observed and hidden cells relative to the local median count of the face's occupied cells
// (within fill_window_m along the wall), so a stray point is not wall at 10 M points and a
// sparsely seen wall is still wall at 0.4 M.
void observed_and_hidden(const WallGrid& g, FaceImage& f, const OpeningOptions& options) {
    f.obs.assign(g.cells(), 0);
    f.hid.assign(g.cells(), 0);
    if (!f.present) return;
    const int half_window = std::max(1, static_cast<int>(options.fill_window_m / g.cell));
    f.ref.assign(g.cols, 0);
    std::vector<double> nonzero;
    for (int c = 0; c < g.cols; c += kReferenceStride) {
        nonzero.clear();
        for (int k = std::max(0, c - half_window); k <= std::min(g.cols - 1, c + half_window);
             ++k) {
            for (int r = 0; r < g.rows; ++r) {
                if (f.n_near[g.at(k, r)]) nonzero.push_back(f.n_near[g.at(k, r)]);
            }
        }
        double ref = median(nonzero);
        for (int k = c; k < std::min(g.cols, c + kReferenceStride); ++k) f.ref[k] = ref;
    }
    for (int c = 0; c < g.cols; ++c) {
        double threshold = std::max(1.0, std::ceil(options.min_fill * f.ref[c] - 1e-9));
        for (int r = 0; r < g.rows; ++r) {
            f.obs[g.at(c, r)] = f.n_near[g.at(c, r)] >= threshold;
            f.hid[g.at(c, r)] = f.n_front[g.at(c, r)] >= threshold;
        }
    }
}

// The face line: a trimmed least-squares fit of the column medians of the offsets. It starts
// level at the median (the face was fitted by least squares already), so a recessed door cannot
// tilt it.
void fit_face_line(const WallGrid& g, FaceImage& f, const OpeningOptions& options) {
    std::vector<double> cs, ms;
    for (int c = 0; c < g.cols; ++c) {
        std::vector<double> d = f.offsets(g.s_of_col(c), g.s_of_col(c + 1), options.fit_margin_m,
                                          g.height - options.fit_margin_m);
        if (d.size() >= kMinFitPoints) {
            cs.push_back(g.s_of_col(c) + 0.5 * g.cell);
            ms.push_back(median(d));
        }
    }
    double c0 = median(ms), c1 = 0;
    const double s_mid = 0.5 * (g.s0 + g.s1);
    std::vector<bool> keep(cs.size(), true);
    for (int round = 0; round < kFitRounds && cs.size() >= kMinFitColumns; ++round) {
        std::vector<double> res;
        for (std::size_t k = 0; k < cs.size(); ++k)
            res.push_back(std::abs(ms[k] - c0 - c1 * (cs[k] - s_mid)));
        double limit = std::max(kMinTrim, kTrimSigmas * kMadSigma * median(res));
        for (std::size_t k = 0; k < cs.size(); ++k) keep[k] = res[k] <= limit;
        double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
        for (std::size_t k = 0; k < cs.size(); ++k) {
            if (!keep[k]) continue;
            double x = cs[k] - s_mid;
            n += 1;
            sx += x;
            sy += ms[k];
            sxx += x * x;
            sxy += x * ms[k];
        }
        if (n < kMinFitColumns) break;
        double den = n * sxx - sx * sx;
        c1 = den > 1e-12 ? (n * sxy - sx * sy) / den : 0.0;
        c0 = (sy - c1 * sx) / n;
    }
    for (auto& p : f.near) p.d -= static_cast<float>(c0 + c1 * (p.s - s_mid));
}

// The face is straight only piecewise: SLAM drift moves what each room saw of it by a centimetre
// or two, as much as a closed door's recess, so that a leaf next to a junction read flush and a
// whole room's part of the face read recessed. The local level comes from the band above any
// door's head, per column the median offset there, then the median over level_smoothing_m either
// side (which keeps the steps at the junctions sharp); columns without that band keep the fitted
// line.
void level_to_local_face(const WallGrid& g, FaceImage& f, const OpeningOptions& options) {
    const double band_lo = options.min_door_height_m + options.level_band_above_door_m;
    const double band_hi = g.height - options.fit_margin_m;
    if (band_hi - band_lo < options.min_level_band_m) return;
    std::vector<double> level(g.cols, std::nan(""));
    for (int c = 0; c < g.cols; ++c) {
        std::vector<double> d = f.offsets(g.s_of_col(c), g.s_of_col(c + 1), band_lo, band_hi);
        if (d.size() >= kMinLevelPoints) level[c] = median(d);
    }
    const int reach =
        std::max(1, static_cast<int>(std::lround(options.level_smoothing_m / g.cell)));
    std::vector<double> local(g.cols, 0.0);
    std::vector<double> d;
    for (int c = 0; c < g.cols; ++c) {
        d.clear();
        for (int k = std::max(0, c - reach); k <= std::min(g.cols - 1, c + reach); ++k) {
            if (std::isfinite(level[k])) d.push_back(level[k]);
        }
        if (d.size() >= static_cast<std::size_t>(reach)) local[c] = median(d);
    }
    for (auto& p : f.near) {
        // Linear between column centres, so that no step appears at a column border.
        const double x = (p.s - g.s0) / g.cell - 0.5;
        const int k = std::clamp(static_cast<int>(std::floor(x)), 0, g.cols - 1);
        const int k1 = std::min(g.cols - 1, k + 1);
        const double w = std::clamp(x - k, 0.0, 1.0);
        p.d -= static_cast<float>((1 - w) * local[k] + w * local[k1]);
    }
}

void mark_deep_cells(const WallGrid& g, FaceImage& f, const OpeningOptions& options) {
    f.deep.assign(g.cells(), 0);
    if (!f.present) return;
    std::vector<std::uint32_t> deep_points(g.cells(), 0);
    for (const Near& p : f.near) {
        if (p.d < -options.max_recess_m) ++deep_points[g.at(g.col_of(p.s), g.row_of(p.z))];
    }
    for (std::size_t i = 0; i < g.cells(); ++i) f.deep[i] = 2 * deep_points[i] > f.n_near[i];
}

bool densely_observed(const WallImage& image, const OpeningOptions& options) {
    std::vector<double> column_fill;
    for (int c = 0; c < image.cols; ++c) {
        int n = 0;
        for (int r = 0; r < image.rows; ++r) n += image.obs_any(c, r);
        column_fill.push_back(static_cast<double>(n) / image.rows);
    }
    return median(column_fill) >= options.min_face_fill;
}

}  // namespace floorscan::rooms::openings_detail
