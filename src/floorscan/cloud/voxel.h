#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "floorscan/core/point_cloud.h"
#include "floorscan/io/reader.h"

namespace floorscan::cloud {

// Voxel-grid downsampling: one point per occupied voxel at the centroid of the points in it
// (normals averaged and renormalised, colours and intensities averaged). Voxels are cubes of
// edge `voxel` aligned at multiples of `voxel` in the points' own coordinates (origin included),
// so the result does not depend on chunking. Output order is the order of first occupation.
// Points more than 2^31 voxels from the coordinates' zero are dropped like non-finite ones.
//
// The voxels are split by key hash into `shards` independent tables, so that several threads
// can add the same chunks at once, each to its own shard (cloud/load.cpp does so while a file is
// read); the result does not depend on the number of shards. Hashing is most of the cost (a table
// far larger than the caches). On a cloud already in memory a second shard on a second thread
// gained nothing (BENCHMARKS.md, "Plan steps"): voxel_downsample uses one.
class VoxelGrid {
public:
    explicit VoxelGrid(double voxel, unsigned shards = 1);
    // Adds to every shard, one after the other.
    void add(const PointCloud& cloud);
    // Adds the points of one shard's voxels. Every shard must get every chunk in the same order;
    // different shards may be added to from different threads at once.
    void add_to_shard(unsigned shard, const PointCloud& cloud);
    unsigned shards() const { return static_cast<unsigned>(shards_.size()); }
    std::size_t points_added() const { return shards_.front().added; }
    std::size_t voxels() const;
    // The centroids; the grid is empty afterwards.
    PointCloud take();

private:
    struct Key {
        std::int32_t x, y, z;
        bool operator==(const Key& o) const { return x == o.x && y == o.y && z == o.z; }
    };
    // The key and the sums of one voxel side by side in one cache line: the one line to fetch
    // per point (colour sums in a vector of their own were an eighth of the time).
    struct alignas(64) Accum {
        Key key;
        std::uint32_t count;
        Vec3d sum;
        std::uint64_t first;  // ordinal of the voxel's first point, for the output order
        std::array<std::uint32_t, 3> color;
    };
    class Shard {
    public:
        Shard();
        void add(const PointCloud& cloud, double inv, unsigned shard, unsigned shards);
        std::size_t voxels() const { return voxels_; }
        const Accum& at(std::uint32_t slot) const {
            return blocks_[slot >> kBlockBits][slot & ((1u << kBlockBits) - 1)];
        }

        std::size_t added = 0;  // points of every chunk seen, this shard's or not
        bool started = false;
        bool normals = false, colors = false, intensities = false;
        Vec3d origin = Vec3d::Zero();
        std::vector<Vec3f> normal_sum;
        std::vector<double> intensity_sum;

    private:
        std::uint32_t slot_for(const Key& key, std::size_t hash, std::uint64_t ordinal);
        void grow();
        Accum& acc(std::uint32_t slot) { return const_cast<Accum&>(at(slot)); }
        // Open-addressing table from voxel key to accumulator slot (and a tag of the key's hash).
        std::vector<std::uint64_t> table_;
        std::size_t mask_ = 0;
        // Accumulators in fixed blocks: a growing vector would copy them all at every doubling.
        static constexpr unsigned kBlockBits = 18;
        std::vector<std::unique_ptr<Accum[]>> blocks_;
        std::size_t voxels_ = 0;
    };

    double voxel_;
    double inv_;
    std::vector<Shard> shards_;
};

PointCloud voxel_downsample(const PointCloud& cloud, double voxel);

// A PointSink that downsamples while a file is read, so memory is bounded by the number of
// occupied voxels rather than the file size. A mesh, if the file has one, is kept whole.
class VoxelSink : public io::PointSink {
public:
    explicit VoxelSink(double voxel) : grid_(voxel) {}
    void consume(const PointCloud& chunk) override { grid_.add(chunk); }
    void mesh(TriangleMesh&& mesh) override { mesh_ = std::move(mesh); }
    VoxelGrid& grid() { return grid_; }
    std::optional<TriangleMesh>& mesh_data() { return mesh_; }

private:
    VoxelGrid grid_;
    std::optional<TriangleMesh> mesh_;
};

}  // namespace floorscan::cloud
