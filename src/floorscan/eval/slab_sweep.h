#pragma once

#include <vector>

#include "floorscan/model/floor_plan.h"

namespace floorscan::eval {

// The slab integration shared by polygon_overlap.h and floor_cover.h: between consecutive event
// abscissae (vertices and proper edge crossings) no edge starts, ends or crosses another, so
// every cross-section's interval end points move linearly with x.
struct SweepEdge {
    model::Vec2 p, q;
    int owner = 0;  // which polygon (or ring) the edge belongs to
};

// The edges of `polygon` (closed), tagged with `owner`; none for fewer than 3 vertices.
void add_polygon_edges(const std::vector<model::Vec2>& polygon, int owner,
                       std::vector<SweepEdge>* edges);

// Abscissae of the proper crossings among `edges` with x in (lo, hi): a sweep over x that tests
// only pairs whose x and y ranges overlap, so a polygon of many short edges costs about
// O(n log n) instead of O(n^2).
void edge_crossings(std::vector<SweepEdge> edges, double lo, double hi, std::vector<double>* xs);

// The non-vertical edges sorted by their left end, walked slab by slab: update(x0, x1) (with x0
// increasing) leaves in `active` exactly the edges spanning the slab (x0, x1).
class SlabSweep {
public:
    explicit SlabSweep(const std::vector<SweepEdge>& edges);
    void update(double x0, double x1);
    std::vector<const SweepEdge*> active;

private:
    std::vector<SweepEdge> edges_;
    std::size_t next_ = 0;
};

// y of the edge at x (the edge is not vertical).
double edge_y_at(const SweepEdge& e, double x);

}  // namespace floorscan::eval
