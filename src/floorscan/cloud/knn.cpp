#include "floorscan/cloud/knn.h"

#include <algorithm>
#include <limits>
#include <nanoflann.hpp>

#include "floorscan/core/error.h"

namespace floorscan::cloud {

namespace {

struct Adaptor {
    const std::vector<Vec3f>* points;
    std::size_t kdtree_get_point_count() const { return points->size(); }
    float kdtree_get_pt(std::size_t i, std::size_t dim) const { return (*points)[i][dim]; }
    template <class Box>
    bool kdtree_get_bbox(Box&) const {
        return false;
    }
};

using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, Adaptor>,
                                                 Adaptor, 3, std::uint32_t>;

// Collects radius hits straight into Neighbor records (nanoflann's result-set interface).
class RadiusSet {
public:
    RadiusSet(float radius_sq, std::vector<Neighbor>& out) : radius_sq_(radius_sq), out_(out) {}
    void init() { out_.clear(); }
    std::size_t size() const { return out_.size(); }
    bool full() const { return true; }
    bool addPoint(float dist, std::uint32_t index) {
        if (dist < radius_sq_) out_.push_back({index, dist});
        return true;
    }
    float worstDist() const { return radius_sq_; }

private:
    float radius_sq_;
    std::vector<Neighbor>& out_;
};

}  // namespace

struct KdTree::Impl {
    Impl(const std::vector<Vec3f>& pts, int leaf)
        : adaptor{&pts}, tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(leaf)) {}
    Adaptor adaptor;
    Tree tree;
};

KdTree::KdTree(const std::vector<Vec3f>& points, int leaf_size) {
    if (points.size() >= std::numeric_limits<std::uint32_t>::max()) {
        throw ProcessingError("cloud", "", "", "too many points for the KD-tree (2^32)");
    }
    impl_ = std::make_unique<Impl>(points, std::max(1, leaf_size));
}

KdTree::~KdTree() = default;
KdTree::KdTree(KdTree&&) noexcept = default;
KdTree& KdTree::operator=(KdTree&&) noexcept = default;

std::size_t KdTree::size() const { return impl_->adaptor.points->size(); }
const std::vector<Vec3f>& KdTree::points() const { return *impl_->adaptor.points; }

void KdTree::knn(const Vec3f& query, std::size_t k, std::vector<Neighbor>& out) const {
    out.clear();
    k = std::min(k, size());
    if (k == 0) return;
    thread_local std::vector<std::uint32_t> indices;
    thread_local std::vector<float> dists;
    indices.resize(k);
    dists.resize(k);
    std::size_t found = impl_->tree.knnSearch(query.data(), k, indices.data(), dists.data());
    out.resize(found);
    for (std::size_t i = 0; i < found; ++i) out[i] = {indices[i], dists[i]};
}

std::vector<Neighbor> KdTree::knn(const Vec3f& query, std::size_t k) const {
    std::vector<Neighbor> out;
    knn(query, k, out);
    return out;
}

void KdTree::radius(const Vec3f& query, float radius, std::vector<Neighbor>& out,
                    bool sorted) const {
    out.clear();
    if (size() == 0 || !(radius > 0)) return;
    RadiusSet set(radius * radius, out);
    impl_->tree.findNeighbors(set, query.data(), nanoflann::SearchParams(32, 0, false));
    if (sorted) {
        std::sort(out.begin(), out.end(), [](const Neighbor& a, const Neighbor& b) {
            return a.distance_sq < b.distance_sq ||
                   (a.distance_sq == b.distance_sq && a.index < b.index);
        });
    }
}

std::vector<Neighbor> KdTree::radius(const Vec3f& query, float radius) const {
    std::vector<Neighbor> out;
    this->radius(query, radius, out, true);
    return out;
}

}  // namespace floorscan::cloud
