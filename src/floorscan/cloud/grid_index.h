#pragma once

#include <cstdint>
#include <unordered_map>
#include <vector>

#include "floorscan/core/point_cloud.h"

namespace floorscan::cloud {

// A uniform hash grid over 3D points for fixed-radius neighbour queries. For the radii the plan
// pipeline uses (a few voxel sizes) visiting the 27 cells around a query is cheaper than a
// KD-tree walk and needs no balancing.
class GridIndex {
public:
    GridIndex(const std::vector<Vec3f>& positions, float cell_size);

    // Calls visit(index) for every point within `radius` (<= cell size) of `query`.
    template <typename Visit>
    void for_each_within(const Vec3f& query, float radius, Visit&& visit) const {
        const float radius2 = radius * radius;
        const auto [cx, cy, cz] = cell_of(query);
        for (int dx = -1; dx <= 1; ++dx) {
            for (int dy = -1; dy <= 1; ++dy) {
                for (int dz = -1; dz <= 1; ++dz) {
                    auto it = cells_.find(key(cx + dx, cy + dy, cz + dz));
                    if (it == cells_.end()) continue;
                    for (std::uint32_t k = it->second.first; k < it->second.second; ++k) {
                        std::uint32_t i = order_[k];
                        if ((positions_[i] - query).squaredNorm() <= radius2) visit(i);
                    }
                }
            }
        }
    }

    float cell_size() const { return cell_; }

private:
    struct Cell3 {
        int x, y, z;
    };
    Cell3 cell_of(const Vec3f& p) const;
    static std::uint64_t key(int x, int y, int z);

    const std::vector<Vec3f>& positions_;
    float cell_;
    std::vector<std::uint32_t> order_;  // point indices sorted by cell
    std::unordered_map<std::uint64_t, std::pair<std::uint32_t, std::uint32_t>> cells_;
};

}  // namespace floorscan::cloud
