#include "floorscan/eval/slab_sweep.h"

#include <algorithm>

namespace floorscan::eval {

using model::Vec2;

namespace {

double min_x(const SweepEdge& e) { return std::min(e.p.x(), e.q.x()); }
double max_x(const SweepEdge& e) { return std::max(e.p.x(), e.q.x()); }

// x of the proper crossing of two segments, if any (parallel and collinear pairs meet, if at all,
// at end points, which are already events).
bool crossing_x(const SweepEdge& e, const SweepEdge& f, double* x) {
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

}  // namespace

void add_polygon_edges(const std::vector<Vec2>& polygon, int owner, std::vector<SweepEdge>* edges) {
    const std::size_t n = polygon.size();
    if (n < 3) return;
    for (std::size_t i = 0; i < n; ++i) edges->push_back({polygon[i], polygon[(i + 1) % n], owner});
}

void edge_crossings(std::vector<SweepEdge> edges, double lo, double hi, std::vector<double>* xs) {
    std::sort(edges.begin(), edges.end(),
              [](const SweepEdge& a, const SweepEdge& b) { return min_x(a) < min_x(b); });
    std::vector<const SweepEdge*> active;
    for (const auto& e : edges) {
        const double x0 = min_x(e);
        if (x0 >= hi) break;
        std::size_t keep = 0;
        for (const SweepEdge* f : active) {
            if (max_x(*f) > x0) active[keep++] = f;
        }
        active.resize(keep);
        const double ylo = std::min(e.p.y(), e.q.y()), yhi = std::max(e.p.y(), e.q.y());
        for (const SweepEdge* f : active) {
            if (std::max(f->p.y(), f->q.y()) < ylo || std::min(f->p.y(), f->q.y()) > yhi) continue;
            double x;
            if (crossing_x(e, *f, &x) && x > lo && x < hi) xs->push_back(x);
        }
        if (max_x(e) > lo) active.push_back(&e);
    }
}

SlabSweep::SlabSweep(const std::vector<SweepEdge>& edges) {
    for (const auto& e : edges) {
        if (e.p.x() != e.q.x()) edges_.push_back(e);
    }
    std::sort(edges_.begin(), edges_.end(),
              [](const SweepEdge& a, const SweepEdge& b) { return min_x(a) < min_x(b); });
}

void SlabSweep::update(double x0, double x1) {
    std::size_t keep = 0;
    for (const SweepEdge* e : active) {
        if (max_x(*e) >= x1) active[keep++] = e;
    }
    active.resize(keep);
    while (next_ < edges_.size() && min_x(edges_[next_]) <= x0) {
        if (max_x(edges_[next_]) >= x1) active.push_back(&edges_[next_]);
        ++next_;
    }
}

double edge_y_at(const SweepEdge& e, double x) {
    const double t = (x - e.p.x()) / (e.q.x() - e.p.x());
    return e.p.y() + t * (e.q.y() - e.p.y());
}

}  // namespace floorscan::eval
