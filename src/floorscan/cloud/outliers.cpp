#include "floorscan/cloud/outliers.h"

#include "floorscan/cloud/grid_index.h"
#include "floorscan/core/error.h"

namespace floorscan::cloud {

void OutlierOptions::validate() const {
    if (!(radius > 0 && radius < 1)) throw UsageError("outliers", "", "", "radius must be in (0, 1) m");
    if (min_neighbors < 0) throw UsageError("outliers", "", "", "min_neighbors must be >= 0");
}

std::vector<std::size_t> inlier_indices(const PointCloud& cloud, const OutlierOptions& options) {
    options.validate();
    const auto& positions = cloud.positions;
    const float radius = static_cast<float>(options.radius);
    GridIndex index(positions, radius);
    std::vector<unsigned char> keep(positions.size(), 0);
    const long n = static_cast<long>(positions.size());
#pragma omp parallel for schedule(dynamic, 4096)
    for (long i = 0; i < n; ++i) {
        int count = -1;  // the point itself is visited too
        index.for_each_within(positions[i], radius, [&](std::uint32_t) { ++count; });
        keep[i] = count >= options.min_neighbors;
    }
    std::vector<std::size_t> out;
    out.reserve(positions.size());
    for (std::size_t i = 0; i < keep.size(); ++i) {
        if (keep[i]) out.push_back(i);
    }
    return out;
}

}  // namespace floorscan::cloud
