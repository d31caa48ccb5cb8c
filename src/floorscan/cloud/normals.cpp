#include "floorscan/cloud/normals.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "floorscan/cloud/grid_index.h"
#include "floorscan/cloud/knn.h"
#include "floorscan/core/error.h"
#include "floorscan/core/log.h"

namespace floorscan::cloud {

void NormalOptions::validate() const {
    if (!(radius > 0 && radius < 1)) {
        throw UsageError("normals", "", "", "radius must be in (0, 1) m");
    }
    if (min_neighbors < 3) throw UsageError("normals", "", "", "min_neighbors must be >= 3");
    if (!(share_cube >= 0 && share_cube <= radius)) {
        throw UsageError("normals", "", "", "share_cube must be in [0, radius] m");
    }
    if (lattice_k != 0 && lattice_k < min_neighbors) {
        throw UsageError("normals", "", "", "lattice_k must be 0 or >= min_neighbors");
    }
    if (!(sparse_radius >= radius) || sparse_k < min_neighbors) {
        throw UsageError("normals", "", "",
                         "need sparse_radius >= radius and sparse_k >= min_neighbors");
    }
}

namespace {

// Sums of the offsets q and of their products; the covariance is symmetric, so only its six
// distinct products are accumulated (the same values as the full outer product). T is double, or
// float lanes summed under a mask.
template <typename T>
struct ProductSums {
    T sx{}, sy{}, sz{};
    T xx{}, xy{}, xz{}, yy{}, yz{}, zz{};
    void add(T x, T y, T z) {
        sx += x;
        sy += y;
        sz += z;
        xx += x * x;
        xy += x * y;
        xz += x * z;
        yy += y * y;
        yz += y * z;
        zz += z * z;
    }
};

struct Moments : ProductSums<double> {
    int count = 0;
    void add(const Eigen::Vector3d& q) {
        ProductSums<double>::add(q.x(), q.y(), q.z());
        ++count;
    }
    Vec3f normal() const {
        Eigen::Vector3d mean = Eigen::Vector3d(sx, sy, sz) / count;
        Eigen::Matrix3d outer;
        outer << xx, xy, xz, xy, yy, yz, xz, yz, zz;
        Eigen::Matrix3d cov = outer / count - mean * mean.transpose();
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
        solver.computeDirect(cov);
        return solver.eigenvectors().col(0).cast<float>().normalized();
    }
};

// Four float lanes (GCC and clang vector extensions: SSE on x86-64 with no -march flag, NEON on
// ARM). The radius search of the dense points runs over every candidate of 27 cells, about three
// times as many as are hits, so summing the hits under a mask beats picking them out one by one.
using F4 = float __attribute__((vector_size(16)));
using I4 = std::int32_t __attribute__((vector_size(16)));

F4 load4(const float* p) {
    F4 v;
    std::memcpy(&v, p, sizeof v);
    return v;
}
F4 masked(F4 v, I4 mask) {
    I4 bits;
    std::memcpy(&bits, &v, sizeof bits);
    bits &= mask;
    std::memcpy(&v, &bits, sizeof v);
    return v;
}
double lanes(F4 v) {
    return (static_cast<double>(v[0]) + static_cast<double>(v[1])) +
           (static_cast<double>(v[2]) + static_cast<double>(v[3]));
}

// The moments of the candidates within sqrt(radius2) of p. Offsets from p are at most the
// radius (centimetres), so float sums of their products keep the plane's smallest eigenvalue
// (sub-millimetre noise) far above their rounding.
Moments masked_moments(const float* x, const float* y, const float* z, std::size_t padded,
                       const Vec3f& p, float radius2) {
    const F4 px = F4{} + p.x(), py = F4{} + p.y(), pz = F4{} + p.z(), r2 = F4{} + radius2;
    ProductSums<F4> s;
    I4 count{};
    for (std::size_t k = 0; k < padded; k += 4) {
        F4 dx = load4(x + k) - px, dy = load4(y + k) - py, dz = load4(z + k) - pz;
        // Summed as Eigen's squaredNorm sums three terms: the same hits as
        // GridIndex::for_each_within.
        const I4 in = dx * dx + (dy * dy + dz * dz) <= r2;
        dx = masked(dx, in);
        dy = masked(dy, in);
        dz = masked(dz, in);
        count -= in;
        s.add(dx, dy, dz);
    }
    Moments m;
    m.sx = lanes(s.sx);
    m.sy = lanes(s.sy);
    m.sz = lanes(s.sz);
    m.xx = lanes(s.xx);
    m.xy = lanes(s.xy);
    m.xz = lanes(s.xz);
    m.yy = lanes(s.yy);
    m.yz = lanes(s.yz);
    m.zz = lanes(s.zz);
    m.count = count[0] + count[1] + count[2] + count[3];
    return m;
}

// The points of the 27 cells around one cell as separate coordinate arrays, so that the distance
// test runs over contiguous memory, padded to a multiple of four.
struct Candidates {
    std::vector<float> x, y, z;
    void gather(const GridIndex& index, std::uint32_t cell, const std::vector<Vec3f>& positions) {
        x.clear();
        y.clear();
        z.clear();
        int cx, cy, cz;
        index.cell_coords(cell, cx, cy, cz);
        for (int dx = -1; dx <= 1; ++dx) {
            for (int dy = -1; dy <= 1; ++dy) {
                for (int dz = -1; dz <= 1; ++dz) {
                    std::uint32_t other = index.find(cx + dx, cy + dy, cz + dz);
                    if (other == GridIndex::kNoCell) continue;
                    for (const std::uint32_t* j = index.cell_begin(other);
                         j != index.cell_end(other); ++j) {
                        const Vec3f& q = positions[*j];
                        x.push_back(q.x());
                        y.push_back(q.y());
                        z.push_back(q.z());
                    }
                }
            }
        }
        // To whole lanes of four with NaN, which is within no radius.
        const float nan = std::numeric_limits<float>::quiet_NaN();
        while (x.size() % 4 != 0) {
            x.push_back(nan);
            y.push_back(nan);
            z.push_back(nan);
        }
    }
};

// The points of one grid cell grouped by the share cube they fall in (each point alone when the
// cube size is 0), in the order of the cell's points.
class ShareGroups {
public:
    struct Members {
        const std::uint32_t* first;
        const std::uint32_t* last;
        const std::uint32_t* begin() const { return first; }
        const std::uint32_t* end() const { return last; }
        std::size_t size() const { return static_cast<std::size_t>(last - first); }
    };

    void form(const GridIndex& index, std::uint32_t cell, const std::vector<Vec3f>& positions,
              float cube) {
        const std::uint32_t* first = index.cell_begin(cell);
        const std::uint32_t* last = index.cell_end(cell);
        order_.assign(first, last);
        starts_.clear();
        if (cube > 0) {
            keys_.clear();
            for (std::uint32_t i : order_) {
                const Vec3f& p = positions[i];
                keys_.push_back({key(p.x(), cube), key(p.y(), cube), key(p.z(), cube)});
            }
            idx_.resize(order_.size());
            for (std::size_t k = 0; k < idx_.size(); ++k) idx_[k] = k;
            std::stable_sort(idx_.begin(), idx_.end(),
                             [&](std::size_t a, std::size_t b) { return keys_[a] < keys_[b]; });
            sorted_.clear();
            for (std::size_t k = 0; k < idx_.size(); ++k) {
                if (k == 0 || keys_[idx_[k]] != keys_[idx_[k - 1]]) starts_.push_back(k);
                sorted_.push_back(order_[idx_[k]]);
            }
            order_.swap(sorted_);
        } else {
            for (std::size_t k = 0; k < order_.size(); ++k) starts_.push_back(k);
        }
        starts_.push_back(order_.size());
    }
    std::size_t count() const { return starts_.size() - 1; }
    Members members(std::size_t g) const {
        return {order_.data() + starts_[g], order_.data() + starts_[g + 1]};
    }
    // The mean of the group (the point itself for a group of one).
    Vec3f centre(std::size_t g, const std::vector<Vec3f>& positions) const {
        if (starts_[g + 1] - starts_[g] == 1) return positions[order_[starts_[g]]];
        Eigen::Vector3d sum = Eigen::Vector3d::Zero();
        for (std::size_t k = starts_[g]; k < starts_[g + 1]; ++k) {
            sum += positions[order_[k]].cast<double>();
        }
        return (sum / static_cast<double>(starts_[g + 1] - starts_[g])).cast<float>();
    }

private:
    static int key(float v, float cube) { return static_cast<int>(std::floor(v / cube)); }
    std::vector<std::uint32_t> order_, sorted_;
    std::vector<std::array<int, 3>> keys_;
    std::vector<std::size_t> idx_, starts_;
};

}  // namespace

namespace {

// Whether the sparse points lie on a lattice: at 2000 of them spread evenly, over half of the
// nearest-neighbour distances within 2 % of their median (voxel centres: the axis neighbours;
// irregular samples spread their distances continuously, a few per cent in any 4 % window).
bool on_lattice(const KdTree& tree, const std::vector<std::uint8_t>& sparse) {
    std::vector<std::size_t> picked;
    for (std::size_t i = 0; i < sparse.size(); ++i) {
        if (sparse[i]) picked.push_back(i);
    }
    const std::size_t stride = std::max<std::size_t>(1, picked.size() / 2000);
    std::vector<float> d;
    std::vector<Neighbor> nn;
    for (std::size_t j = 0; j < picked.size(); j += stride) {
        tree.knn(tree.points()[picked[j]], 2, nn);
        if (nn.size() == 2 && nn[1].distance_sq > 0) d.push_back(std::sqrt(nn[1].distance_sq));
    }
    if (d.size() < 100) return false;
    std::vector<float> sorted = d;
    std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
    const float median = sorted[sorted.size() / 2];
    const auto near = std::count_if(
        d.begin(), d.end(), [&](float v) { return std::abs(v - median) <= 0.02f * median; });
    return 2 * near > static_cast<long>(d.size());
}

}  // namespace

void estimate_normals(PointCloud& cloud, const NormalOptions& options) {
    options.validate();
    const auto& positions = cloud.positions;
    const float radius = static_cast<float>(options.radius);
    const float radius2 = radius * radius;
    GridIndex index(positions, radius);
    cloud.normals.assign(positions.size(), Vec3f::Zero());
    std::vector<std::uint8_t> sparse(positions.size(), 0);
    const long n = static_cast<long>(positions.size());
    const long cells = static_cast<long>(index.cells());
    long sparse_count = 0;
    const float share = static_cast<float>(options.share_cube);
    // Cell by cell: the queries of a cell share their candidates.
#pragma omp parallel reduction(+ : sparse_count)
    {
        Candidates cand;
        ShareGroups groups;
#pragma omp for schedule(dynamic, 16)
        for (long c = 0; c < cells; ++c) {
            const auto cell = static_cast<std::uint32_t>(c);
            cand.gather(index, cell, positions);
            groups.form(index, cell, positions, share);
            for (std::size_t g = 0; g < groups.count(); ++g) {
                // All neighbours: a capped subset would come from the first cells visited, one
                // side of the query, and tilt the fit where two surfaces are close (doubled walls).
                const Moments mom =
                    masked_moments(cand.x.data(), cand.y.data(), cand.z.data(), cand.x.size(),
                                   groups.centre(g, positions), radius2);
                const auto members = groups.members(g);
                if (mom.count < options.min_neighbors) {
                    for (std::uint32_t i : members) sparse[i] = 1;
                    sparse_count += static_cast<long>(members.size());
                    continue;
                }
                const Vec3f normal = mom.normal();
                for (std::uint32_t i : members) cloud.normals[i] = normal;
            }
        }
    }
    if (sparse_count == 0) return;
    // Sparse regions (far from the sensor, scan-line patterns): the k nearest within a larger
    // radius instead.
    KdTree tree(positions);
    const int k =
        options.lattice_k > 0 && on_lattice(tree, sparse) ? options.lattice_k : options.sparse_k;
    log::verbose(log::str("normals: ", sparse_count, " of ", n, " points have fewer than ",
                          options.min_neighbors, " neighbours within ", options.radius,
                          " m; their ", k, " nearest are used"));
    const float max_d2 = static_cast<float>(options.sparse_radius * options.sparse_radius);
#pragma omp parallel
    {
        std::vector<Neighbor> found;
#pragma omp for schedule(dynamic, 1024)
        for (long i = 0; i < n; ++i) {
            if (!sparse[i]) continue;
            tree.knn(positions[i], static_cast<std::size_t>(k), found);
            Moments m;
            for (const auto& nb : found) {
                if (nb.distance_sq <= max_d2)
                    m.add((positions[nb.index] - positions[i]).cast<double>());
            }
            if (m.count >= options.min_neighbors) cloud.normals[i] = m.normal();
        }
    }
}

}  // namespace floorscan::cloud
