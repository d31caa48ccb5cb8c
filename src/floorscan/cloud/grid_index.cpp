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
    const std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed = sorted_by_cell(positions);
    reserve_huge(order_, keyed.size());
    order_.resize(keyed.size());
    for (std::size_t k = 0; k < keyed.size();) {
        std::size_t end = k;
        while (end < keyed.size() && keyed[end].first == keyed[k].first) {
            order_[end] = keyed[end].second;
            ++end;
        }
        const Cell3 c = cell_of(positions[keyed[k].second]);
        keys_.push_back(key(c.x, c.y, c.z));
        start_.push_back(static_cast<std::uint32_t>(k));
        coords_.push_back(c);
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

std::vector<std::pair<std::uint64_t, std::uint32_t>> GridIndex::sorted_by_cell(
    const std::vector<Vec3f>& positions) const {
    std::vector<Cell3> cells(positions.size());
    const long n = static_cast<long>(positions.size());
#pragma omp parallel for schedule(static)
    for (long i = 0; i < n; ++i) {
        cells[static_cast<std::size_t>(i)] = cell_of(positions[static_cast<std::size_t>(i)]);
    }
    // The cells' coordinates packed densely above their minima keep key()'s order (x, then y,
    // then z) in fewer bits: a stable radix sort of (packed key, index) in a few passes gives
    // what sorting the pairs by (key, index) gives, several times faster than std::sort.
    Cell3 lo{0, 0, 0}, hi{0, 0, 0};
    if (!cells.empty()) lo = hi = cells.front();
    for (const Cell3& c : cells) {
        lo = {std::min(lo.x, c.x), std::min(lo.y, c.y), std::min(lo.z, c.z)};
        hi = {std::max(hi.x, c.x), std::max(hi.y, c.y), std::max(hi.z, c.z)};
    }
    auto bits = [](int low, int high) {
        const auto span = static_cast<std::uint64_t>(static_cast<std::int64_t>(high) - low);
        int b = 0;
        while (b < 33 && (std::uint64_t{1} << b) <= span) ++b;
        return b;
    };
    // 21 bits an axis at most (wider spans wrap as key() wraps them).
    const int by = std::min(21, bits(lo.y, hi.y)), bz = std::min(21, bits(lo.z, hi.z));
    const int total = std::min(21, bits(lo.x, hi.x)) + by + bz;
    std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed, spare;
    reserve_huge(keyed, positions.size());
    keyed.resize(positions.size());
    for (std::size_t i = 0; i < cells.size(); ++i) {
        const Cell3& c = cells[i];
        constexpr std::uint64_t kPart = 0x1FFFFF;
        const auto x = static_cast<std::uint64_t>(static_cast<std::int64_t>(c.x) - lo.x) & kPart;
        const auto y = static_cast<std::uint64_t>(static_cast<std::int64_t>(c.y) - lo.y) & kPart;
        const auto z = static_cast<std::uint64_t>(static_cast<std::int64_t>(c.z) - lo.z) & kPart;
        keyed[i] = {(x << (by + bz)) | (y << bz) | z, static_cast<std::uint32_t>(i)};
    }
    reserve_huge(spare, keyed.size());
    spare.resize(keyed.size());
    constexpr int kDigit = 11;
    std::vector<std::size_t> count(std::size_t{1} << kDigit);
    for (int shift = 0; shift < total; shift += kDigit) {
        std::fill(count.begin(), count.end(), 0);
        const std::uint64_t mask = (std::uint64_t{1} << kDigit) - 1;
        for (const auto& e : keyed) ++count[(e.first >> shift) & mask];
        std::size_t at = 0;
        for (auto& c : count) {
            const std::size_t here = c;
            c = at;
            at += here;
        }
        for (const auto& e : keyed) spare[count[(e.first >> shift) & mask]++] = e;
        keyed.swap(spare);
    }
    return keyed;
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
