// Statistics helpers of the sensor metrics: polynomial fits with confidence intervals, quantiles,
// the quantisation step.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

#include "floorscan/sensor/metrics.h"

namespace floorscan::sensor {

double student_t975(int dof) {
    // Two-sided 95 % points of Student's t (any statistics table); beyond 30 degrees of freedom
    // 1.96 + 2.4 / dof is within 0.002 of the exact value.
    static constexpr double kTable[] = {12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306,
                                        2.262,  2.228, 2.201, 2.179, 2.160, 2.145, 2.131, 2.120,
                                        2.110,  2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064,
                                        2.060,  2.056, 2.052, 2.048, 2.045, 2.042};
    if (dof < 1) return std::numeric_limits<double>::quiet_NaN();
    if (dof <= 30) return kTable[dof - 1];
    return 1.96 + 2.4 / dof;
}

double normal_quantile(double p) {
    if (!(p > 0 && p < 1)) return std::numeric_limits<double>::quiet_NaN();
    if (p < 0.5) return -normal_quantile(1 - p);
    // Solve 0.5 erfc(x / sqrt 2) = 1 - p for x >= 0 by bisection: erfc keeps the far tail exact.
    const double q = 1 - p;
    double lo = 0, hi = 40;
    for (int i = 0; i < 200 && hi - lo > 1e-12; ++i) {
        double mid = 0.5 * (lo + hi);
        if (0.5 * std::erfc(mid / std::sqrt(2.0)) > q) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    return 0.5 * (lo + hi);
}

double quantization_step(std::vector<float> values) {
    std::sort(values.begin(), values.end());
    std::vector<float> levels;
    for (float v : values) {
        if (levels.empty() || v != levels.back()) levels.push_back(v);
    }
    if (levels.size() < 2 || levels.size() * 2 > values.size()) return 0.0;
    std::vector<float> gaps;
    for (std::size_t i = 1; i < levels.size(); ++i) gaps.push_back(levels[i] - levels[i - 1]);
    std::nth_element(gaps.begin(), gaps.begin() + gaps.size() / 2, gaps.end());
    double hi = gaps[gaps.size() / 2];
    if (gaps.size() % 2 == 1) return hi;
    return 0.5 * (hi + *std::max_element(gaps.begin(), gaps.begin() + gaps.size() / 2));
}

Polynomial fit_polynomial(const std::vector<double>& x, const std::vector<double>& y, int degree) {
    Polynomial p;
    std::vector<std::size_t> use;
    for (std::size_t i = 0; i < x.size() && i < y.size(); ++i) {
        if (std::isfinite(x[i]) && std::isfinite(y[i])) use.push_back(i);
    }
    if (use.empty()) return p;
    degree = std::min<int>(degree, static_cast<int>(use.size()) - 1);
    const int k = degree + 1;
    Eigen::MatrixXd a(use.size(), k);
    Eigen::VectorXd b(use.size());
    for (std::size_t r = 0; r < use.size(); ++r) {
        for (int j = 0; j < k; ++j) a(r, j) = std::pow(x[use[r]], j);
        b(r) = y[use[r]];
    }
    Eigen::VectorXd c = a.colPivHouseholderQr().solve(b);
    p.degree = degree;
    for (int j = 0; j < k; ++j) p.c[j] = c(j);
    double ss = 0;
    for (std::size_t r = 0; r < use.size(); ++r) {
        double e = p(x[use[r]]) - y[use[r]];
        ss += e * e;
    }
    p.rms = std::sqrt(ss / use.size());
    p.dof = static_cast<int>(use.size()) - k;
    if (p.dof > 0) {
        // Covariance of the least-squares coefficients: s^2 (A^T A)^-1, s^2 = SS / dof.
        Eigen::MatrixXd cov = (a.transpose() * a).inverse() * (ss / p.dof);
        for (int i = 0; i < k; ++i) {
            for (int j = 0; j < k; ++j) p.cov[i][j] = cov(i, j);
        }
    }
    return p;
}

double Polynomial::ci95(double x) const {
    if (dof < 1 || degree < 0) return std::numeric_limits<double>::quiet_NaN();
    const double v[3] = {1, x, x * x};
    double var = 0;
    for (int i = 0; i <= degree; ++i) {
        for (int j = 0; j <= degree; ++j) var += v[i] * cov[i][j] * v[j];
    }
    return student_t975(dof) * std::sqrt(std::max(0.0, var));
}

}  // namespace floorscan::sensor
