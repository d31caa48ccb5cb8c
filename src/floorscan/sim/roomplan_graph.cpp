#include "floorscan/sim/roomplan_graph.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <set>

#include "floorscan/core/geometry.h"

namespace floorscan::sim::roomplan {

namespace {

constexpr double kPi = 3.14159265358979323846;
// m^2: a cross product this small counts as collinear when walls are tested for crossing.
constexpr double kCrossingTolerance = 1e-9;

double segment_distance(const Vec2& p, const Vec2& a, const Vec2& b, double* t_out = nullptr) {
    const Vec2 ab = b - a;
    const double len2 = ab.squaredNorm();
    const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    if (t_out) *t_out = t;
    return (a + t * ab - p).norm();
}

int find(std::vector<int>& parent, int i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
}

double signed_area(const std::vector<Vec2>& nodes, const std::vector<int>& ring) {
    double a = 0;
    for (std::size_t i = 0; i < ring.size(); ++i) {
        a += geometry::cross(nodes[ring[i]], nodes[ring[(i + 1) % ring.size()]]);
    }
    return a / 2;
}

}  // namespace

WallGraph::WallGraph(const std::vector<Segment>& walls, const GraphOptions& options)
    : options_(options) {
    // Ends within snap_m join (single linkage), each junction at the mean of its ends.
    std::vector<Vec2> ends;
    for (const auto& w : walls) ends.insert(ends.end(), {w.a, w.b});
    std::vector<int> parent(ends.size());
    std::iota(parent.begin(), parent.end(), 0);
    for (std::size_t i = 0; i < ends.size(); ++i) {
        for (std::size_t k = i + 1; k < ends.size(); ++k) {
            if ((ends[i] - ends[k]).norm() <= options_.snap_m) {
                parent[find(parent, static_cast<int>(i))] = find(parent, static_cast<int>(k));
            }
        }
    }
    std::map<int, int> node_of;
    std::vector<int> count;
    std::vector<int> node(ends.size());
    for (std::size_t i = 0; i < ends.size(); ++i) {
        auto [it, added] = node_of.emplace(find(parent, static_cast<int>(i)), nodes_.size());
        if (added) {
            nodes_.push_back(Vec2::Zero());
            count.push_back(0);
        }
        node[i] = it->second;
        nodes_[it->second] += ends[i];
        ++count[it->second];
    }
    for (std::size_t n = 0; n < nodes_.size(); ++n) nodes_[n] /= count[n];
    std::set<std::pair<int, int>> seen;
    for (std::size_t w = 0; w < walls.size(); ++w) {
        const int a = node[2 * w], b = node[2 * w + 1];
        if (a == b || !seen.insert({std::min(a, b), std::max(a, b)}).second) continue;
        edges_.push_back({a, b, static_cast<int>(w)});
    }
    // A wall end on another wall's middle is a tee: that wall is split there.
    for (int n = 0; n < static_cast<int>(nodes_.size()); ++n) {
        if (degree(n) != 1) continue;
        for (std::size_t e = 0; e < edges_.size(); ++e) {
            const Edge edge = edges_[e];
            if (edge.a == n || edge.b == n) continue;
            const Vec2 &a = nodes_[edge.a], &b = nodes_[edge.b];
            double t = 0;
            const double d = segment_distance(nodes_[n], a, b, &t);
            const double len = (b - a).norm();
            if (d > options_.snap_m || t * len <= options_.snap_m ||
                (1 - t) * len <= options_.snap_m)
                continue;
            edges_[e].b = n;
            edges_.push_back({n, edge.b, edge.source});
            break;
        }
    }
}

int WallGraph::degree(int node) const {
    return static_cast<int>(std::count_if(
        edges_.begin(), edges_.end(), [&](const Edge& e) { return e.a == node || e.b == node; }));
}

bool WallGraph::crosses_any(const Vec2& p, const Vec2& q) const {
    for (const auto& e : edges_) {
        if (geometry::segments_cross(p, q, nodes_[e.a], nodes_[e.b], kCrossingTolerance))
            return true;
    }
    return false;
}

bool WallGraph::connected(int from, int to) const {
    std::vector<bool> seen(nodes_.size(), false);
    std::vector<int> stack{from};
    seen[from] = true;
    while (!stack.empty()) {
        const int n = stack.back();
        stack.pop_back();
        if (n == to) return true;
        for (const auto& e : edges_) {
            const int other = e.a == n ? e.b : e.b == n ? e.a : -1;
            if (other >= 0 && !seen[other]) {
                seen[other] = true;
                stack.push_back(other);
            }
        }
    }
    return false;
}

// The unit direction from `node` along `edge`, away from the node.
Vec2 WallGraph::direction_away(int node, int edge) const {
    const Edge& e = edges_[edge];
    const int other = e.a == node ? e.b : e.a;
    return (nodes_[other] - nodes_[node]).normalized();
}

std::vector<int> WallGraph::close_gaps() {
    struct Gap {
        double length;
        int p, q;
    };
    const double cos_max = std::cos(options_.gap_angle_deg * kPi / 180.0);
    // A gap pq continues a wall at p when that wall runs from p straight away from q.
    auto continues = [&](int p, int q) {
        const Vec2 towards = (nodes_[q] - nodes_[p]).normalized();
        for (std::size_t e = 0; e < edges_.size(); ++e) {
            if (edges_[e].a != p && edges_[e].b != p) continue;
            if (direction_away(p, static_cast<int>(e)).dot(-towards) >= cos_max) return true;
        }
        return false;
    };
    std::vector<Gap> gaps;
    for (int p = 0; p < static_cast<int>(nodes_.size()); ++p) {
        for (int q = p + 1; q < static_cast<int>(nodes_.size()); ++q) {
            const double length = (nodes_[q] - nodes_[p]).norm();
            if (length > options_.gap_m || length <= options_.snap_m) continue;
            if (continues(p, q) && continues(q, p)) gaps.push_back({length, p, q});
        }
    }
    std::sort(gaps.begin(), gaps.end(), [](const Gap& a, const Gap& b) {
        return a.length < b.length || (a.length == b.length && a.p < b.p);
    });
    std::vector<int> added;
    std::set<int> used;
    for (const Gap& g : gaps) {
        if (used.count(g.p) || used.count(g.q)) continue;
        if (crosses_any(nodes_[g.p], nodes_[g.q]) || !connected(g.p, g.q)) continue;
        // Nothing may lie on the gap already (a wall along it, or a junction in it).
        const Vec2 &p = nodes_[g.p], &q = nodes_[g.q];
        bool blocked = false;
        for (int n = 0; n < static_cast<int>(nodes_.size()) && !blocked; ++n) {
            if (n != g.p && n != g.q) blocked = segment_distance(nodes_[n], p, q) < options_.snap_m;
        }
        for (const auto& e : edges_) {
            blocked = blocked || (segment_distance(nodes_[e.a], p, q) < options_.snap_m &&
                                  segment_distance(nodes_[e.b], p, q) < options_.snap_m);
        }
        if (blocked) continue;
        used.insert({g.p, g.q});
        added.push_back(static_cast<int>(edges_.size()));
        edges_.push_back({g.p, g.q, -1});
    }
    return added;
}

std::vector<Face> WallGraph::faces() const {
    // Dangling walls bound no room: drop ends of degree 1 until none is left.
    std::vector<bool> active(edges_.size(), true);
    for (bool changed = true; changed;) {
        changed = false;
        std::vector<int> deg(nodes_.size(), 0);
        for (std::size_t e = 0; e < edges_.size(); ++e) {
            if (active[e]) ++deg[edges_[e].a], ++deg[edges_[e].b];
        }
        for (std::size_t e = 0; e < edges_.size(); ++e) {
            if (active[e] && (deg[edges_[e].a] == 1 || deg[edges_[e].b] == 1)) {
                active[e] = false;
                changed = true;
            }
        }
    }
    // Half-edges; leaving v after arriving from u, the face on the left continues along the
    // first edge clockwise from v->u.
    std::map<int, std::vector<std::pair<double, int>>> out;  // node -> (angle, to)
    for (std::size_t e = 0; e < edges_.size(); ++e) {
        if (!active[e]) continue;
        for (auto [u, v] :
             {std::pair{edges_[e].a, edges_[e].b}, std::pair{edges_[e].b, edges_[e].a}}) {
            const Vec2 d = nodes_[v] - nodes_[u];
            out[u].push_back({std::atan2(d.y(), d.x()), v});
        }
    }
    for (auto& [n, list] : out) std::sort(list.begin(), list.end());
    auto next = [&](int u, int v) {
        const auto& list = out[v];
        const Vec2 back = nodes_[u] - nodes_[v];
        const double reverse = std::atan2(back.y(), back.x());
        int best = -1;
        for (const auto& [angle, to] : list) {
            if (angle < reverse - 1e-12) best = to;  // the largest angle below the reverse
        }
        return best >= 0 ? best : list.back().second;
    };
    std::set<std::pair<int, int>> visited;
    std::vector<Face> faces;
    for (const auto& [start, list] : out) {
        for (const auto& [angle, first] : list) {
            if (visited.count({start, first})) continue;
            Face f;
            int u = start, v = first;
            while (visited.insert({u, v}).second && f.nodes.size() <= edges_.size()) {
                f.nodes.push_back(u);
                const int w = next(u, v);
                u = v;
                v = w;
            }
            f.area = signed_area(nodes_, f.nodes);
            if (f.area >= options_.min_room_area_m2) faces.push_back(std::move(f));
        }
    }
    return faces;
}

void WallGraph::remove_edges(const std::vector<int>& edges) {
    std::vector<bool> drop(edges_.size(), false);
    for (int e : edges) drop.at(static_cast<std::size_t>(e)) = true;
    std::vector<Edge> kept;
    for (std::size_t e = 0; e < edges_.size(); ++e) {
        if (!drop[e]) kept.push_back(edges_[e]);
    }
    edges_ = std::move(kept);
}

void WallGraph::offset_exterior(const std::vector<Face>& rooms, double thickness) {
    // Rooms on the left of each directed edge a->b (faces run counter-clockwise).
    std::set<std::pair<int, int>> left_of;
    for (const auto& f : rooms) {
        for (std::size_t i = 0; i < f.nodes.size(); ++i) {
            left_of.insert({f.nodes[i], f.nodes[(i + 1) % f.nodes.size()]});
        }
    }
    struct Line {
        Vec2 p, d;
    };
    std::vector<Line> lines;
    for (const auto& e : edges_) {
        const Vec2 a = nodes_[e.a], d = (nodes_[e.b] - a).normalized();
        const Vec2 left(-d.y(), d.x());
        const bool l = left_of.count({e.a, e.b}) > 0, r = left_of.count({e.b, e.a}) > 0;
        const double shift = l == r ? 0.0 : (l ? -0.5 : 0.5) * thickness;
        lines.push_back({a + shift * left, d});
    }
    std::vector<Vec2> moved = nodes_;
    for (int n = 0; n < static_cast<int>(nodes_.size()); ++n) {
        // The lines through the node, parallel ones merged (their mean).
        std::vector<Line> groups;
        std::vector<int> members;
        for (std::size_t e = 0; e < edges_.size(); ++e) {
            if (edges_[e].a != n && edges_[e].b != n) continue;
            const Line& l = lines[e];
            const Vec2 foot = l.p + (nodes_[n] - l.p).dot(l.d) * l.d;
            std::size_t g = 0;
            while (g < groups.size() &&
                   std::abs(geometry::cross(groups[g].d, l.d)) > options_.straight_sine)
                ++g;
            if (g == groups.size()) {
                groups.push_back({foot, l.d});
                members.push_back(1);
            } else {
                groups[g].p = (groups[g].p * members[g] + foot) / (members[g] + 1);
                ++members[g];
            }
        }
        if (groups.empty()) continue;
        if (groups.size() == 1) {
            moved[n] = groups[0].p;
            continue;
        }
        // The point nearest to every line (least squares).
        Eigen::Matrix2d m = Eigen::Matrix2d::Zero();
        Vec2 rhs = Vec2::Zero();
        for (const auto& g : groups) {
            const Eigen::Matrix2d proj = Eigen::Matrix2d::Identity() - g.d * g.d.transpose();
            m += proj;
            rhs += proj * g.p;
        }
        const Vec2 x = m.ldlt().solve(rhs);
        if (x.allFinite() && (x - nodes_[n]).norm() <= 4 * thickness + options_.snap_m)
            moved[n] = x;
    }
    nodes_ = moved;
}

}  // namespace floorscan::sim::roomplan
