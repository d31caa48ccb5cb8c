#include "floorscan/cloud/outliers.h"

#include <array>
#include <cmath>
#include <cstdint>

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

// Point counts per cell key in a flat open-addressing table (a node-based map was most of this
// step's time). The keys' top bit is never set (3 x 21 bits), so ~0 marks an empty entry.
class CellCounts {
public:
    static constexpr std::uint64_t kEmpty = ~std::uint64_t{0};
    CellCounts() : keys_(1024, kEmpty), counts_(1024, 0), mask_(1023) {}
    void add(std::uint64_t k) {
        std::size_t h = probe(k);
        if (keys_[h] == kEmpty) {
            keys_[h] = k;
            if (++size_ * 2 > keys_.size()) {
                grow();
                h = probe(k);
            }
        }
        ++counts_[h];
    }
    int count(std::uint64_t k) const {
        std::size_t h = probe(k);
        return keys_[h] == kEmpty ? 0 : counts_[h];
    }
    // The verdict of every cell, once: the counts of its 3x3x3 block, less the point itself.
    // Neighbour keys are formed part by part modulo 2^21, as key() forms them from coordinates.
    void decide(int min_neighbors) {
        inlier_.assign(keys_.size(), 0);
        const long entries = static_cast<long>(keys_.size());
#pragma omp parallel for schedule(static)
        for (long el = 0; el < entries; ++el) {
            const auto e = static_cast<std::size_t>(el);
            const std::uint64_t k = keys_[e];
            if (k == kEmpty) continue;
            const std::uint64_t px = (k >> 42) & kPart, py = (k >> 21) & kPart, pz = k & kPart;
            int total = -1;
            for (int dx = -1; dx <= 1; ++dx) {
                for (int dy = -1; dy <= 1; ++dy) {
                    for (int dz = -1; dz <= 1; ++dz) {
                        total += count((((px + dx) & kPart) << 42) | (((py + dy) & kPart) << 21) |
                                       ((pz + dz) & kPart));
                    }
                }
            }
            inlier_[e] = total >= min_neighbors;
        }
    }
    bool inlier(std::uint64_t k) const { return inlier_[probe(k)] != 0; }

private:
    static std::size_t hash(std::uint64_t k) {
        k ^= k >> 33;
        k *= 0xFF51AFD7ED558CCDull;
        k ^= k >> 33;
        return static_cast<std::size_t>(k);
    }
    std::size_t probe(std::uint64_t k) const {
        std::size_t h = hash(k) & mask_;
        while (keys_[h] != kEmpty && keys_[h] != k) h = (h + 1) & mask_;
        return h;
    }
    void grow() {
        std::vector<std::uint64_t> keys(keys_.size() * 2, kEmpty);
        std::vector<int> counts(keys.size(), 0);
        const std::size_t mask = keys.size() - 1;
        for (std::size_t i = 0; i < keys_.size(); ++i) {
            if (keys_[i] == kEmpty) continue;
            std::size_t h = hash(keys_[i]) & mask;
            while (keys[h] != kEmpty) h = (h + 1) & mask;
            keys[h] = keys_[i];
            counts[h] = counts_[i];
        }
        keys_.swap(keys);
        counts_.swap(counts);
        mask_ = mask;
    }
    static constexpr std::uint64_t kPart = 0x1FFFFF;
    std::vector<std::uint64_t> keys_;
    std::vector<int> counts_;
    std::vector<std::uint8_t> inlier_;
    std::size_t mask_;
    std::size_t size_ = 0;
};
}  // namespace

std::vector<std::size_t> inlier_indices(const PointCloud& cloud, const OutlierOptions& options) {
    options.validate();
    const double inv = 1.0 / options.cell;
    const long n = static_cast<long>(cloud.size());
    std::vector<std::array<std::int64_t, 3>> cells(cloud.size());
#pragma omp parallel for schedule(static)
    for (long i = 0; i < n; ++i) {
        const Vec3f& p = cloud.positions[static_cast<std::size_t>(i)];
        cells[static_cast<std::size_t>(i)] = {static_cast<std::int64_t>(std::floor(p.x() * inv)),
                                              static_cast<std::int64_t>(std::floor(p.y() * inv)),
                                              static_cast<std::int64_t>(std::floor(p.z() * inv))};
    }
    CellCounts counts;
    for (const auto& c : cells) counts.add(key(c[0], c[1], c[2]));
    counts.decide(options.min_neighbors);
    // Read-only lookups from here on, in parallel.
    std::vector<std::uint8_t> inlier(cloud.size(), 0);
#pragma omp parallel for schedule(static)
    for (long i = 0; i < n; ++i) {
        const auto& c = cells[static_cast<std::size_t>(i)];
        inlier[static_cast<std::size_t>(i)] = counts.inlier(key(c[0], c[1], c[2]));
    }
    std::vector<std::size_t> out;
    out.reserve(cloud.size());
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        if (inlier[i]) out.push_back(i);
    }
    return out;
}

}  // namespace floorscan::cloud
