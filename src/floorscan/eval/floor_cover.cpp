#include "floorscan/eval/floor_cover.h"

#include <algorithm>
#include <cmath>

namespace floorscan::eval {

using model::Vec2;

namespace {

enum Group { kFloor = 0, kHole = 1, kPlan = 2 };

struct Edge {
    Vec2 p, q;
};

struct Ring {
    Group group;
    std::vector<Edge> edges;
    double x0 = 0, x1 = 0;
};

bool crossing_x(const Edge& e, const Edge& f, double* x) {
    const Vec2 r = e.q - e.p;
    const Vec2 s = f.q - f.p;
    const double denom = r.x() * s.y() - r.y() * s.x();
    if (denom == 0) return false;
    const Vec2 d = f.p - e.p;
    const double t = (d.x() * s.y() - d.y() * s.x()) / denom;
    const double u = (d.x() * r.y() - d.y() * r.x()) / denom;
    if (t <= 0 || t >= 1 || u <= 0 || u >= 1) return false;
    *x = e.p.x() + t * r.x();
    return true;
}

// Interval end points of one ring's cross-section at x, appended as (y, +1/-1).
void cross_section(const Ring& ring, double x, std::vector<std::pair<double, int>>* out) {
    std::vector<double> ys;
    for (const auto& e : ring.edges) {
        const bool crosses = (e.p.x() <= x && x < e.q.x()) || (e.q.x() <= x && x < e.p.x());
        if (!crosses) continue;
        const double t = (x - e.p.x()) / (e.q.x() - e.p.x());
        ys.push_back(e.p.y() + t * (e.q.y() - e.p.y()));
    }
    std::sort(ys.begin(), ys.end());
    for (std::size_t i = 0; i + 1 < ys.size(); i += 2) {
        out->emplace_back(ys[i], +1);
        out->emplace_back(ys[i + 1], -1);
    }
}

// The lengths of the four measures along the vertical line at x.
FloorAreas slab_lengths(const std::vector<Ring>& rings, double x) {
    std::vector<std::pair<double, int>> ends[3];
    for (const auto& ring : rings) {
        if (ring.x0 < x && x < ring.x1) cross_section(ring, x, &ends[ring.group]);
    }
    struct Mark {
        double y;
        int group, delta;
    };
    std::vector<Mark> marks;
    for (int g = 0; g < 3; ++g) {
        for (const auto& [y, d] : ends[g]) marks.push_back({y, g, d});
    }
    std::sort(marks.begin(), marks.end(), [](const Mark& a, const Mark& b) { return a.y < b.y; });
    FloorAreas len;
    int count[3] = {0, 0, 0};
    for (std::size_t i = 0; i + 1 <= marks.size(); ++i) {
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

void add_rings(const std::vector<Polygon>& polygons, Group group, std::vector<Ring>* rings) {
    for (const auto& poly : polygons) {
        if (poly.size() < 3) continue;
        Ring ring;
        ring.group = group;
        ring.x0 = ring.x1 = poly.front().x();
        for (std::size_t i = 0, n = poly.size(); i < n; ++i) {
            ring.edges.push_back({poly[i], poly[(i + 1) % n]});
            ring.x0 = std::min(ring.x0, poly[i].x());
            ring.x1 = std::max(ring.x1, poly[i].x());
        }
        rings->push_back(std::move(ring));
    }
}

}  // namespace

// Between consecutive event abscissae (vertices and edge crossings of all polygons) no edge
// starts, ends or crosses another, so every interval end point moves linearly with x and keeps its
// order: each measured length is linear in x and the midpoint rule integrates a slab exactly.
FloorAreas floor_areas(const std::vector<Polygon>& gt_rooms, const std::vector<Polygon>& holes,
                       const std::vector<Polygon>& plan_rooms) {
    std::vector<Ring> rings;
    add_rings(gt_rooms, kFloor, &rings);
    add_rings(holes, kHole, &rings);
    add_rings(plan_rooms, kPlan, &rings);
    std::vector<double> xs;
    for (const auto& ring : rings) {
        for (const auto& e : ring.edges) xs.push_back(e.p.x());
    }
    for (std::size_t a = 0; a < rings.size(); ++a) {
        for (std::size_t b = a; b < rings.size(); ++b) {
            if (rings[a].x1 < rings[b].x0 || rings[b].x1 < rings[a].x0) continue;
            for (const auto& e : rings[a].edges) {
                for (const auto& f : rings[b].edges) {
                    double x;
                    if (crossing_x(e, f, &x)) xs.push_back(x);
                }
            }
        }
    }
    std::sort(xs.begin(), xs.end());
    xs.erase(std::unique(xs.begin(), xs.end()), xs.end());
    FloorAreas total;
    for (std::size_t k = 0; k + 1 < xs.size(); ++k) {
        const double width = xs[k + 1] - xs[k];
        const double mid = 0.5 * (xs[k] + xs[k + 1]);
        if (width <= 0 || mid <= xs[k] || mid >= xs[k + 1]) continue;
        const FloorAreas len = slab_lengths(rings, mid);
        total.floor_m2 += width * len.floor_m2;
        total.covered_m2 += width * len.covered_m2;
        total.overlap_m2 += width * len.overlap_m2;
        total.plan_m2 += width * len.plan_m2;
    }
    return total;
}

}  // namespace floorscan::eval
