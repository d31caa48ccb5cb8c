#include "floorscan/eval/hungarian.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>

namespace floorscan::eval {
namespace {

double total_cost(const Eigen::MatrixXd& cost, const std::vector<int>& assignment) {
    double sum = 0;
    for (std::size_t r = 0; r < assignment.size(); ++r) {
        if (assignment[r] >= 0) sum += cost(r, assignment[r]);
    }
    return sum;
}

TEST(Hungarian, KnownSquareMatrix) {
    // The optimum is 0->1, 1->0, 2->2 with cost 1 + 2 + 2 = 5 (checked by enumeration below).
    Eigen::MatrixXd cost(3, 3);
    cost << 4, 1, 3, 2, 0, 5, 3, 2, 2;
    const auto assignment = assign_min_cost(cost);
    ASSERT_EQ(assignment.size(), 3u);
    EXPECT_EQ(assignment[0], 1);
    EXPECT_EQ(assignment[1], 0);
    EXPECT_EQ(assignment[2], 2);
    EXPECT_DOUBLE_EQ(total_cost(cost, assignment), 5.0);
}

TEST(Hungarian, MatchesBruteForceOnRandomMatrices) {
    std::srand(7);
    for (int trial = 0; trial < 50; ++trial) {
        const int n = 1 + trial % 6;
        Eigen::MatrixXd cost(n, n);
        for (int r = 0; r < n; ++r) {
            for (int c = 0; c < n; ++c) cost(r, c) = std::rand() % 100;
        }
        std::vector<int> perm(n);
        std::iota(perm.begin(), perm.end(), 0);
        double best = 1e300;
        do {
            best = std::min(best, total_cost(cost, perm));
        } while (std::next_permutation(perm.begin(), perm.end()));
        EXPECT_DOUBLE_EQ(total_cost(cost, assign_min_cost(cost)), best) << "trial " << trial;
    }
}

TEST(Hungarian, RectangularAssignsTheSmallerSide) {
    Eigen::MatrixXd wide(2, 4);
    wide << 9, 9, 1, 9, 9, 2, 9, 9;
    auto a = assign_min_cost(wide);
    EXPECT_EQ(a[0], 2);
    EXPECT_EQ(a[1], 1);
    Eigen::MatrixXd tall = wide.transpose();
    auto b = assign_min_cost(tall);
    ASSERT_EQ(b.size(), 4u);
    EXPECT_EQ(b[0], -1);
    EXPECT_EQ(b[1], 1);
    EXPECT_EQ(b[2], 0);
    EXPECT_EQ(b[3], -1);
    EXPECT_TRUE(assign_min_cost(Eigen::MatrixXd(0, 3)).empty());
}

TEST(Hungarian, MatchWithinMaximisesAdmissiblePairs) {
    // Greedy nearest matching would take (0,0) at 0.04 and leave row 1 without a partner; the
    // optimum within 0.1 pairs both rows.
    Eigen::MatrixXd d(2, 2);
    d << 0.04, 0.08, 0.09, 0.50;
    auto pairs = match_within(d, 0.1);
    ASSERT_EQ(pairs.size(), 2u);
    EXPECT_EQ(pairs[0], std::make_pair(0, 1));
    EXPECT_EQ(pairs[1], std::make_pair(1, 0));
    EXPECT_EQ(match_within(d, 0.05).size(), 1u);
    EXPECT_TRUE(match_within(d, 0.01).empty());
}

}  // namespace
}  // namespace floorscan::eval
