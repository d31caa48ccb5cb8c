#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "floorscan/core/point_cloud.h"

namespace floorscan::cloud {

// A uniform hash grid over 3D points for fixed-radius neighbour queries. For the radii the plan
// pipeline uses (a few voxel sizes) visiting the 27 cells around a query is cheaper than a
// KD-tree walk and needs no balancing. The points of a cell are contiguous in index order, and
// cells are stored flat (sorted by key, found through an open-addressing table), so a caller can
// also work cell by cell: every query of one cell shares the same 27 candidate cells.
class GridIndex {
public:
    static constexpr std::uint32_t kNoCell = 0xFFFFFFFFu;

    GridIndex(const std::vector<Vec3f>& positions, float cell_size);

    // Calls visit(index) for every point within `radius` (<= cell size) of `query`, cell by cell
    // in (dx, dy, dz) order and by increasing index within a cell.
    template <typename Visit>
    void for_each_within(const Vec3f& query, float radius, Visit&& visit) const {
        const float radius2 = radius * radius;
        const Cell3 c = cell_of(query);
        for (int dx = -1; dx <= 1; ++dx) {
            for (int dy = -1; dy <= 1; ++dy) {
                for (int dz = -1; dz <= 1; ++dz) {
                    std::uint32_t cell = find(c.x + dx, c.y + dy, c.z + dz);
                    if (cell == kNoCell) continue;
                    for (std::uint32_t k = start_[cell]; k < start_[cell + 1]; ++k) {
                        std::uint32_t i = order_[k];
                        if ((positions_[i] - query).squaredNorm() <= radius2) visit(i);
                    }
                }
            }
        }
    }

    float cell_size() const { return cell_; }
    std::size_t cells() const { return keys_.size(); }
    // The point indices of cell `cell` (< cells()), increasing.
    const std::uint32_t* cell_begin(std::uint32_t cell) const {
        return order_.data() + start_[cell];
    }
    const std::uint32_t* cell_end(std::uint32_t cell) const {
        return order_.data() + start_[cell + 1];
    }
    // The integer coordinates of cell `cell`, as cell_of gives them for its points.
    void cell_coords(std::uint32_t cell, int& x, int& y, int& z) const;
    // The cell with these integer coordinates, or kNoCell when it holds no point.
    std::uint32_t find(int x, int y, int z) const;

private:
    struct Cell3 {
        int x, y, z;
    };
    Cell3 cell_of(const Vec3f& p) const;
    // (cell, index) pairs of all points sorted by cell in key() order, then by index.
    std::vector<std::pair<std::uint64_t, std::uint32_t>> sorted_by_cell(
        const std::vector<Vec3f>& positions) const;
    static std::uint64_t key(int x, int y, int z);

    const std::vector<Vec3f>& positions_;
    float cell_;
    std::vector<std::uint32_t> order_;  // point indices sorted by cell, then by index
    std::vector<std::uint64_t> keys_;   // cell keys, increasing
    std::vector<std::uint32_t> start_;  // cell c holds order_[start_[c], start_[c + 1])
    std::vector<Cell3> coords_;         // cell coordinates
    std::vector<std::uint32_t> table_;  // open addressing: key hash -> cell, kNoCell when empty
    std::uint64_t mask_ = 0;
};

}  // namespace floorscan::cloud
