#include "floorscan/eval/hungarian.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <queue>
#include <unordered_map>

#include "floorscan/eval/point_index.h"

namespace floorscan::eval {

std::vector<int> assign_min_cost(const Eigen::MatrixXd& cost) {
    const int rows = static_cast<int>(cost.rows());
    const int cols = static_cast<int>(cost.cols());
    std::vector<int> row_to_col(rows, -1);
    if (rows == 0 || cols == 0) return row_to_col;
    // The algorithm below needs n <= m; solve the transposed problem otherwise.
    const bool transposed = rows > cols;
    const Eigen::MatrixXd a = transposed ? Eigen::MatrixXd(cost.transpose()) : cost;
    const int n = static_cast<int>(a.rows());
    const int m = static_cast<int>(a.cols());
    const double inf = std::numeric_limits<double>::infinity();

    // Shortest augmenting paths with dual potentials u (rows) and v (columns); indices are
    // 1-based so that column 0 can stand for the row being inserted.
    std::vector<double> u(n + 1, 0.0), v(m + 1, 0.0);
    std::vector<int> row_of_col(m + 1, 0), previous_col(m + 1, 0);
    for (int i = 1; i <= n; ++i) {
        row_of_col[0] = i;
        int col0 = 0;
        std::vector<double> min_slack(m + 1, inf);
        std::vector<char> visited(m + 1, 0);
        do {
            visited[col0] = 1;
            const int row0 = row_of_col[col0];
            double delta = inf;
            int col1 = 0;
            for (int j = 1; j <= m; ++j) {
                if (visited[j]) continue;
                const double reduced = a(row0 - 1, j - 1) - u[row0] - v[j];
                if (reduced < min_slack[j]) {
                    min_slack[j] = reduced;
                    previous_col[j] = col0;
                }
                if (min_slack[j] < delta) {
                    delta = min_slack[j];
                    col1 = j;
                }
            }
            for (int j = 0; j <= m; ++j) {
                if (visited[j]) {
                    u[row_of_col[j]] += delta;
                    v[j] -= delta;
                } else {
                    min_slack[j] -= delta;
                }
            }
            col0 = col1;
        } while (row_of_col[col0] != 0);
        do {
            const int col1 = previous_col[col0];
            row_of_col[col0] = row_of_col[col1];
            col0 = col1;
        } while (col0 != 0);
    }

    std::vector<int> small_to_large(n, -1);
    for (int j = 1; j <= m; ++j) {
        if (row_of_col[j] != 0) small_to_large[row_of_col[j] - 1] = j - 1;
    }
    if (!transposed) return small_to_large;
    for (int c = 0; c < n; ++c) {
        if (small_to_large[c] >= 0) row_to_col[small_to_large[c]] = c;
    }
    return row_to_col;
}

std::vector<std::pair<int, int>> match_within(const Eigen::MatrixXd& distance, double tolerance) {
    std::vector<std::pair<int, int>> pairs;
    if (distance.rows() == 0 || distance.cols() == 0) return pairs;
    // A pair beyond the tolerance costs more than any set of admissible pairs can add up to, so
    // the minimum-cost assignment first maximises the number of admissible pairs.
    const double k = static_cast<double>(std::min(distance.rows(), distance.cols()));
    const double penalty = (k + 1.0) * std::max(tolerance, 0.0) + 1.0;
    Eigen::MatrixXd cost =
        distance.unaryExpr([&](double d) { return d <= tolerance ? d : penalty; });
    const auto assignment = assign_min_cost(cost);
    for (int r = 0; r < static_cast<int>(assignment.size()); ++r) {
        const int c = assignment[r];
        if (c >= 0 && distance(r, c) <= tolerance) pairs.emplace_back(r, c);
    }
    return pairs;
}

}  // namespace floorscan::eval

namespace floorscan::eval {

namespace {

// Shortest augmenting path from `root` over the listed pairs and the root's private "stay
// unassigned" column (index cols + root). Potentials keep every reduced cost
// c(i, j) - u[i] - v[j] >= 0 and the assigned pairs tight (Johnson), so Dijkstra applies.
class SparseAssignment {
public:
    SparseAssignment(int cols, const std::vector<std::vector<SparseEdge>>& rows, double unassigned,
                     std::size_t max_steps)
        : max_steps_(max_steps),
          rows_(rows),
          unassigned_(unassigned),
          n_(static_cast<int>(rows.size())),
          total_cols_(cols + n_),
          u_(n_, 0.0),
          v_(total_cols_, 0.0),
          row_of_(total_cols_, -1),
          col_of_(n_, -1),
          dist_(total_cols_, kInf),
          pred_(total_cols_, -1),
          done_(total_cols_, 0),
          cols_(cols) {}

    std::vector<int> solve() {
        for (int r = 0; r < n_; ++r) augment(r);
        std::vector<int> out(n_, -1);
        for (int r = 0; r < n_; ++r) out[r] = col_of_[r] < cols_ ? col_of_[r] : -1;
        return out;
    }

private:
    static constexpr double kInf = std::numeric_limits<double>::infinity();

    template <typename F>
    void for_edges(int row, F&& f) const {
        for (const auto& e : rows_[row]) f(e.col, e.cost);
        f(cols_ + row, unassigned_);
    }

    void augment(int root) {
        auto& heap = heap_;
        auto& touched = touched_;
        auto& scanned = scanned_;
        heap.clear();
        touched.clear();
        scanned.clear();
        auto push = [&](double d, int col) {
            heap.emplace_back(d, col);
            std::push_heap(heap.begin(), heap.end(), std::greater<Item>());
        };
        auto relax = [&](int row, double base) {
            for_edges(row, [&](int col, double cost) {
                if (done_[col]) return;
                const double d = base + cost - u_[row] - v_[col];
                if (d < dist_[col]) {
                    if (dist_[col] == kInf) touched.push_back(col);
                    dist_[col] = d;
                    pred_[col] = row;
                    push(d, col);
                }
            });
        };
        relax(root, 0.0);
        int sink = -1;
        std::size_t steps = 0;
        while (!heap.empty() && (max_steps_ == 0 || ++steps <= max_steps_)) {
            std::pop_heap(heap.begin(), heap.end(), std::greater<Item>());
            const auto [d, col] = heap.back();
            heap.pop_back();
            if (done_[col] || d > dist_[col]) continue;
            done_[col] = 1;
            if (row_of_[col] < 0) {
                sink = col;
                break;
            }
            scanned.push_back(col);
            relax(row_of_[col], d);
        }
        // The root's own column is always reachable, so a sink exists, unless the search was
        // cut short: then the root stays out and the potentials stay as they were.
        if (sink < 0) {
            reset(touched);
            return;
        }
        const double ds = dist_[sink];
        for (int col : scanned) {
            const double delta = ds - dist_[col];
            v_[col] -= delta;
            u_[row_of_[col]] += delta;
        }
        u_[root] += ds;
        for (int col = sink;;) {
            const int row = pred_[col];
            const int previous = col_of_[row];
            row_of_[col] = row;
            col_of_[row] = col;
            if (row == root) break;
            col = previous;
        }
        reset(touched);
    }

    void reset(const std::vector<int>& touched) {
        for (int col : touched) {
            dist_[col] = kInf;
            pred_[col] = -1;
            done_[col] = 0;
        }
    }

    using Item = std::pair<double, int>;
    std::size_t max_steps_;
    const std::vector<std::vector<SparseEdge>>& rows_;
    double unassigned_;
    int n_;
    int total_cols_;
    std::vector<double> u_, v_;
    std::vector<int> row_of_, col_of_;
    std::vector<double> dist_;
    std::vector<int> pred_;
    std::vector<char> done_;
    int cols_;
    std::vector<Item> heap_;  // buffers of augment(), kept between calls
    std::vector<int> touched_, scanned_;
};

}  // namespace

std::vector<int> assign_sparse(int cols, const std::vector<std::vector<SparseEdge>>& rows,
                               double unassigned_cost, std::size_t max_steps) {
    if (rows.empty()) return {};
    return SparseAssignment(cols, rows, unassigned_cost, max_steps).solve();
}

std::vector<std::pair<int, int>> match_points_within(
    const std::vector<Eigen::Vector2d>& a, const std::vector<Eigen::Vector2d>& b, double tolerance,
    const std::vector<int>* group_a, const std::vector<int>* group_b, std::size_t max_candidates,
    std::size_t max_steps) {
    std::vector<std::pair<int, int>> pairs;
    if (a.empty() || b.empty() || !(tolerance >= 0)) return pairs;
    const PointIndex index(b, group_b);
    std::vector<std::vector<SparseEdge>> rows(a.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
        const int group = group_a ? (*group_a)[i] : 0;
        for (const auto& [j, d] : index.within(a[i], tolerance, max_candidates, group))
            rows[i].push_back({j, d});
    }
    // As in match_within: staying unassigned costs more than any set of admissible pairs.
    const double k = static_cast<double>(std::min(a.size(), b.size()));
    const double penalty = (k + 1.0) * tolerance + 1.0;
    const auto assignment = assign_sparse(static_cast<int>(b.size()), rows, penalty, max_steps);
    for (int i = 0; i < static_cast<int>(assignment.size()); ++i) {
        if (assignment[i] >= 0) pairs.emplace_back(i, assignment[i]);
    }
    return pairs;
}

}  // namespace floorscan::eval
