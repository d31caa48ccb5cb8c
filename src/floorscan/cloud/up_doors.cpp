#include "floorscan/cloud/up_doors.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <unordered_map>

namespace floorscan::cloud {

namespace {

constexpr double kCell = 0.05;  // m, wall image rows (the up test's voxel size)
// m, wall image columns: two voxels wide, since a wall that the 5 cm voxels of a tilted frame
// sample fills only about half of the 5 cm cells of its own frame (a lintel's short columns
// would break into pieces narrower than a doorway).
constexpr double kColumn = 0.1;
// m, points this close to a wall plane are the wall: a voxel map's wall at an angle to its grid
// (8 cm voxels) is a staircase one voxel deep.
constexpr double kPlaneReach = 0.08;
constexpr double kMinGap = 1.6;         // m, a gap from a plane this long ...
constexpr double kMaxGap = 2.4;         // ... up to this is a doorway's (or a wardrobe's)
constexpr double kMinWall = 0.5;        // m2, smaller planes are no walls
constexpr double kFacingCos = 0.96;     // normals within ~16 degrees face the wall direction
constexpr std::size_t kMaxPlanes = 24;  // per direction, the largest
constexpr double kMinWidth = 0.6, kMaxWidth = 1.6;  // m, a doorway's width
constexpr double kJambReach = 0.5;  // m, a jamb's wall reaches this close to the plane

struct WallPoint {
    double offset, s, t;
};

// Offsets of the wall planes facing `w`: peaks of a 2 cm histogram of the facing points, counted
// over +-kPlaneReach.
std::vector<double> wall_planes(const std::vector<WallPoint>& points) {
    std::unordered_map<long, double> hist;
    for (const auto& p : points) hist[std::lround(p.offset / 0.02)] += 1;
    const double min_points = kMinWall / (kCell * kCell);
    std::vector<std::pair<double, long>> peaks;
    for (const auto& [bin, count] : hist) {
        double window = 0;
        bool is_max = true;
        const long reach = std::lround(kPlaneReach / 0.02);
        for (long k = -reach; k <= reach; ++k) {
            auto it = hist.find(bin + k);
            if (it == hist.end()) continue;
            window += it->second;
            if (k != 0 && (it->second > count || (it->second == count && k < 0))) is_max = false;
        }
        if (is_max && window >= min_points) peaks.emplace_back(window, bin);
    }
    std::sort(peaks.rbegin(), peaks.rend());
    if (peaks.size() > kMaxPlanes) peaks.resize(kMaxPlanes);
    std::vector<double> out;
    out.reserve(peaks.size());
    for (const auto& [window, bin] : peaks) out.push_back(static_cast<double>(bin) * 0.02);
    return out;
}

// Per column of a wall plane: whether a gap of a doorway's height runs from the lower plane (or
// the upper) with wall above it (below it), and whether wall reaches down to near the lower plane
// (up to near the upper one), as a doorway's jambs do.
struct Column {
    bool gap_low = false, gap_high = false;
    bool full_low = false, full_high = false;
};

std::map<long, Column> plane_columns(const std::vector<WallPoint>& points, double offset,
                                     double height) {
    const int rows = static_cast<int>(height / kCell);
    std::map<long, std::vector<bool>> cells;
    for (const auto& p : points) {
        if (std::abs(p.offset - offset) > kPlaneReach) continue;
        const int row = static_cast<int>(p.t / kCell);
        if (row < 0 || row >= rows) continue;
        auto& column = cells[std::lround(p.s / kColumn)];
        if (column.empty()) column.assign(static_cast<std::size_t>(rows), false);
        column[static_cast<std::size_t>(row)] = true;
    }
    const long min_rows = std::lround(kMinGap / kCell), max_rows = std::lround(kMaxGap / kCell);
    const long jamb_rows = std::lround(kJambReach / kCell);
    std::map<long, Column> out;
    for (const auto& [s, column] : cells) {
        if (std::count(column.begin(), column.end(), true) < 3) continue;  // stray points
        const long from_low = std::find(column.begin(), column.end(), true) - column.begin();
        const long from_high = std::find(column.rbegin(), column.rend(), true) - column.rbegin();
        Column c;
        c.gap_low = from_low >= min_rows && from_low <= max_rows && from_low < rows - 2;
        c.gap_high = from_high >= min_rows && from_high <= max_rows && from_high < rows - 2;
        c.full_low = from_low <= jamb_rows;
        c.full_high = from_high <= jamb_rows;
        out[s] = c;
    }
    return out;
}

// The doorways of one plane: runs of gap columns 0.6-1.6 m wide (a one-column break bridged)
// with wall reaching the same plane on both sides; their total width (m) from each plane.
DoorGaps plane_gaps(const std::vector<WallPoint>& points, double offset, double height) {
    const std::map<long, Column> columns = plane_columns(points, offset, height);
    DoorGaps gaps;
    for (int side = 0; side < 2; ++side) {
        auto gap = [&](const Column& c) { return side == 0 ? c.gap_low : c.gap_high; };
        auto full = [&](const Column& c) { return side == 0 ? c.full_low : c.full_high; };
        auto jamb = [&](long s) {
            auto it = columns.find(s);
            return it != columns.end() && full(it->second);
        };
        for (auto it = columns.begin(); it != columns.end();) {
            if (!gap(it->second)) {
                ++it;
                continue;
            }
            const long first = it->first;
            long last = first;
            for (++it; it != columns.end() && it->first <= last + 2 && gap(it->second); ++it)
                last = it->first;
            const double width = static_cast<double>(last - first + 1) * kColumn;
            const bool jambs = (jamb(first - 1) || jamb(first - 2) || jamb(first - 3)) &&
                               (jamb(last + 1) || jamb(last + 2) || jamb(last + 3));
            if (width >= kMinWidth && width <= kMaxWidth && jambs)
                (side == 0 ? gaps.from_low_m : gaps.from_high_m) += width;
        }
    }
    return gaps;
}

}  // namespace

DoorGaps door_gaps(const PointCloud& sample, const Vec3d& up, double low_t, double high_t,
                   const std::vector<Vec3d>& wall_directions) {
    DoorGaps total;
    const double height = high_t - low_t;
    if (!(height > kMinGap + 0.2) || !sample.has_normals()) return total;
    const Vec3f u = up.cast<float>();
    for (const auto& w : wall_directions) {
        const Vec3f wf = w.cast<float>();
        const Vec3f along = u.cross(wf);
        std::vector<WallPoint> points;
        for (std::size_t i = 0; i < sample.size(); ++i) {
            const float len = sample.normals[i].norm();
            if (!(len > 0.5f) || std::abs(sample.normals[i].dot(wf)) < kFacingCos * len) continue;
            const Vec3f& p = sample.positions[i];
            const double t = p.dot(u) - low_t;
            if (t < 0 || t > height) continue;
            points.push_back({p.dot(wf), p.dot(along), t});
        }
        for (double offset : wall_planes(points)) {
            const DoorGaps g = plane_gaps(points, offset, height);
            total.from_low_m += g.from_low_m;
            total.from_high_m += g.from_high_m;
        }
    }
    return total;
}

}  // namespace floorscan::cloud
