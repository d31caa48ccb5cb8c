#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "floorscan/core/point_cloud.h"

namespace floorscan::walls {

// A 2D image over the plan: pixel (row, col) covers x in [origin.x + col*cell, +cell) and
// y in [origin.y + row*cell, +cell).
struct Raster {
    cv::Mat image;
    Vec2d origin = Vec2d::Zero();
    double cell = 0.05;

    Raster() = default;
    // Covers [min, max] with a margin of `margin` cells on each side.
    Raster(const Vec2d& min, const Vec2d& max, double cell, int type, int margin = 4);

    int rows() const { return image.rows; }
    int cols() const { return image.cols; }
    bool contains(int row, int col) const {
        return row >= 0 && col >= 0 && row < rows() && col < cols();
    }
    // Pixel of a plan point (may be outside the image).
    cv::Point pixel_of(const Vec2d& point_in_plan) const;
    Vec2d center_of(int row, int col) const;
    Raster like(int type) const;  // same geometry, zeroed
};

// Free space of one storey: cells where floor or ceiling points were seen (horizontal surfaces
// near the storey's floor or above its walls' band), closed by `close_cells` to fill sampling
// gaps. Values 0 or 255.
struct FreeSpaceInput {
    const PointCloud* cloud = nullptr;  // levelled, with normals
    double floor_z = 0;
    double ceiling_low_z = 0;
    double ceiling_high_z = 0;
    Vec2d min = Vec2d::Zero(), max = Vec2d::Zero();
};
Raster free_space(const FreeSpaceInput& input, double cell, int close_cells);
// Free space of sparse samples, where closing would fill walls: each floor or ceiling point
// marks a disc of `floor_radius` (m), and the cells within `wall_radius` of any of the wall
// points `wall_xy` are cleared (the wall's footprint stays occupied however far apart the
// floor samples beside it lie).
Raster sparse_free_space(const FreeSpaceInput& input, double cell, double floor_radius,
                         const std::vector<Vec2d>& wall_xy, double wall_radius);
// Whether point i of the input's cloud is floor or ceiling evidence: horizontal (|n.z| >= 0.8)
// within 6 cm of the floor or 15 cm of the ceiling's range.
bool is_floor_or_ceiling(const FreeSpaceInput& input, std::size_t i);
// Whether it is floor evidence alone: horizontal within 6 cm of the floor.
bool is_floor(const FreeSpaceInput& input, std::size_t i);
// The number of those floor and ceiling points per cell (CV_32F); of the floor points alone
// when `floor_only`.
Raster horizontal_counts(const FreeSpaceInput& input, double cell, bool floor_only = false);

// Free space swept by the laser rays of a scan taken from one position: the segment from the
// viewpoint to each point of the storey is empty, so its plan projection is free up to a short
// distance before the point (walls reach from floor to ceiling, so a ray that crosses a wall in
// plan crosses it in 3D too). Whether the scan is such a scan is tested first, in 3D: a sample
// of rays is marched through an occupancy grid of all points; from the true viewpoint almost no
// ray meets another surface on its way, from anywhere else (a scan merged from many positions,
// an origin outside the rooms) many do.
struct RayOptions {
    double voxel = 0.1;              // m, occupancy grid of the 3D test
    double skip_near = 0.4;          // m, the scanner's own body and self-hits are not tested
    double skip_end = 0.3;           // m, a ray's last stretch (grazing the surface it hits)
    double max_blocked_share = 0.2;  // more blocked rays: not a single-position scan
    double stop_short = 0.04;        // m, the carved plan segment ends this far before the point
    std::size_t test_rays = 4000;    // rays of the 3D test
    void validate() const;
};
struct RayFreeSpace {
    bool single_viewpoint = false;
    double blocked_share = 1;  // of the tested rays
    Raster free;               // CV_8U 0/255, empty unless single_viewpoint
};
RayFreeSpace ray_free_space(const FreeSpaceInput& input, const Vec3d& viewpoint, double cell,
                            const RayOptions& options = {});

}  // namespace floorscan::walls
