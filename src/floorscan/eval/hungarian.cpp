#include "floorscan/eval/hungarian.h"

#include <algorithm>
#include <limits>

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
