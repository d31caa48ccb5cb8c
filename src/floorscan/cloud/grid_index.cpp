#include "floorscan/cloud/grid_index.h"

#include <algorithm>
#include <cmath>

namespace floorscan::cloud {

GridIndex::GridIndex(const std::vector<Vec3f>& positions, float cell_size)
    : positions_(positions), cell_(cell_size) {
    std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed(positions.size());
    for (std::size_t i = 0; i < positions.size(); ++i) {
        auto c = cell_of(positions[i]);
        keyed[i] = {key(c.x, c.y, c.z), static_cast<std::uint32_t>(i)};
    }
    std::sort(keyed.begin(), keyed.end());
    order_.resize(keyed.size());
    cells_.reserve(keyed.size() / 4 + 1);
    for (std::size_t k = 0; k < keyed.size();) {
        std::size_t end = k;
        while (end < keyed.size() && keyed[end].first == keyed[k].first) {
            order_[end] = keyed[end].second;
            ++end;
        }
        cells_.emplace(keyed[k].first, std::make_pair(static_cast<std::uint32_t>(k),
                                                      static_cast<std::uint32_t>(end)));
        k = end;
    }
}

GridIndex::Cell3 GridIndex::cell_of(const Vec3f& p) const {
    return {static_cast<int>(std::floor(p.x() / cell_)), static_cast<int>(std::floor(p.y() / cell_)),
            static_cast<int>(std::floor(p.z() / cell_))};
}

std::uint64_t GridIndex::key(int x, int y, int z) {
    // 21 bits per axis: +-1e6 cells, i.e. +-10 km at 1 cm cells.
    auto part = [](int v) { return static_cast<std::uint64_t>(v + (1 << 20)) & 0x1FFFFF; };
    return (part(x) << 42) | (part(y) << 21) | part(z);
}

}  // namespace floorscan::cloud
