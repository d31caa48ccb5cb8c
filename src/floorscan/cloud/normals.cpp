#include "floorscan/cloud/normals.h"

#include <Eigen/Eigenvalues>

#include "floorscan/cloud/grid_index.h"
#include "floorscan/core/error.h"

namespace floorscan::cloud {

void NormalOptions::validate() const {
    if (!(radius > 0 && radius < 1)) {
        throw UsageError("normals", "", "", "radius must be in (0, 1) m");
    }
    if (min_neighbors < 3) throw UsageError("normals", "", "", "min_neighbors must be >= 3");
}

void estimate_normals(PointCloud& cloud, const NormalOptions& options) {
    options.validate();
    const auto& positions = cloud.positions;
    const float radius = static_cast<float>(options.radius);
    GridIndex index(positions, radius);
    cloud.normals.assign(positions.size(), Vec3f::Zero());
    const long n = static_cast<long>(positions.size());
#pragma omp parallel for schedule(dynamic, 4096)
    for (long i = 0; i < n; ++i) {
        const Vec3f& p = positions[i];
        Eigen::Vector3d sum = Eigen::Vector3d::Zero();
        Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
        int count = 0;
        // All neighbours: a capped subset would come from the first cells visited, one side of
        // the query, and tilt the fit where two surfaces are close (doubled walls).
        index.for_each_within(p, radius, [&](std::uint32_t j) {
            Eigen::Vector3d q = (positions[j] - p).cast<double>();
            sum += q;
            outer += q * q.transpose();
            ++count;
        });
        if (count < options.min_neighbors) continue;
        Eigen::Vector3d mean = sum / count;
        Eigen::Matrix3d cov = outer / count - mean * mean.transpose();
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
        solver.computeDirect(cov);
        cloud.normals[i] = solver.eigenvectors().col(0).cast<float>().normalized();
    }
}

}  // namespace floorscan::cloud
