#include "floorscan/cloud/voxel.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "floorscan/core/error.h"
#include "floorscan/core/memory.h"

namespace floorscan::cloud {

namespace {
constexpr std::uint32_t kEmpty = std::numeric_limits<std::uint32_t>::max();

std::size_t hash_key(std::int64_t x, std::int64_t y, std::int64_t z) {
    auto h = static_cast<std::uint64_t>(x) * 0x9E3779B97F4A7C15ull;
    h ^= static_cast<std::uint64_t>(y) * 0xC2B2AE3D27D4EB4Full + (h << 6) + (h >> 2);
    h ^= static_cast<std::uint64_t>(z) * 0x165667B19E3779F9ull + (h << 6) + (h >> 2);
    return static_cast<std::size_t>(h ^ (h >> 29));
}

// A table entry: the slot in the low 32 bits, the hash's high 32 bits above it.
constexpr std::uint64_t kEmptyEntry = ~std::uint64_t{0};
constexpr std::uint64_t kTagMask = 0xFFFFFFFF00000000ull;
std::uint64_t entry(std::size_t hash, std::uint32_t slot) {
    return (static_cast<std::uint64_t>(hash) & kTagMask) | slot;
}
}  // namespace

VoxelGrid::VoxelGrid(double voxel, unsigned shards) : voxel_(voxel), inv_(1.0 / voxel) {
    if (!(voxel > 0) || !std::isfinite(voxel)) {
        throw UsageError("cloud", "", "", "voxel size must be positive and finite");
    }
    shards_.resize(std::max(1u, shards));
}

std::size_t VoxelGrid::voxels() const {
    std::size_t n = 0;
    for (const Shard& shard : shards_) n += shard.voxels();
    return n;
}

VoxelGrid::Shard::Shard() {
    table_.assign(1024, kEmptyEntry);
    mask_ = table_.size() - 1;
}

void VoxelGrid::Shard::grow() {
    // Huge pages before the first touch: faulting tens of MB in 4 KiB pages costs more than
    // filling them.
    std::vector<std::uint64_t> table;
    reserve_huge(table, table_.size() * 2);
    table.assign(table_.size() * 2, kEmptyEntry);
    std::size_t mask = table.size() - 1;
    for (std::uint32_t s = 0; s < voxels_; ++s) {
        const Key& k = acc(s).key;
        std::size_t hash = hash_key(k.x, k.y, k.z);
        std::size_t h = hash & mask;
        while (table[h] != kEmptyEntry) h = (h + 1) & mask;
        table[h] = entry(hash, s);
    }
    table_.swap(table);
    mask_ = mask;
}

std::uint32_t VoxelGrid::Shard::slot_for(const Key& key, std::size_t hash, std::uint64_t ordinal) {
    std::size_t h = hash & mask_;
    const std::uint64_t tag = entry(hash, 0);
    while (true) {
        const std::uint64_t e = table_[h];
        if (e == kEmptyEntry) break;
        // The hash's high bits, kept beside the slot, spare most reads of accumulators that
        // would miss.
        if ((e & kTagMask) == tag) {
            const auto s = static_cast<std::uint32_t>(e);
            if (acc(s).key == key) return s;
        }
        h = (h + 1) & mask_;
    }
    if (voxels_ >= kEmpty - 1) {
        throw ProcessingError("cloud", "", "", "too many occupied voxels (2^32)");
    }
    auto s = static_cast<std::uint32_t>(voxels_);
    table_[h] = entry(hash, s);
    if ((s >> kBlockBits) == blocks_.size()) {
        // Left uninitialised (each accumulator is written when its voxel is first occupied),
        // so that huge pages can be advised before the first touch.
        constexpr std::size_t kBlock = std::size_t{1} << kBlockBits;
        blocks_.emplace_back(new Accum[kBlock]);
        advise_huge_pages(blocks_.back().get(), kBlock * sizeof(Accum));
    }
    acc(s) = Accum{key, 0, Vec3d::Zero(), ordinal, {0, 0, 0}};
    ++voxels_;
    if (normals) normal_sum.emplace_back(Vec3f::Zero());
    if (intensities) intensity_sum.push_back(0.0);
    if (voxels_ * 2 > table_.size()) grow();
    return s;
}

void VoxelGrid::add(const PointCloud& cloud) {
    for (unsigned s = 0; s < shards(); ++s) add_to_shard(s, cloud);
}

void VoxelGrid::add_to_shard(unsigned shard, const PointCloud& cloud) {
    shards_.at(shard).add(cloud, inv_, shard, static_cast<unsigned>(shards_.size()));
}

void VoxelGrid::Shard::add(const PointCloud& cloud, double inv, unsigned shard, unsigned shards) {
    if (cloud.empty()) return;
    if (!started) {
        started = true;
        origin = cloud.origin;
        normals = cloud.has_normals();
        colors = cloud.has_colors();
        intensities = cloud.has_intensities();
    }
    // Chunks announced with one layout; a chunk that lacks an attribute contributes zeros.
    const Vec3d shift = cloud.origin - origin;
    constexpr double kMaxIndex = 2147483647.0;
    // In batches: the keys of a batch first, prefetching their table entries, then the updates.
    // The table is far larger than the caches, and its misses were most of the time spent here.
    constexpr std::size_t kBatch = 256;
    struct Pending {
        Key key;
        std::size_t hash;
        std::uint32_t index;
    };
    Pending batch[kBatch];
    std::uint32_t last = kEmpty;
    Key last_key{0, 0, 0};
    for (std::size_t first = 0; first < cloud.size(); first += kBatch) {
        const std::size_t stop = std::min(cloud.size(), first + kBatch);
        std::size_t pending = 0;
        for (std::size_t i = first; i < stop; ++i) {
            const Vec3f& p = cloud.positions[i];
            if (!p.allFinite()) continue;
            Vec3d local = p.cast<double>() + shift;
            Vec3d abs = local + origin;
            Vec3d f = (abs * inv).array().floor();
            if (!(f.cwiseAbs().maxCoeff() < kMaxIndex)) continue;
            const Key key{static_cast<std::int32_t>(f.x()), static_cast<std::int32_t>(f.y()),
                          static_cast<std::int32_t>(f.z())};
            const std::size_t hash = hash_key(key.x, key.y, key.z);
            // The tag bits choose the shard: the table index (low bits) stays uniform.
            if ((hash >> 32) % shards != shard) continue;
            Pending& q = batch[pending++];
            q.key = key;
            q.hash = hash;
            q.index = static_cast<std::uint32_t>(i - first);
            __builtin_prefetch(&table_[q.hash & mask_]);
        }
        constexpr std::size_t kAhead = 8;
        for (std::size_t b = 0; b < pending; ++b) {
            if (b + kAhead < pending) {
                // Its table entry has arrived by now: fetch the accumulator it names.
                const std::uint64_t e = table_[batch[b + kAhead].hash & mask_];
                if (e != kEmptyEntry) __builtin_prefetch(&acc(static_cast<std::uint32_t>(e)));
            }
            const Pending& q = batch[b];
            const std::size_t i = first + q.index;
            // Scans visit a surface in order, so a point often lands in the previous one's voxel.
            std::uint32_t s =
                last != kEmpty && q.key == last_key ? last : slot_for(q.key, q.hash, added + i);
            last = s;
            last_key = q.key;
            Vec3d local = cloud.positions[i].cast<double>() + shift;
            Accum& a = acc(s);
            ++a.count;
            a.sum += local;
            if (normals && cloud.has_normals()) normal_sum[s] += cloud.normals[i];
            if (colors && cloud.has_colors()) {
                for (int k = 0; k < 3; ++k) a.color[k] += cloud.colors[i][k];
            }
            if (intensities && cloud.has_intensities()) intensity_sum[s] += cloud.intensities[i];
        }
    }
    added += cloud.size();
}

PointCloud VoxelGrid::take() {
    PointCloud out;
    const Shard& lead = shards_.front();
    out.origin = lead.origin;
    const std::size_t n = voxels();
    out.positions.resize(n);
    if (lead.normals) out.normals.resize(n);
    if (lead.colors) out.colors.resize(n);
    if (lead.intensities) out.intensities.resize(n);
    // The shards' voxels each in order of first occupation: merged by it, then written out in
    // parallel.
    struct Source {
        std::uint32_t shard, slot;
    };
    std::vector<Source> order(n);
    std::vector<std::uint32_t> next(shards_.size(), 0);
    for (std::size_t o = 0; o < n; ++o) {
        std::size_t from = shards_.size();
        std::uint64_t earliest = 0;
        for (std::size_t k = 0; k < shards_.size(); ++k) {
            if (next[k] == shards_[k].voxels()) continue;
            const std::uint64_t first = shards_[k].at(next[k]).first;
            if (from == shards_.size() || first < earliest) {
                from = k;
                earliest = first;
            }
        }
        order[o] = {static_cast<std::uint32_t>(from), next[from]++};
    }
    const long count = static_cast<long>(n);
#pragma omp parallel for schedule(static)
    for (long ol = 0; ol < count; ++ol) {
        const auto o = static_cast<std::size_t>(ol);
        const Shard& shard = shards_[order[o].shard];
        const std::uint32_t s = order[o].slot;
        const Accum& a = shard.at(s);
        const double c = a.count;
        out.positions[o] = (a.sum / c).cast<float>();
        if (lead.normals) {
            float len = shard.normal_sum[s].norm();
            out.normals[o] = len > 1e-6f ? Vec3f(shard.normal_sum[s] / len) : Vec3f::Zero();
        }
        if (lead.colors) {
            for (int k = 0; k < 3; ++k) {
                out.colors[o][k] = static_cast<std::uint8_t>(std::lround(a.color[k] / c));
            }
        }
        if (lead.intensities) out.intensities[o] = static_cast<float>(shard.intensity_sum[s] / c);
    }
    *this = VoxelGrid(voxel_, shards());
    return out;
}

PointCloud voxel_downsample(const PointCloud& cloud, double voxel) {
    VoxelGrid grid(voxel);
    grid.add(cloud);
    return grid.take();
}

}  // namespace floorscan::cloud
