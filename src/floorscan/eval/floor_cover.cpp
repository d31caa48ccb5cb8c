#include "floorscan/eval/floor_cover.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "floorscan/eval/slab_sweep.h"

namespace floorscan::eval {

using model::Vec2;

namespace {

enum Group { kFloor = 0, kHole = 1, kPlan = 2 };

// The lengths of the four measures along the vertical line at x through the edges spanning it
// (each ring by the even-odd rule; `group_of` maps an edge's ring to its group).
FloorAreas slab_lengths(const std::vector<const SweepEdge*>& active,
                        const std::vector<Group>& group_of, double x) {
    struct Mark {
        double y;
        int group, delta;
    };
    std::vector<std::pair<int, double>> ys;  // (ring, y)
    ys.reserve(active.size());
    for (const SweepEdge* e : active) ys.emplace_back(e->owner, edge_y_at(*e, x));
    std::sort(ys.begin(), ys.end());
    std::vector<Mark> marks;
    for (std::size_t i = 0; i + 1 < ys.size(); ++i) {
        if (ys[i].first != ys[i + 1].first) continue;  // an odd crossing count: a broken ring
        const int g = group_of[static_cast<std::size_t>(ys[i].first)];
        marks.push_back({ys[i].second, g, +1});
        marks.push_back({ys[i + 1].second, g, -1});
        ++i;
    }
    std::sort(marks.begin(), marks.end(), [](const Mark& a, const Mark& b) { return a.y < b.y; });
    FloorAreas len;
    int count[3] = {0, 0, 0};
    for (std::size_t i = 0; i < marks.size(); ++i) {
        count[marks[i].group] += marks[i].delta;
        if (i + 1 == marks.size()) break;
        const double dy = marks[i + 1].y - marks[i].y;
        if (dy <= 0) continue;
        const bool floor = count[kFloor] > 0 && count[kHole] == 0;
        if (floor) len.floor_m2 += dy;
        if (floor && count[kPlan] > 0) len.covered_m2 += dy;
        if (count[kPlan] > 0) len.plan_m2 += dy;
        if (count[kPlan] > 1) len.overlap_m2 += dy;
    }
    return len;
}

void add_rings(const std::vector<Polygon>& polygons, Group group, std::vector<SweepEdge>* edges,
               std::vector<Group>* group_of) {
    for (const auto& poly : polygons) {
        if (poly.size() < 3) continue;
        add_polygon_edges(poly, static_cast<int>(group_of->size()), edges);
        group_of->push_back(group);
    }
}

}  // namespace

// Between consecutive event abscissae (vertices and edge crossings of all polygons) no edge
// starts, ends or crosses another, so every interval end point moves linearly with x and keeps its
// order: each measured length is linear in x and the midpoint rule integrates a slab exactly. The
// crossings and the slabs are swept (slab_sweep.h), so a room of many short edges costs about
// O(n log n), not O(n^2).
FloorAreas floor_areas(const std::vector<Polygon>& gt_rooms, const std::vector<Polygon>& holes,
                       const std::vector<Polygon>& plan_rooms) {
    std::vector<SweepEdge> edges;
    std::vector<Group> group_of;
    add_rings(gt_rooms, kFloor, &edges, &group_of);
    add_rings(holes, kHole, &edges, &group_of);
    add_rings(plan_rooms, kPlan, &edges, &group_of);
    std::vector<double> xs;
    xs.reserve(edges.size());
    for (const auto& e : edges) xs.push_back(e.p.x());
    const double inf = std::numeric_limits<double>::infinity();
    edge_crossings(edges, -inf, inf, &xs);
    std::sort(xs.begin(), xs.end());
    xs.erase(std::unique(xs.begin(), xs.end()), xs.end());
    SlabSweep sweep(edges);
    FloorAreas total;
    for (std::size_t k = 0; k + 1 < xs.size(); ++k) {
        const double width = xs[k + 1] - xs[k];
        const double mid = 0.5 * (xs[k] + xs[k + 1]);
        if (width <= 0 || mid <= xs[k] || mid >= xs[k + 1]) continue;
        sweep.update(xs[k], xs[k + 1]);
        if (sweep.active.empty()) continue;
        const FloorAreas len = slab_lengths(sweep.active, group_of, mid);
        total.floor_m2 += width * len.floor_m2;
        total.covered_m2 += width * len.covered_m2;
        total.overlap_m2 += width * len.overlap_m2;
        total.plan_m2 += width * len.plan_m2;
    }
    return total;
}

}  // namespace floorscan::eval
