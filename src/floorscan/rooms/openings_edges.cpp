// Edges of openings: where the dense run of a face's points ends at a gap (with the reveal behind
// it), and the least-squares steps between a face and a recessed leaf (docs/plan-algorithm.md
// step 7).
#include <cmath>

#include "floorscan/rooms/openings_image.h"

namespace floorscan::rooms::openings_detail {

namespace {

// Rows over which a gap's edge must be found on one side for it to count.
constexpr std::size_t kMinEdgeRows = 5;
// A reveal: points behind the face within kRevealAtEnd of the edge, against those in the strip
// of face kRevealStripNear..kRevealStripFar before it; at least half a point per row and
// kRevealRatio times the strip's density.
constexpr double kRevealAtEnd = 0.01, kRevealStripNear = 0.02, kRevealStripFar = 0.06;
constexpr double kRevealStripWidth = 0.04;  // kRevealStripFar - kRevealStripNear
constexpr double kRevealRatio = 3;
// Without a reveal the last sample lies on average one mean spacing short of the edge, never
// counted as more than this.
constexpr double kMaxSpacingShift = 0.02;
// The dense end of a surface: half the expected points within this many mean spacings (and at
// least this far, and at least two points).
constexpr double kDenseSpacings = 3, kMinDenseWindow = 0.02;

// The highest of `positions` (points of a surface that ends at a gap above them, `lambda` points
// per metre) with at least half the expected points within the spacing-scaled window below it: the
// end of the surface, not an isolated stray point beyond it. NaN when there is none.
double dense_edge(std::vector<double>& positions, double lambda) {
    std::sort(positions.begin(), positions.end());
    const double window = std::max(kMinDenseWindow, kDenseSpacings / lambda);
    const double need = std::max(2.0, 0.5 * lambda * window);
    for (std::size_t i = positions.size(); i-- > 0;) {
        auto first = std::lower_bound(positions.begin(), positions.end(), positions[i] - window);
        if (static_cast<double>(positions.begin() + i - first + 1) >= need) return positions[i];
    }
    return std::nan("");
}

struct Gap {
    double lo = 0, hi = 0;
    bool lo_ok = false, hi_ok = false;
};

struct EdgePoint {
    double u, v;
    bool behind;  // deeper than noise behind the face: a reveal's point
};

// One side of a gap: per row the dense edge, the median over rows, then whether a reveal marks
// it. `sign` is +1 for the low side (u < u_mid), -1 for the high side, whose rows hold -u.
bool gap_side(const std::vector<EdgePoint>& points, std::vector<std::vector<double>>& per_row,
              double u_mid, double v_lo, double v_hi, double lambda, double sign, double& edge) {
    std::vector<double> ends;
    for (auto& v : per_row) {
        double e = dense_edge(v, lambda);
        if (std::isfinite(e)) ends.push_back(e);
    }
    if (ends.size() < kMinEdgeRows) return false;
    const double end = median(ends);
    // Points behind the face right at the end, against the same count in a strip of the face
    // before it (noise puts some everywhere).
    double at_end = 0, before = 0;
    for (const auto& p : points) {
        if (!p.behind || p.v < v_lo || p.v >= v_hi || (p.u < u_mid) != (sign > 0)) continue;
        double u = sign * p.u;
        if (std::abs(u - end) <= kRevealAtEnd) {
            ++at_end;
        } else if (u < end - kRevealStripNear && u >= end - kRevealStripFar) {
            ++before;
        }
    }
    const bool reveal = at_end >= 0.5 * ends.size() &&
                        at_end / (2 * kRevealAtEnd) > kRevealRatio * before / kRevealStripWidth;
    edge = reveal ? end : end + std::min(kMaxSpacingShift, 1 / lambda);
    edge *= sign;
    return true;
}

// The two edges of a gap around u_mid in points (u, v, behind the face): rows of height `row`
// over [v_lo, v_hi), per row the dense edge on each side, the median over rows. Where the wall
// has depth, its reveal (jamb, sill, lintel underside) is a band of points behind the face plane
// right at the edge, which marks it; without a reveal the last sample of the face lies on average
// one mean spacing (1 / lambda) short of the true edge, and the edge is moved by that.
Gap measure_gap(const std::vector<EdgePoint>& points, double u_mid, double v_lo, double v_hi,
                double row, double lambda) {
    Gap gap;
    const int rows = std::max(1, static_cast<int>(std::ceil((v_hi - v_lo) / row - 1e-9)));
    std::vector<std::vector<double>> low(rows), high(rows);
    for (const auto& p : points) {
        if (p.v < v_lo || p.v >= v_hi) continue;
        int r = std::min(rows - 1, static_cast<int>((p.v - v_lo) / row));
        (p.u < u_mid ? low[r] : high[r]).push_back(p.u < u_mid ? p.u : -p.u);
    }
    gap.lo_ok = gap_side(points, low, u_mid, v_lo, v_hi, lambda, 1, gap.lo);
    gap.hi_ok = gap_side(points, high, u_mid, v_lo, v_hi, lambda, -1, gap.hi);
    return gap;
}

// The gap of each present face measured on its own, across (`across`: u = s, v = z) or along
// the height (u = z, v = s); `u_lo`..`u_hi` and `v_lo`..`v_hi` bound the points taken.
template <typename F>
void each_face_gap(const WallImage& image, const OpeningOptions& options, bool across, double s_mid,
                   double u_mid, double s_lo, double s_hi, double z_lo, double z_hi, double v_lo,
                   double v_hi, F&& fn) {
    for (const auto& f : image.face) {
        if (!f.present) continue;
        std::vector<EdgePoint> pts;
        f.for_near(s_lo, s_hi, z_lo, z_hi, [&](const Near& p) {
            // Deeper than a leaf can lie: seen through the opening, not its edge.
            if (p.d < -options.max_recess_m) return;
            const bool behind = p.d < -options.reveal_depth_m;
            pts.push_back(across ? EdgePoint{p.s, p.z, behind} : EdgePoint{p.z, p.s, behind});
        });
        double lambda = f.ref[image.col_of(s_mid)] / image.cell;
        if (lambda <= 0) continue;
        fn(measure_gap(pts, u_mid, v_lo, v_hi, image.cell, lambda));
    }
}

}  // namespace

// Each face on its own; the widest pair counts (a leaf standing in a doorway narrows one face
// only).
void gap_edges(const WallImage& image, const OpeningOptions& options, double left, double right,
               double z_lo, double z_hi, double& out_l, double& out_r) {
    bool any_l = false, any_r = false;
    double l_best = left, r_best = right;
    const double mid = 0.5 * (left + right);
    each_face_gap(image, options, true, mid, mid, left - options.edge_search_m,
                  right + options.edge_search_m, z_lo, z_hi, z_lo, z_hi, [&](const Gap& g) {
                      if (g.lo_ok) l_best = any_l ? std::min(l_best, g.lo) : g.lo;
                      if (g.hi_ok) r_best = any_r ? std::max(r_best, g.hi) : g.hi;
                      any_l = any_l || g.lo_ok;
                      any_r = any_r || g.hi_ok;
                  });
    out_l = l_best;
    out_r = r_best;
}

void gap_heights(const WallImage& image, const OpeningOptions& options, double left, double right,
                 double z_lo, double z_hi, double z_mid, double& sill, double& head) {
    bool any_s = false, any_h = false;
    const double s_lo = left + options.edge_inset_m, s_hi = right - options.edge_inset_m;
    each_face_gap(image, options, false, 0.5 * (left + right), z_mid, s_lo, s_hi, z_lo, z_hi, s_lo,
                  s_hi, [&](const Gap& g) {
                      if (g.lo_ok) sill = any_s ? std::min(sill, g.lo) : g.lo;
                      if (g.hi_ok) head = any_h ? std::max(head, g.hi) : g.hi;
                      any_s = any_s || g.lo_ok;
                      any_h = any_h || g.hi_ok;
                  });
}

// Points on the `flush` side score d - level/2 > 0 when they look like the face; the split
// maximising the summed score of the points on the flush side is the edge (midway between the two
// points around it).
double step_edge(std::vector<std::pair<double, double>> pos_d, double level, bool flush_low) {
    std::sort(pos_d.begin(), pos_d.end());
    if (!flush_low) std::reverse(pos_d.begin(), pos_d.end());
    double sum = 0, best = 0;
    std::size_t best_k = 0;
    const double clip = std::abs(level);
    for (std::size_t k = 0; k < pos_d.size(); ++k) {
        sum += std::clamp(pos_d[k].second - level / 2, -clip, clip);
        if (sum > best) {
            best = sum;
            best_k = k + 1;
        }
    }
    if (best_k == 0) return pos_d.front().first;
    if (best_k >= pos_d.size()) return pos_d.back().first;
    return 0.5 * (pos_d[best_k - 1].first + pos_d[best_k].first);
}

}  // namespace floorscan::rooms::openings_detail
