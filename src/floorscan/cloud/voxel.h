#pragma once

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
class VoxelGrid {
public:
    explicit VoxelGrid(double voxel);
    void add(const PointCloud& cloud);
    std::size_t points_added() const { return added_; }
    std::size_t voxels() const { return voxels_; }
    // The centroids; the grid is empty afterwards.
    PointCloud take();

private:
    struct Key {
        std::int64_t x, y, z;
        bool operator==(const Key& o) const { return x == o.x && y == o.y && z == o.z; }
    };
    std::uint32_t slot_for(const Key& key, std::size_t hash);
    void grow();

    double voxel_;
    double inv_;
    bool started_ = false;
    bool normals_ = false, colors_ = false, intensities_ = false;
    Vec3d origin_ = Vec3d::Zero();
    std::size_t added_ = 0;
    // The key and the sums of one voxel side by side: one cache line to fetch per point.
    struct Accum {
        Key key;
        std::uint32_t count;
        Vec3d sum;
    };
    // Open-addressing table from voxel key to accumulator slot (and a tag of the key's hash).
    std::vector<std::uint64_t> table_;
    std::size_t mask_ = 0;
    // Accumulators in fixed blocks: a growing vector would copy them all at every doubling.
    static constexpr unsigned kBlockBits = 18;
    Accum& acc(std::uint32_t slot) {
        return blocks_[slot >> kBlockBits][slot & ((1u << kBlockBits) - 1)];
    }
    std::vector<std::unique_ptr<Accum[]>> blocks_;
    std::size_t voxels_ = 0;
    std::vector<Vec3f> normal_sum_;
    std::vector<std::array<std::uint32_t, 3>> color_sum_;
    std::vector<double> intensity_sum_;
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
