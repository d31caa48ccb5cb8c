#include "floorscan/rooms/openings.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "floorscan/core/error.h"

namespace floorscan::rooms {

void OpeningOptions::validate() const {
    auto bad = [](const char* what) { throw UsageError("openings", "", "", what); };
    if (!(cell > 0.005 && cell <= 0.2)) bad("cell must be in (0.005, 0.2] m");
    if (!(face_distance > 0)) bad("face_distance must be > 0");
    if (!(min_door_width > 0 && max_door_width > min_door_width))
        bad("need 0 < min_door_width < max_door_width");
    if (!(min_door_height > 0 && max_door_height > min_door_height)) {
        bad("need 0 < min_door_height < max_door_height");
    }
    if (!(min_window_width > 0 && min_sill > 0 && occluder_depth > 0)) {
        bad("window width, sill and occluder depth must be > 0");
    }
    if (!(recess > 0 && max_recess > recess)) bad("need 0 < recess < max_recess");
    if (!(min_fill > 0 && min_fill <= 1)) bad("min_fill must be in (0, 1]");
}

namespace {

// A point near one face: position along the wall, height above the floor, offset from the face
// (> 0 in front of it), the offset later measured from the fitted face line.
struct Near {
    float s, z, d;
};

struct FaceData {
    bool present = false;
    std::vector<Near> near;  // sorted by s
    std::vector<std::uint32_t> n_near, n_front;
    std::vector<std::uint8_t> obs, hid;
    std::vector<double> ref;  // per column, the local median count of the occupied cells
};

double median(std::vector<double> v) {
    if (v.empty()) return 0;
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
}

// The near points of `f` with s in [s_lo, s_hi) and z in [z_lo, z_hi).
template <typename F>
void for_near(const FaceData& f, double s_lo, double s_hi, double z_lo, double z_hi, F&& fn) {
    auto it = std::lower_bound(f.near.begin(), f.near.end(), s_lo,
                               [](const Near& p, double s) { return p.s < s; });
    for (; it != f.near.end() && it->s < s_hi; ++it) {
        if (it->z >= z_lo && it->z < z_hi) fn(*it);
    }
}

// Least-squares step between two offset levels along a sorted coordinate: points on the `flush`
// side score d - level/2 > 0 when they look like the face, the split maximising the summed score
// of the points on the flush side is the edge (midway between the two points around it).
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

// The highest of `positions` (points of a surface that ends at a gap above them, `lambda` points
// per metre) with at least half the expected points within the spacing-scaled window below it: the
// end of the surface, not an isolated stray point beyond it. NaN when there is none.
double dense_edge(std::vector<double>& positions, double lambda) {
    std::sort(positions.begin(), positions.end());
    const double window = std::max(0.02, 3 / lambda);
    const double need = std::max(2.0, 0.5 * lambda * window);
    for (std::size_t i = positions.size(); i-- > 0;) {
        auto first = std::lower_bound(positions.begin(), positions.end(), positions[i] - window);
        if (static_cast<double>(positions.begin() + i - first + 1) >= need) return positions[i];
    }
    return std::nan("");
}

// The two edges of a gap around u_mid in points (u, v, behind the face): rows of height `row`
// over [v_lo, v_hi), per row the dense edge on each side, the median over rows. Where the wall
// has depth, its reveal (jamb, sill, lintel underside) is a band of points behind the face plane
// right at the edge, which marks it; without a reveal the last sample of the face lies on average
// one mean spacing (1 / lambda) short of the true edge, and the edge is moved by that.
struct Gap {
    double lo = 0, hi = 0;
    bool lo_ok = false, hi_ok = false;
};

struct EdgePoint {
    double u, v;
    bool behind;  // deeper than noise behind the face: a reveal's point
};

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
    auto side = [&](std::vector<std::vector<double>>& per_row, double sign, double& edge) {
        std::vector<double> ends;
        for (auto& v : per_row) {
            double e = dense_edge(v, lambda);
            if (std::isfinite(e)) ends.push_back(e);
        }
        if (ends.size() < 5) return false;
        const double end = median(ends);
        // Points behind the face within 1 cm of the end, against the same count in a 4 cm strip
        // of the face before it (noise puts some everywhere).
        double at_end = 0, before = 0;
        for (const auto& p : points) {
            if (!p.behind || p.v < v_lo || p.v >= v_hi || (p.u < u_mid) != (sign > 0)) continue;
            double u = sign * p.u;
            if (std::abs(u - end) <= 0.01) {
                ++at_end;
            } else if (u < end - 0.02 && u >= end - 0.06) {
                ++before;
            }
        }
        const bool reveal = at_end >= 0.5 * ends.size() && at_end / 0.02 > 3 * before / 0.04;
        edge = reveal ? end : end + std::min(0.02, 1 / lambda);
        edge *= sign;
        return true;
    };
    gap.lo_ok = side(low, 1, gap.lo);
    gap.hi_ok = side(high, -1, gap.hi);
    return gap;
}

}  // namespace

std::vector<model::Opening> find_openings(const std::vector<walls::WallFaces>& walls,
                                          const std::vector<walls::Face>& faces,
                                          const PointCloud& levelled, double floor_z,
                                          double ceiling_z, const OpeningOptions& options) {
    options.validate();
    std::vector<model::Opening> out;
    const double cell = options.cell;
    const double height = ceiling_z - floor_z;
    const int rows = static_cast<int>(height / cell);
    if (rows < 10) return out;
    auto row_of = [&](double z) { return std::clamp(static_cast<int>(z / cell), 0, rows - 1); };
    // Walls are independent: each on its own thread, their openings joined in wall order. Per
    // opening also whether its wall has both faces, and its wall's length.
    std::vector<std::vector<model::Opening>> found(walls.size());
    std::vector<std::vector<std::pair<bool, double>>> found_support(walls.size());
    const long wall_count = static_cast<long>(walls.size());
#pragma omp parallel for schedule(dynamic, 1)
    for (long wl = 0; wl < wall_count; ++wl) {
        const auto wi = static_cast<std::size_t>(wl);
        const walls::WallFaces& wf = walls[wi];
        const walls::Face& a = faces[wf.face_a];
        const walls::Face* b = wf.face_b >= 0 ? &faces[wf.face_b] : nullptr;
        double s0 = a.s_min, s1 = a.s_max;
        if (b) {
            s0 = std::min(s0, -b->s_max);
            s1 = std::max(s1, -b->s_min);
        }
        // Faces joined to the wall may reach past both (their points count to the nearer face).
        for (int j : wf.joined) {
            const walls::Face& f = faces[j];
            const bool same_side = f.normal.dot(a.normal) > 0;
            s0 = std::min(s0, same_side ? f.s_min : -f.s_max);
            s1 = std::max(s1, same_side ? f.s_max : -f.s_min);
        }
        const int cols = static_cast<int>((s1 - s0) / cell) + 1;
        if (cols < 3) continue;
        const std::size_t cells = static_cast<std::size_t>(cols) * rows;
        auto at = [&](int c, int r) { return static_cast<std::size_t>(c) * rows + r; };
        auto col_of = [&](double s) {
            return std::clamp(static_cast<int>((s - s0) / cell), 0, cols - 1);
        };
        auto s_of_col = [&](int c) { return s0 + c * cell; };
        const Vec2d t = a.tangent();
        const double thickness = b ? a.offset + b->offset : 0.0;
        const double back = options.max_recess + 0.02;

        FaceData face[2];
        face[0].present = true;
        face[1].present = b != nullptr;
        for (auto& f : face) {
            f.n_near.assign(cells, 0);
            f.n_front.assign(cells, 0);
        }
        for (std::size_t i = 0; i < levelled.size(); ++i) {
            const Vec3f& p = levelled.positions[i];
            double zr = p.z() - floor_z;
            if (zr < 0.02 || zr >= height) continue;
            Vec2d xy(p.x(), p.y());
            double s = t.dot(xy);
            if (s < s0 || s > s1) continue;
            double da = a.normal.dot(xy) - a.offset;  // > 0 in front of a
            double db = -(da + thickness);            // > 0 in front of b
            // Each point belongs to the nearer face, so points inside a thin wall count once.
            int k = b && std::abs(db) < std::abs(da) ? 1 : 0;
            double d = k ? db : da;
            std::size_t idx = at(col_of(s), row_of(zr));
            if (d >= -back && d <= options.face_distance) {
                face[k].near.push_back(
                    {static_cast<float>(s), static_cast<float>(zr), static_cast<float>(d)});
                ++face[k].n_near[idx];
            } else if (d > options.face_distance && d < options.occluder_depth) {
                ++face[k].n_front[idx];
            }
        }

        // Observed and hidden cells relative to the local median count of the face's occupied
        // cells (within 0.75 m along the wall), so a stray point is not wall at 10 M points and a
        // sparsely seen wall is still wall at 0.4 M.
        const int half_window = std::max(1, static_cast<int>(0.75 / cell));
        for (auto& f : face) {
            f.obs.assign(cells, 0);
            f.hid.assign(cells, 0);
            if (!f.present) continue;
            std::sort(f.near.begin(), f.near.end(),
                      [](const Near& p, const Near& q) { return p.s < q.s; });
            std::vector<double>& column_count = f.ref;
            column_count.assign(cols, 0);
            std::vector<double> nonzero;
            for (int c = 0; c < cols; c += 4) {
                nonzero.clear();
                for (int k = std::max(0, c - half_window); k <= std::min(cols - 1, c + half_window);
                     ++k) {
                    for (int r = 0; r < rows; ++r) {
                        if (f.n_near[at(k, r)]) nonzero.push_back(f.n_near[at(k, r)]);
                    }
                }
                double ref = median(nonzero);
                for (int k = c; k < std::min(cols, c + 4); ++k) column_count[k] = ref;
            }
            for (int c = 0; c < cols; ++c) {
                double threshold =
                    std::max(1.0, std::ceil(options.min_fill * column_count[c] - 1e-9));
                for (int r = 0; r < rows; ++r) {
                    f.obs[at(c, r)] = f.n_near[at(c, r)] >= threshold;
                    f.hid[at(c, r)] = f.n_front[at(c, r)] >= threshold;
                }
            }
            // The face line: a trimmed least-squares fit of the column medians of the offsets.
            std::vector<double> cs, ms;
            for (int c = 0; c < cols; ++c) {
                std::vector<double> d;
                for_near(f, s_of_col(c), s_of_col(c + 1), 0.1, height - 0.1,
                         [&](const Near& p) { d.push_back(p.d); });
                if (d.size() >= 8) {
                    cs.push_back(s_of_col(c) + 0.5 * cell);
                    ms.push_back(median(d));
                }
            }
            // It starts level at the median (the face was fitted by least squares already), so a
            // recessed door cannot tilt it.
            double c0 = median(ms), c1 = 0;
            const double s_mid = 0.5 * (s0 + s1);
            std::vector<bool> keep(cs.size(), true);
            for (int iteration = 0; iteration < 4 && cs.size() >= 5; ++iteration) {
                std::vector<double> res;
                for (std::size_t k = 0; k < cs.size(); ++k)
                    res.push_back(std::abs(ms[k] - c0 - c1 * (cs[k] - s_mid)));
                double limit = std::max(0.004, 3 * 1.4826 * median(res));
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
                if (n < 5) break;
                double den = n * sxx - sx * sx;
                c1 = den > 1e-12 ? (n * sxy - sx * sy) / den : 0.0;
                c0 = (sy - c1 * sx) / n;
            }
            for (auto& p : f.near) p.d -= static_cast<float>(c0 + c1 * (p.s - s_mid));
            // The face is straight only piecewise: SLAM drift moves what each room saw of it by a
            // centimetre or two, as much as a closed door's recess, so that a leaf next to a
            // junction read flush and a whole room's part of the face read recessed. The local
            // level comes from the band above any door's head, per column the median offset
            // there, then the median over 0.3 m either side (which keeps the steps at the
            // junctions sharp); columns without that band keep the fitted line.
            const double band_lo = options.min_door_height + 0.3, band_hi = height - 0.1;
            if (band_hi - band_lo >= 0.15) {
                std::vector<double> level(cols, std::nan(""));
                std::vector<double> d;
                for (int c = 0; c < cols; ++c) {
                    d.clear();
                    for_near(f, s_of_col(c), s_of_col(c + 1), band_lo, band_hi,
                             [&](const Near& p) { d.push_back(p.d); });
                    if (d.size() >= 3) level[c] = median(d);
                }
                const int reach = std::max(1, static_cast<int>(std::lround(0.3 / cell)));
                std::vector<double> local(cols, 0.0);
                for (int c = 0; c < cols; ++c) {
                    d.clear();
                    for (int k = std::max(0, c - reach); k <= std::min(cols - 1, c + reach); ++k) {
                        if (std::isfinite(level[k])) d.push_back(level[k]);
                    }
                    if (d.size() >= static_cast<std::size_t>(reach)) local[c] = median(d);
                }
                for (auto& p : f.near) {
                    // Linear between column centres, so that no step appears at a column border.
                    const double x = (p.s - s0) / cell - 0.5;
                    const int k = std::clamp(static_cast<int>(std::floor(x)), 0, cols - 1);
                    const int k1 = std::min(cols - 1, k + 1);
                    const double w = std::clamp(x - k, 0.0, 1.0);
                    p.d -= static_cast<float>((1 - w) * local[k] + w * local[k1]);
                }
            }
        }
        FaceData& fa = face[0];
        FaceData& fb = face[1];
        auto obs_any = [&](int c, int r) { return fa.obs[at(c, r)] || (b && fb.obs[at(c, r)]); };

        // The face must be densely observed for its empty cells to mean anything.
        std::vector<double> column_fill;
        for (int c = 0; c < cols; ++c) {
            int n = 0;
            for (int r = 0; r < rows; ++r) n += obs_any(c, r);
            column_fill.push_back(static_cast<double>(n) / rows);
        }
        if (median(column_fill) < 0.15) continue;

        const Vec2d wall_dir = (wf.wall.end - wf.wall.start).normalized();
        auto to_wall = [&](double s) {
            Vec2d p = a.at(s);
            return Vec2d(wf.wall.start + (p - wf.wall.start).dot(wall_dir) * wall_dir);
        };
        auto emit = [&](model::OpeningType type, double left, double right, double bottom,
                        double top) {
            model::Opening o;
            o.type = type;
            o.wall = wf.wall.id;
            o.width_m = right - left;
            o.center = to_wall(0.5 * (left + right));
            o.bottom_m = bottom;
            o.top_m = top;
            found[wi].push_back(o);
            found_support[wi].emplace_back(b != nullptr, wf.wall.length_m());
        };

        // The edges of a gap [left, right] (in s) over heights [z_lo, z_hi), each face on its
        // own; the widest pair counts (a leaf standing in a doorway narrows one face only).
        const double reveal_depth = 0.025;
        auto gap_edges = [&](double left, double right, double z_lo, double z_hi, double& out_l,
                             double& out_r) {
            bool any_l = false, any_r = false;
            double l_best = left, r_best = right;
            for (const auto& f : face) {
                if (!f.present) continue;
                std::vector<EdgePoint> pts;
                for_near(f, left - 0.35, right + 0.35, z_lo, z_hi, [&](const Near& p) {
                    pts.push_back({p.s, p.z, p.d < -reveal_depth});
                });
                double lambda = f.ref[col_of(0.5 * (left + right))] / cell;
                if (lambda <= 0) continue;
                Gap g = measure_gap(pts, 0.5 * (left + right), z_lo, z_hi, cell, lambda);
                if (g.lo_ok) l_best = any_l ? std::min(l_best, g.lo) : g.lo;
                if (g.hi_ok) r_best = any_r ? std::max(r_best, g.hi) : g.hi;
                any_l = any_l || g.lo_ok;
                any_r = any_r || g.hi_ok;
            }
            out_l = l_best;
            out_r = r_best;
        };
        // Sill and head of a gap over [left, right] (either may be missing: sill for a door).
        auto gap_heights = [&](double left, double right, double z_lo, double z_hi, double z_mid,
                               double& sill, double& head) {
            bool any_s = false, any_h = false;
            for (const auto& f : face) {
                if (!f.present) continue;
                std::vector<EdgePoint> pts;
                for_near(f, left + 0.05, right - 0.05, z_lo, z_hi, [&](const Near& p) {
                    pts.push_back({p.z, p.s, p.d < -reveal_depth});
                });
                double lambda = f.ref[col_of(0.5 * (left + right))] / cell;
                if (lambda <= 0) continue;
                Gap g = measure_gap(pts, z_mid, left + 0.05, right - 0.05, cell, lambda);
                if (g.lo_ok) sill = any_s ? std::min(sill, g.lo) : g.lo;
                if (g.hi_ok) head = any_h ? std::max(head, g.hi) : g.hi;
                any_s = any_s || g.lo_ok;
                any_h = any_h || g.hi_ok;
            }
        };

        // Doors: columns empty (and not hidden) from just above the floor to door height, or
        // recessed behind the face there.
        const int band_r0 = row_of(0.1), band_r1 = row_of(options.min_door_height - 0.05);
        const int tolerance = std::max(1, static_cast<int>(std::lround(0.075 / cell)));
        const double band_z0 = band_r0 * cell, band_z1 = band_r1 * cell;
        std::vector<char> kind(cols, 0);  // 'e' empty, 'a'/'b' recessed behind that face
        std::vector<double> col_median[2];
        std::vector<int> col_points[2];
        for (int k = 0; k < 2; ++k) {
            col_median[k].assign(cols, 0);
            col_points[k].assign(cols, 0);
            for (int c = 0; c < cols && face[k].present; ++c) {
                std::vector<double> d;
                for_near(face[k], s_of_col(c), s_of_col(c + 1), band_z0, band_z1,
                         [&](const Near& p) { d.push_back(p.d); });
                col_median[k][c] = median(d);
                col_points[k][c] = static_cast<int>(d.size());
            }
        }
        // How many band rows a column of each face typically has observed: scanners with sparse
        // scan lines (a laser scanner far away) leave rows out everywhere, the leaf included.
        double typical_seen[2] = {0, 0};
        for (int k = 0; k < 2; ++k) {
            std::vector<double> counts;
            for (int c = 0; c < cols && face[k].present; ++c) {
                int n = 0;
                for (int r = band_r0; r < band_r1; ++r) n += face[k].obs[at(c, r)];
                if (n > 0) counts.push_back(n);
            }
            typical_seen[k] = median(counts);
        }
        for (int c = 0; c < cols; ++c) {
            int blocked = 0, hidden = 0, seen[2] = {0, 0};
            for (int r = band_r0; r < band_r1; ++r) {
                // Through a door of a wall seen from both sides the other room shows up in front
                // of the far face, so only an empty gap in both faces counts there; a wall seen
                // from one side needs its gap not hidden by furniture.
                blocked += obs_any(c, r) || (!b && fa.hid[at(c, r)]);
                hidden += fa.hid[at(c, r)];
                seen[0] += fa.obs[at(c, r)];
                if (b) seen[1] += fb.obs[at(c, r)];
            }
            if (blocked <= tolerance) {
                kind[c] = 'e';
                continue;
            }
            for (int k = 0; k < 2; ++k) {
                if (!face[k].present || seen[k] < std::max(5.0, 0.35 * typical_seen[k])) continue;
                if (col_median[k][c] > -0.66 * options.recess) continue;
                if (!b && hidden > tolerance) continue;
                int other = 1 - k;
                bool other_flush = face[other].present &&
                                   seen[other] >= 0.5 * typical_seen[other] &&
                                   col_median[other][c] > -0.66 * options.recess;
                if (!other_flush) kind[c] = k ? 'b' : 'a';
            }
        }
        // A single odd column inside a run is noise.
        for (int c = 1; c + 1 < cols; ++c) {
            if (!kind[c] && kind[c - 1] && kind[c + 1]) kind[c] = kind[c - 1];
        }

        std::vector<bool> used(cols, false);
        for (int c = 1; c < cols - 1;) {
            if (!kind[c]) {
                ++c;
                continue;
            }
            int c1 = c;
            while (c1 + 1 < cols - 1 && kind[c1 + 1]) ++c1;
            int c0 = c;
            c = c1 + 1;
            int counts[3] = {0, 0, 0};
            for (int k = c0; k <= c1; ++k) ++counts[kind[k] == 'e' ? 0 : kind[k] == 'a' ? 1 : 2];
            if (counts[0] < counts[1] + counts[2]) {
                // A leaf's columns seen by few scan lines still lie at its depth: take them in.
                const int k_face = counts[1] >= counts[2] ? 0 : 1;
                auto leaf_like = [&](int k) {
                    return k > 0 && k < cols - 1 && col_points[k_face][k] >= 5 &&
                           col_median[k_face][k] <= -0.66 * options.recess;
                };
                while (leaf_like(c0 - 1)) --c0, ++counts[1 + k_face];
                while (leaf_like(c1 + 1)) ++c1, ++counts[1 + k_face];
                c = std::max(c, c1 + 1);
            }
            const double run_l = s_of_col(c0), run_r = s_of_col(c1 + 1);
            if (run_r - run_l < options.min_door_width - 0.1 ||
                run_r - run_l > options.max_door_width + 0.1)
                continue;
            const int n_run = c1 - c0 + 1;
            if (counts[0] >= 0.5 * n_run) {
                std::vector<double> tops;
                for (int k = c0; k <= c1; ++k) {
                    int r = row_of(options.min_door_height - 0.2);
                    while (r < rows && !obs_any(k, r)) ++r;
                    tops.push_back(r < rows ? r * cell : height);
                }
                double top = median(tops);
                double left = run_l, right = run_r;
                gap_edges(run_l, run_r, band_z0, band_z1, left, right);
                if (top < height - 0.1) {
                    double unused = 0;
                    gap_heights(left, right, top - 0.35, std::min(height, top + 0.35), top - 0.2,
                                unused, top);
                }
                double width = right - left;
                if (width < options.min_door_width || width > options.max_door_width) continue;
                bool lintel = top < height - 0.1;
                emit(lintel ? model::OpeningType::kDoor : model::OpeningType::kOpening, left, right,
                     0.0, top);
                for (int k = c0; k <= c1; ++k) used[k] = true;
                continue;
            }
            // A closed door: the leaf's face, recessed by a consistent depth.
            const int k_face = counts[1] >= counts[2] ? 0 : 1;
            if (counts[1 + k_face] < 0.5 * n_run) continue;
            const FaceData& f = face[k_face];
            std::vector<double> inner;
            for_near(f, run_l + 0.05, run_r - 0.05, band_z0, band_z1,
                     [&](const Near& p) { inner.push_back(p.d); });
            if (inner.size() < 20) continue;
            const double depth = median(inner);
            if (depth > -options.recess || depth < -options.max_recess) continue;
            int consistent = 0, inner_cols = 0;
            for (int k = col_of(run_l + 0.05); k <= col_of(run_r - 0.05); ++k) {
                // Columns without points (a leaf seen by few scan lines) neither confirm nor
                // refute.
                if (col_points[k_face][k] < 5) continue;
                ++inner_cols;
                if (std::abs(col_median[k_face][k] - depth) <=
                    std::max(0.008, 0.35 * std::abs(depth)))
                    ++consistent;
            }
            if (inner_cols < 5 || consistent < 0.7 * inner_cols) continue;
            std::vector<std::pair<double, double>> pd;
            for_near(f, run_l - 0.4, std::min(run_l + 0.3, 0.5 * (run_l + run_r)), band_z0, band_z1,
                     [&](const Near& p) {
                         pd.push_back({p.s, p.d});
                     });
            if (pd.size() < 20) continue;
            const double left = step_edge(pd, depth, true);
            pd.clear();
            for_near(f, std::max(run_r - 0.3, 0.5 * (run_l + run_r)), run_r + 0.4, band_z0, band_z1,
                     [&](const Near& p) {
                         pd.push_back({p.s, p.d});
                     });
            if (pd.size() < 20) continue;
            const double right = step_edge(pd, depth, false);
            const double width = right - left;
            if (width < options.min_door_width || width > options.max_door_width) continue;
            // Flush face beside the leaf on both sides (a recessed panel, not the end of a wall or
            // a setback of the face), and reaching down to the floor.
            auto flush_level = [&](double lo, double hi, double z_lo, double z_hi, bool& ok) {
                std::vector<double> d;
                for_near(f, lo, hi, z_lo, z_hi, [&](const Near& p) { d.push_back(p.d); });
                ok = d.size() >= 10;
                return median(d);
            };
            bool ok_l = false, ok_r = false, ok_low = false;
            double beside_l = flush_level(left - 0.15, left - 0.03, band_z0, band_z1, ok_l);
            double beside_r = flush_level(right + 0.03, right + 0.15, band_z0, band_z1, ok_r);
            double low = flush_level(left + 0.05, right - 0.05, 0.05, 0.4, ok_low);
            if (!ok_l || !ok_r || !ok_low) continue;
            if (beside_l < depth / 2 || beside_r < depth / 2 || low > depth / 2) continue;
            // The head: a step in height from the leaf to the lintel.
            pd.clear();
            for_near(f, left + 0.05, right - 0.05, options.min_door_height - 0.3, height,
                     [&](const Near& p) {
                         pd.push_back({p.z, p.d});
                     });
            if (pd.size() < 20) continue;
            const double top = step_edge(pd, depth, false);
            if (top < options.min_door_height || top > options.max_door_height ||
                top > height - 0.1)
                continue;
            bool ok_lintel = false;
            double lintel = flush_level(left + 0.05, right - 0.05, top + 0.03, height, ok_lintel);
            if (!ok_lintel || lintel < depth / 2) continue;
            emit(model::OpeningType::kDoor, left, right, 0.0, top);
            for (int k = c0; k <= c1; ++k) used[k] = true;
        }

        // Windows: per column the longest empty run starting above the sill with wall (or
        // something hiding it) below and wall above.
        const int sill_row = row_of(options.min_sill);
        std::vector<int> lo(cols, -1), hi(cols, -1);
        // Stray points in a window's gap (mixed pixels, outliers, returns from outside) would cut
        // the gap of their column short. Where the wall has several points a cell, the more
        // strays the denser the scan, and a cell's own count hardly tells them from the wall (one
        // point is a quarter of the median already at four a cell); so there a blocked cell is
        // wall for windows only when its 3 x 3 neighbourhood holds min_fill of the
        // neighbourhood's expected count, which grows with the density as the strays do. Where a
        // cell holds one point typically, the median no longer measures the density (a sparsely
        // seen wall has empty cells between its points) and strays are rare: there the cell's
        // own count decides.
        auto box_sums = [&](const std::vector<std::uint32_t>& count) {
            // Summed counts over [0, c) x [0, r), then the 3 x 3 sum around each cell.
            std::vector<std::uint32_t> sat(static_cast<std::size_t>(cols + 1) * (rows + 1), 0);
            auto sat_at = [&](int c, int r) {
                return static_cast<std::size_t>(c) * (rows + 1) + r;
            };
            for (int c = 0; c < cols; ++c) {
                for (int r = 0; r < rows; ++r) {
                    sat[sat_at(c + 1, r + 1)] = count[at(c, r)] + sat[sat_at(c, r + 1)] +
                                                sat[sat_at(c + 1, r)] - sat[sat_at(c, r)];
                }
            }
            std::vector<std::uint32_t> sum(cells, 0);
            for (int c = 0; c < cols; ++c) {
                const int ca = std::max(0, c - 1), cb = std::min(cols, c + 2);
                for (int r = 0; r < rows; ++r) {
                    const int ra = std::max(0, r - 1), rb = std::min(rows, r + 2);
                    sum[at(c, r)] = sat[sat_at(cb, rb)] - sat[sat_at(ca, rb)] -
                                    sat[sat_at(cb, ra)] + sat[sat_at(ca, ra)];
                }
            }
            return sum;
        };
        std::vector<std::uint8_t> wall_cell(cells, 0), face_cell(cells, 0);
        for (const auto& f : face) {
            if (!f.present) continue;
            const std::vector<std::uint32_t> near_sum = box_sums(f.n_near);
            const std::vector<std::uint32_t> front_sum = box_sums(f.n_front);
            for (int c = 0; c < cols; ++c) {
                const bool dense = f.ref[c] >= 2;
                const double threshold = options.min_fill * 9 * f.ref[c];
                for (int r = 0; r < rows; ++r) {
                    const std::size_t i = at(c, r);
                    const bool near = f.obs[i] && (!dense || near_sum[i] >= threshold);
                    const bool front = f.hid[i] && (!dense || front_sum[i] >= threshold);
                    face_cell[i] |= near;
                    wall_cell[i] |= near || front;
                }
            }
        }
        auto blocked_w = [&](int c, int r) { return wall_cell[at(c, r)] != 0; };
        for (int c = 0; c < cols; ++c) {
            if (used[c]) continue;
            int best = 0;
            for (int r = sill_row; r < rows - 2;) {
                if (blocked_w(c, r)) {
                    ++r;
                    continue;
                }
                int r1 = r;
                while (r1 + 1 < rows && !blocked_w(c, r1 + 1)) ++r1;
                bool below = false, above = false;
                for (int k = 0; k < r; ++k) below = below || blocked_w(c, k);
                for (int k = r1 + 1; k < rows; ++k) above = above || face_cell[at(c, k)];
                if (below && above && (r1 - r + 1) * cell >= 0.3 && r1 - r + 1 > best) {
                    best = r1 - r + 1;
                    lo[c] = r;
                    hi[c] = r1;
                }
                r = r1 + 1;
            }
        }
        for (int c = 1; c < cols - 1;) {
            if (lo[c] < 0) {
                ++c;
                continue;
            }
            const int c0 = c;
            auto same_gap = [&](int k) {
                return lo[k] >= 0 && std::abs(lo[k] - lo[c0]) * cell <= 0.2 &&
                       std::abs(hi[k] - hi[c0]) * cell <= 0.2;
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
            if ((c1 - c0 + 1) * cell < options.min_window_width - 0.05) continue;
            std::vector<double> bottoms, tops;
            for (int k = c0; k <= c1; ++k) {
                if (!same_gap(k)) continue;
                bottoms.push_back(lo[k] * cell);
                tops.push_back((hi[k] + 1) * cell);
            }
            double bottom = median(bottoms), top = median(tops);
            double left = s_of_col(c0), right = s_of_col(c1 + 1);
            gap_edges(left, right, bottom + 0.05, top - 0.05, left, right);
            if (right - left < options.min_window_width) continue;
            double sill = bottom, head = top;
            gap_heights(left, right, bottom - 0.35, std::min(height, top + 0.35),
                        0.5 * (bottom + top), sill, head);
            emit(model::OpeningType::kWindow, left, right, sill, head);
        }
    }
    std::vector<std::pair<bool, double>> support;
    for (std::size_t wi = 0; wi < walls.size(); ++wi) {
        out.insert(out.end(), found[wi].begin(), found[wi].end());
        support.insert(support.end(), found_support[wi].begin(), found_support[wi].end());
    }
    // One side of a wall can come out as a wall of its own beside the paired one (the faces that
    // two rooms saw of it apart by drift), and then the same opening is found in both: of two
    // openings of one type whose centres lie closer than half the narrower width, the one in the
    // wall with both faces (else the longer wall) stays.
    std::vector<bool> drop(out.size(), false);
    for (std::size_t i = 0; i < out.size(); ++i) {
        for (std::size_t j = i + 1; j < out.size(); ++j) {
            if (drop[i] || drop[j] || out[i].type != out[j].type || out[i].wall == out[j].wall)
                continue;
            if ((out[i].center - out[j].center).norm() >=
                0.5 * std::min(out[i].width_m, out[j].width_m))
                continue;
            drop[support[i] >= support[j] ? j : i] = true;
        }
    }
    std::vector<model::Opening> kept;
    int doors = 0, windows = 0, openings = 0;
    for (std::size_t i = 0; i < out.size(); ++i) {
        if (drop[i]) continue;
        model::Opening& o = out[i];
        if (o.type == model::OpeningType::kDoor) o.id = "d" + std::to_string(++doors);
        if (o.type == model::OpeningType::kWindow) o.id = "n" + std::to_string(++windows);
        if (o.type == model::OpeningType::kOpening) o.id = "o" + std::to_string(++openings);
        kept.push_back(o);
    }
    return kept;
}

}  // namespace floorscan::rooms
