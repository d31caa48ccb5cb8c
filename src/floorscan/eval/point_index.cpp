#include "floorscan/eval/point_index.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <nanoflann.hpp>

namespace floorscan::eval {

namespace {

// The points of one group, as nanoflann reads them.
struct Adaptor {
    const std::vector<Eigen::Vector2d>* points;
    std::vector<int> members;  // indices into *points
    std::size_t kdtree_get_point_count() const { return members.size(); }
    double kdtree_get_pt(std::size_t i, std::size_t dim) const {
        return (*points)[static_cast<std::size_t>(members[i])][static_cast<Eigen::Index>(dim)];
    }
    template <class Box>
    bool kdtree_get_bbox(Box&) const {
        return false;
    }
};

using KdTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, Adaptor>,
                                                   Adaptor, 2, std::uint32_t>;

bool nearer(const std::pair<int, double>& a, const std::pair<int, double>& b) {
    return a.second < b.second || (a.second == b.second && a.first < b.first);
}

}  // namespace

struct PointIndex::Tree {
    explicit Tree(Adaptor a) : adaptor(std::move(a)), tree(2, adaptor) {}
    Adaptor adaptor;
    KdTree tree;
};

PointIndex::PointIndex(const std::vector<Eigen::Vector2d>& points, const std::vector<int>* groups)
    : points_(points) {
    std::map<int, std::vector<int>> members;
    for (std::size_t i = 0; i < points.size(); ++i) {
        if (points[i].allFinite())
            members[groups ? (*groups)[i] : 0].push_back(static_cast<int>(i));
    }
    for (auto& [group, list] : members)
        trees_[group] = std::make_unique<Tree>(Adaptor{&points_, std::move(list)});
}

PointIndex::~PointIndex() = default;

std::vector<std::pair<int, double>> PointIndex::within(const Eigen::Vector2d& q, double radius,
                                                       std::size_t max_count, int group) const {
    std::vector<std::pair<int, double>> found;
    auto it = trees_.find(group);
    if (it == trees_.end() || !q.allFinite() || !(radius >= 0)) return found;
    const Tree& t = *it->second;
    if (max_count > 0) {
        // A few more than asked, so that ties at the last place resolve by index.
        const std::size_t k = std::min(max_count + 3, t.adaptor.members.size());
        std::vector<std::uint32_t> index(k);
        std::vector<double> dist_sq(k);
        const std::size_t n = t.tree.knnSearch(q.data(), k, index.data(), dist_sq.data());
        for (std::size_t i = 0; i < n; ++i) {
            const double d = std::sqrt(dist_sq[i]);
            if (d <= radius) found.emplace_back(t.adaptor.members[index[i]], d);
        }
        std::sort(found.begin(), found.end(), nearer);
        if (found.size() > max_count) found.resize(max_count);
        return found;
    }
    std::vector<std::pair<std::uint32_t, double>> hits;
    // nanoflann compares squared distances, strictly below the bound: nudge it to include it.
    t.tree.radiusSearch(q.data(), std::nextafter(radius * radius, HUGE_VAL), hits,
                        nanoflann::SearchParams(32, 0, false));
    for (const auto& [i, d2] : hits) {
        const double d = std::sqrt(d2);
        if (d <= radius) found.emplace_back(t.adaptor.members[i], d);
    }
    std::sort(found.begin(), found.end(), nearer);
    return found;
}

}  // namespace floorscan::eval
