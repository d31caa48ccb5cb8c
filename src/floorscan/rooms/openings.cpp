#include "floorscan/rooms/openings.h"

#include <algorithm>
#include <cmath>

#include "floorscan/core/error.h"

namespace floorscan::rooms {

void OpeningOptions::validate() const {
    auto bad = [](const char* what) { throw UsageError("openings", "", "", what); };
    if (!(cell > 0.005 && cell <= 0.2)) bad("cell must be in (0.005, 0.2] m");
    if (!(face_distance > 0)) bad("face_distance must be > 0");
    if (!(min_door_width > 0 && max_door_width > min_door_width)) bad("need 0 < min_door_width < max_door_width");
    if (!(min_door_height > 0 && min_window_width > 0 && min_sill > 0 && occluder_depth > 0)) {
        bad("door height, window width, sill and occluder depth must be > 0");
    }
}

namespace {

struct Grid {
    int cols = 0, rows = 0;
    std::vector<std::uint8_t> occupied, hidden;
    std::uint8_t& occ(int c, int r) { return occupied[static_cast<std::size_t>(c) * rows + r]; }
    std::uint8_t& hid(int c, int r) { return hidden[static_cast<std::size_t>(c) * rows + r]; }
};

double median(std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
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
    int doors = 0, windows = 0, openings = 0;
    for (const auto& wf : walls) {
        const walls::Face& a = faces[wf.face_a];
        const walls::Face* b = wf.face_b >= 0 ? &faces[wf.face_b] : nullptr;
        double s0 = a.s_min, s1 = a.s_max;
        if (b) {
            s0 = std::min(s0, -b->s_max);
            s1 = std::max(s1, -b->s_min);
        }
        Grid g;
        g.cols = static_cast<int>((s1 - s0) / cell) + 1;
        g.rows = rows;
        if (g.cols < 3) continue;
        g.occupied.assign(static_cast<std::size_t>(g.cols) * rows, 0);
        g.hidden.assign(g.occupied.size(), 0);
        const Vec2d t = a.tangent();
        const double thickness = b ? a.offset + b->offset : 0.0;
        // Per cell and face, the mean offset of the points near the face: a closed door's leaf
        // sits a few cm behind the face plane, so cells whose points are recessed are not wall.
        std::vector<float> sum_a(g.occupied.size(), 0), sum_b(g.occupied.size(), 0);
        std::vector<std::uint16_t> n_a(g.occupied.size(), 0), n_b(g.occupied.size(), 0);
        for (std::size_t i = 0; i < levelled.size(); ++i) {
            const Vec3f& p = levelled.positions[i];
            double zr = p.z() - floor_z;
            if (zr < 0.05 || zr >= height) continue;
            Vec2d xy(p.x(), p.y());
            double s = t.dot(xy);
            if (s < s0 || s > s1) continue;
            int c = static_cast<int>((s - s0) / cell), r = static_cast<int>(zr / cell);
            if (c < 0 || c >= g.cols || r < 0 || r >= rows) continue;
            std::size_t k = static_cast<std::size_t>(c) * rows + r;
            double da = a.normal.dot(xy) - a.offset;  // > 0 in front of a
            double db = b ? -(da + thickness) : 1e9;  // > 0 in front of b
            if (std::abs(da) < options.face_distance) {
                sum_a[k] += static_cast<float>(da);
                ++n_a[k];
            } else if (b && std::abs(db) < options.face_distance) {
                sum_b[k] += static_cast<float>(db);
                ++n_b[k];
            } else if ((da > options.face_distance && da < options.occluder_depth) ||
                       (db > options.face_distance && db < options.occluder_depth)) {
                g.hidden[k] = 1;
            }
        }
        for (std::size_t k = 0; k < g.occupied.size(); ++k) {
            bool flush_a = n_a[k] > 0 && sum_a[k] / n_a[k] > -options.recess;
            bool flush_b = n_b[k] > 0 && sum_b[k] / n_b[k] > -options.recess;
            g.occupied[k] = flush_a || flush_b;
        }
        // The face must be densely observed for its empty cells to mean anything.
        std::vector<double> column_fill;
        for (int c = 0; c < g.cols; ++c) {
            int n = 0;
            for (int r = 0; r < rows; ++r) n += g.occ(c, r);
            column_fill.push_back(static_cast<double>(n) / rows);
        }
        if (median(column_fill) < 0.15) continue;

        const int door_top_row = std::min(rows - 1, static_cast<int>(options.min_door_height / cell));
        const int sill_row = static_cast<int>(options.min_sill / cell);
        const Vec2d wall_dir = (wf.wall.end - wf.wall.start).normalized();
        auto to_wall = [&](double s) {
            Vec2d p = a.at(s);
            return Vec2d(wf.wall.start + (p - wf.wall.start).dot(wall_dir) * wall_dir);
        };
        auto emit = [&](model::OpeningType type, int c0, int c1, double bottom, double top) {
            model::Opening o;
            o.type = type;
            o.wall = wf.wall.id;
            o.width_m = (c1 - c0 + 1) * cell;
            o.center = to_wall(s0 + (c0 + c1 + 1) * 0.5 * cell);
            o.bottom_m = bottom;
            o.top_m = top;
            if (type == model::OpeningType::kDoor) o.id = "d" + std::to_string(++doors);
            if (type == model::OpeningType::kWindow) o.id = "n" + std::to_string(++windows);
            if (type == model::OpeningType::kOpening) o.id = "o" + std::to_string(++openings);
            out.push_back(o);
        };

        // Doors: columns empty (and not hidden) from just above the floor to door height.
        std::vector<bool> door_col(g.cols, false);
        for (int c = 0; c < g.cols; ++c) {
            int blocked = 0;
            // Through a door of a wall seen from both sides the other room shows up in front of
            // the far face, so only an empty gap in both faces counts there; a wall seen from one
            // side needs its gap not hidden by furniture.
            for (int r = 2; r < door_top_row - 2; ++r) blocked += g.occ(c, r) || (!b && g.hid(c, r));
            door_col[c] = blocked <= std::max(1, static_cast<int>(0.05 / cell));
        }
        std::vector<bool> used(g.cols, false);
        for (int c = 1; c < g.cols - 1;) {
            if (!door_col[c]) {
                ++c;
                continue;
            }
            int c1 = c;
            while (c1 + 1 < g.cols - 1 && door_col[c1 + 1]) ++c1;
            double width = (c1 - c + 1) * cell;
            if (width >= options.min_door_width && width <= options.max_door_width) {
                std::vector<double> tops;
                for (int k = c; k <= c1; ++k) {
                    int r = door_top_row - static_cast<int>(0.2 / cell);
                    while (r < rows && !g.occ(k, r)) ++r;
                    tops.push_back(r < rows ? r * cell : height);
                }
                double top = median(tops);
                bool lintel = top < height - 0.1;
                emit(lintel ? model::OpeningType::kDoor : model::OpeningType::kOpening, c, c1, 0.0,
                     top);
                for (int k = c; k <= c1; ++k) used[k] = true;
            }
            c = c1 + 1;
        }

        // Windows: per column the longest empty run starting above the sill with wall (or
        // something hiding it) below and wall above.
        std::vector<int> lo(g.cols, -1), hi(g.cols, -1);
        for (int c = 0; c < g.cols; ++c) {
            if (used[c]) continue;
            int best = 0;
            for (int r = sill_row; r < rows - 2;) {
                if (g.occ(c, r) || g.hid(c, r)) {
                    ++r;
                    continue;
                }
                int r1 = r;
                while (r1 + 1 < rows && !g.occ(c, r1 + 1) && !g.hid(c, r1 + 1)) ++r1;
                bool below = false, above = false;
                for (int k = 0; k < r; ++k) below = below || g.occ(c, k) || g.hid(c, k);
                for (int k = r1 + 1; k < rows; ++k) above = above || g.occ(c, k);
                if (below && above && (r1 - r + 1) * cell >= 0.3 && r1 - r + 1 > best) {
                    best = r1 - r + 1;
                    lo[c] = r;
                    hi[c] = r1;
                }
                r = r1 + 1;
            }
        }
        for (int c = 1; c < g.cols - 1;) {
            if (lo[c] < 0) {
                ++c;
                continue;
            }
            int c1 = c;
            while (c1 + 1 < g.cols - 1 && lo[c1 + 1] >= 0 &&
                   std::abs(lo[c1 + 1] - lo[c]) * cell <= 0.2 && std::abs(hi[c1 + 1] - hi[c]) * cell <= 0.2) {
                ++c1;
            }
            double width = (c1 - c + 1) * cell;
            if (width >= options.min_window_width) {
                std::vector<double> bottoms, tops;
                for (int k = c; k <= c1; ++k) {
                    bottoms.push_back(lo[k] * cell);
                    tops.push_back((hi[k] + 1) * cell);
                }
                emit(model::OpeningType::kWindow, c, c1, median(bottoms), median(tops));
            }
            c = c1 + 1;
        }
    }
    return out;
}

}  // namespace floorscan::rooms
