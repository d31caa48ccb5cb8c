#include "floorscan/cloud/outliers.h"

#include <array>
#include <cmath>
#include <unordered_map>

#include "floorscan/core/error.h"

namespace floorscan::cloud {

void OutlierOptions::validate() const {
    if (!(cell > 0 && cell < 2)) throw UsageError("outliers", "", "", "cell must be in (0, 2) m");
    if (min_neighbors < 0) throw UsageError("outliers", "", "", "min_neighbors must be >= 0");
}

namespace {
std::uint64_t key(std::int64_t x, std::int64_t y, std::int64_t z) {
    auto part = [](std::int64_t v) { return static_cast<std::uint64_t>(v + (1 << 20)) & 0x1FFFFF; };
    return (part(x) << 42) | (part(y) << 21) | part(z);
}
}  // namespace

std::vector<std::size_t> inlier_indices(const PointCloud& cloud, const OutlierOptions& options) {
    options.validate();
    const double inv = 1.0 / options.cell;
    std::vector<std::array<std::int64_t, 3>> cells(cloud.size());
    std::unordered_map<std::uint64_t, int> counts;
    counts.reserve(cloud.size() / 8 + 1);
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        const Vec3f& p = cloud.positions[i];
        cells[i] = {static_cast<std::int64_t>(std::floor(p.x() * inv)),
                    static_cast<std::int64_t>(std::floor(p.y() * inv)),
                    static_cast<std::int64_t>(std::floor(p.z() * inv))};
        ++counts[key(cells[i][0], cells[i][1], cells[i][2])];
    }
    std::vector<std::size_t> out;
    out.reserve(cloud.size());
    std::unordered_map<std::uint64_t, bool> verdict;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        const auto& c = cells[i];
        std::uint64_t k = key(c[0], c[1], c[2]);
        auto it = verdict.find(k);
        if (it == verdict.end()) {
            int total = -1;  // not counting the point itself
            for (int dx = -1; dx <= 1; ++dx) {
                for (int dy = -1; dy <= 1; ++dy) {
                    for (int dz = -1; dz <= 1; ++dz) {
                        auto found = counts.find(key(c[0] + dx, c[1] + dy, c[2] + dz));
                        if (found != counts.end()) total += found->second;
                    }
                }
            }
            it = verdict.emplace(k, total >= options.min_neighbors).first;
        }
        if (it->second) out.push_back(i);
    }
    return out;
}

}  // namespace floorscan::cloud
