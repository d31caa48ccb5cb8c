#include "floorscan/cloud/normals.h"

#include <Eigen/Eigenvalues>

#include "floorscan/cloud/grid_index.h"
#include "floorscan/cloud/knn.h"
#include "floorscan/core/error.h"

namespace floorscan::cloud {

void NormalOptions::validate() const {
    if (!(radius > 0 && radius < 1)) {
        throw UsageError("normals", "", "", "radius must be in (0, 1) m");
    }
    if (min_neighbors < 3) throw UsageError("normals", "", "", "min_neighbors must be >= 3");
    if (!(sparse_radius >= radius) || sparse_k < min_neighbors) {
        throw UsageError("normals", "", "", "need sparse_radius >= radius and sparse_k >= min_neighbors");
    }
}

namespace {

struct Moments {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
    int count = 0;
    void add(const Eigen::Vector3d& q) {
        sum += q;
        outer += q * q.transpose();
        ++count;
    }
    Vec3f normal() const {
        Eigen::Vector3d mean = sum / count;
        Eigen::Matrix3d cov = outer / count - mean * mean.transpose();
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
        solver.computeDirect(cov);
        return solver.eigenvectors().col(0).cast<float>().normalized();
    }
};

}  // namespace

void estimate_normals(PointCloud& cloud, const NormalOptions& options) {
    options.validate();
    const auto& positions = cloud.positions;
    const float radius = static_cast<float>(options.radius);
    GridIndex index(positions, radius);
    cloud.normals.assign(positions.size(), Vec3f::Zero());
    std::vector<std::uint8_t> sparse(positions.size(), 0);
    const long n = static_cast<long>(positions.size());
    long sparse_count = 0;
#pragma omp parallel for schedule(dynamic, 4096) reduction(+ : sparse_count)
    for (long i = 0; i < n; ++i) {
        const Vec3f& p = positions[i];
        Moments m;
        // All neighbours: a capped subset would come from the first cells visited, one side of
        // the query, and tilt the fit where two surfaces are close (doubled walls).
        index.for_each_within(p, radius, [&](std::uint32_t j) { m.add((positions[j] - p).cast<double>()); });
        if (m.count < options.min_neighbors) {
            sparse[i] = 1;
            ++sparse_count;
            continue;
        }
        cloud.normals[i] = m.normal();
    }
    if (sparse_count == 0) return;
    // Sparse regions (far from the sensor, scan-line patterns): the k nearest within a larger
    // radius instead.
    KdTree tree(positions);
    const float max_d2 = static_cast<float>(options.sparse_radius * options.sparse_radius);
#pragma omp parallel
    {
        std::vector<Neighbor> found;
#pragma omp for schedule(dynamic, 1024)
        for (long i = 0; i < n; ++i) {
            if (!sparse[i]) continue;
            tree.knn(positions[i], static_cast<std::size_t>(options.sparse_k), found);
            Moments m;
            for (const auto& nb : found) {
                if (nb.distance_sq <= max_d2) m.add((positions[nb.index] - positions[i]).cast<double>());
            }
            if (m.count >= options.min_neighbors) cloud.normals[i] = m.normal();
        }
    }
}

}  // namespace floorscan::cloud
