#include "floorscan/cloud/grid_index.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "floorscan/core/error.h"
#include "floorscan/core/memory.h"

namespace floorscan::cloud {

namespace {
std::uint64_t mix(std::uint64_t k) {
    k ^= k >> 33;
    k *= 0xFF51AFD7ED558CCDull;
    k ^= k >> 33;
    return k;
}
}  // namespace

GridIndex::GridIndex(const std::vector<Vec3f>& positions, float cell_size)
    : positions_(positions), cell_(cell_size) {
    if (positions.size() >= std::numeric_limits<std::uint32_t>::max()) {
        throw ProcessingError("cloud", "", "", "too many points for the grid index (2^32)");
    }
    std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed;
    reserve_huge(keyed, positions.size());
    for (std::size_t i = 0; i < positions.size(); ++i) {
        auto c = cell_of(positions[i]);
        keyed.emplace_back(key(c.x, c.y, c.z), static_cast<std::uint32_t>(i));
    }
    std::sort(keyed.begin(), keyed.end());
    reserve_huge(order_, keyed.size());
    order_.resize(keyed.size());
    for (std::size_t k = 0; k < keyed.size();) {
        std::size_t end = k;
        while (end < keyed.size() && keyed[end].first == keyed[k].first) {
            order_[end] = keyed[end].second;
            ++end;
        }
        keys_.push_back(keyed[k].first);
        start_.push_back(static_cast<std::uint32_t>(k));
        coords_.push_back(cell_of(positions[keyed[k].second]));
        k = end;
    }
    start_.push_back(static_cast<std::uint32_t>(keyed.size()));
    std::size_t size = 16;
    while (size < 2 * keys_.size()) size *= 2;
    table_.assign(size, kNoCell);
    mask_ = size - 1;
    for (std::uint32_t c = 0; c < keys_.size(); ++c) {
        std::uint64_t h = mix(keys_[c]) & mask_;
        while (table_[h] != kNoCell) h = (h + 1) & mask_;
        table_[h] = c;
    }
}

std::uint32_t GridIndex::find(int x, int y, int z) const {
    const std::uint64_t k = key(x, y, z);
    std::uint64_t h = mix(k) & mask_;
    while (true) {
        std::uint32_t c = table_[h];
        if (c == kNoCell || keys_[c] == k) return c;
        h = (h + 1) & mask_;
    }
}

void GridIndex::cell_coords(std::uint32_t cell, int& x, int& y, int& z) const {
    x = coords_[cell].x;
    y = coords_[cell].y;
    z = coords_[cell].z;
}

GridIndex::Cell3 GridIndex::cell_of(const Vec3f& p) const {
    return {static_cast<int>(std::floor(p.x() / cell_)),
            static_cast<int>(std::floor(p.y() / cell_)),
            static_cast<int>(std::floor(p.z() / cell_))};
}

std::uint64_t GridIndex::key(int x, int y, int z) {
    // 21 bits per axis: +-1e6 cells, i.e. +-10 km at 1 cm cells.
    auto part = [](int v) { return static_cast<std::uint64_t>(v + (1 << 20)) & 0x1FFFFF; };
    return (part(x) << 42) | (part(y) << 21) | part(z);
}

}  // namespace floorscan::cloud
