#include "floorscan/eval/polygon_overlap.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "floorscan/eval/hungarian.h"
#include "floorscan/eval/slab_sweep.h"

namespace floorscan::eval {

using model::Vec2;

namespace {

double overlap_length(const std::vector<std::pair<double, double>>& a,
                      const std::vector<std::pair<double, double>>& b) {
    double sum = 0;
    std::size_t i = 0, j = 0;
    while (i < a.size() && j < b.size()) {
        const double lo = std::max(a[i].first, b[j].first);
        const double hi = std::min(a[i].second, b[j].second);
        if (hi > lo) sum += hi - lo;
        if (a[i].second < b[j].second) {
            ++i;
        } else {
            ++j;
        }
    }
    return sum;
}

struct Box {
    Vec2 lo, hi;
};

Box box_of(const std::vector<Vec2>& poly) {
    Box b{poly.front(), poly.front()};
    for (const auto& p : poly) {
        b.lo = b.lo.cwiseMin(p);
        b.hi = b.hi.cwiseMax(p);
    }
    return b;
}

std::vector<std::pair<double, double>> cross_section(const std::vector<const SweepEdge*>& edges,
                                                     double x) {
    std::vector<double> ys;
    ys.reserve(edges.size());
    for (const SweepEdge* e : edges) ys.push_back(edge_y_at(*e, x));
    std::sort(ys.begin(), ys.end());
    std::vector<std::pair<double, double>> intervals;
    for (std::size_t i = 0; i + 1 < ys.size(); i += 2) intervals.emplace_back(ys[i], ys[i + 1]);
    return intervals;
}

}  // namespace

// Between two consecutive event abscissae (vertices and edge crossings) no edge starts, ends or
// crosses another, so every interval end point of both cross-sections moves linearly with x and
// the length of their overlap is linear too: the midpoint rule integrates each slab exactly. Only
// the common x range of the two boxes can overlap; the slabs are swept with the edges spanning
// them, so each costs its own edges, not all of them.
double polygon_intersection_area(const std::vector<Vec2>& a, const std::vector<Vec2>& b) {
    if (a.size() < 3 || b.size() < 3) return 0.0;
    const Box ba = box_of(a), bb = box_of(b);
    const double lo = std::max(ba.lo.x(), bb.lo.x()), hi = std::min(ba.hi.x(), bb.hi.x());
    if (!(lo < hi) || !(std::max(ba.lo.y(), bb.lo.y()) < std::min(ba.hi.y(), bb.hi.y())))
        return 0.0;
    std::vector<SweepEdge> edges_a, edges_b;
    add_polygon_edges(a, 0, &edges_a);
    add_polygon_edges(b, 1, &edges_b);
    std::vector<double> xs = {lo, hi};
    for (const auto* poly : {&a, &b}) {
        for (const auto& p : *poly) {
            if (p.x() > lo && p.x() < hi) xs.push_back(p.x());
        }
    }
    // Self-crossings matter only for non-simple input, but the sweep finds them at little cost
    // and keeps the slab property true for any polygon.
    std::vector<SweepEdge> all = edges_a;
    all.insert(all.end(), edges_b.begin(), edges_b.end());
    edge_crossings(std::move(all), lo, hi, &xs);
    std::sort(xs.begin(), xs.end());
    xs.erase(std::unique(xs.begin(), xs.end()), xs.end());
    SlabSweep sweep_a(edges_a), sweep_b(edges_b);
    double area = 0;
    for (std::size_t k = 0; k + 1 < xs.size(); ++k) {
        const double width = xs[k + 1] - xs[k];
        const double mid = 0.5 * (xs[k] + xs[k + 1]);
        if (!(width > 0) || mid <= xs[k] || mid >= xs[k + 1]) continue;
        sweep_a.update(xs[k], xs[k + 1]);
        sweep_b.update(xs[k], xs[k + 1]);
        if (sweep_a.active.empty() || sweep_b.active.empty()) continue;
        area += width * overlap_length(cross_section(sweep_a.active, mid),
                                       cross_section(sweep_b.active, mid));
    }
    return area;
}

double polygon_region_area(const std::vector<Vec2>& polygon) {
    return polygon_intersection_area(polygon, polygon);
}

double polygon_iou(const std::vector<Vec2>& a, const std::vector<Vec2>& b) {
    const double inter = polygon_intersection_area(a, b);
    const double uni = polygon_region_area(a) + polygon_region_area(b) - inter;
    return uni > 0 ? inter / uni : 0.0;
}

std::vector<PolygonMatch> match_polygons(const std::vector<const std::vector<Vec2>*>& a,
                                         const std::vector<const std::vector<Vec2>*>& b,
                                         const std::vector<int>* group_a,
                                         const std::vector<int>* group_b,
                                         std::vector<PolygonOverlap>* overlaps) {
    std::vector<PolygonMatch> out;
    if (a.empty() || b.empty()) return out;
    auto boxes = [](const std::vector<const std::vector<Vec2>*>& polys) {
        std::vector<Box> bx;
        bx.reserve(polys.size());
        for (const auto* p : polys) {
            bx.push_back(p->size() >= 3 ? box_of(*p) : Box{Vec2::Constant(1), Vec2::Zero()});
        }
        return bx;
    };
    const auto box_a = boxes(a), box_b = boxes(b);
    std::vector<double> area_b(b.size(), -1.0);
    std::vector<std::vector<SparseEdge>> rows(a.size());
    std::vector<std::vector<double>> ious(a.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
        double area_a = -1;
        for (std::size_t j = 0; j < b.size(); ++j) {
            if ((group_a ? (*group_a)[i] : 0) != (group_b ? (*group_b)[j] : 0)) continue;
            const Box &p = box_a[i], &q = box_b[j];
            if (!(p.lo.x() < q.hi.x() && q.lo.x() < p.hi.x() && p.lo.y() < q.hi.y() &&
                  q.lo.y() < p.hi.y()))
                continue;
            const double inter = polygon_intersection_area(*a[i], *b[j]);
            if (!(inter > 0)) continue;
            if (overlaps) overlaps->push_back({static_cast<int>(i), static_cast<int>(j), inter});
            if (area_a < 0) area_a = polygon_region_area(*a[i]);
            if (area_b[j] < 0) area_b[j] = polygon_region_area(*b[j]);
            const double uni = area_a + area_b[j] - inter;
            const double iou = uni > 0 ? inter / uni : 0.0;
            rows[i].push_back({static_cast<int>(j), 1.0 - iou});
            ious[i].push_back(iou);
        }
    }
    // Unmatched costs 1, as a pair of IoU 0 does: the summed IoU is maximised, as with the
    // full matrix.
    const auto assignment = assign_sparse(static_cast<int>(b.size()), rows, 1.0);
    for (std::size_t i = 0; i < a.size(); ++i) {
        for (std::size_t k = 0; k < rows[i].size(); ++k) {
            if (rows[i][k].col == assignment[i])
                out.push_back({static_cast<int>(i), assignment[i], ious[i][k]});
        }
    }
    return out;
}

}  // namespace floorscan::eval
