#pragma once

#include <opencv2/core.hpp>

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
    bool contains(int row, int col) const { return row >= 0 && col >= 0 && row < rows() && col < cols(); }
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
// The number of those floor and ceiling points per cell (CV_32F).
Raster horizontal_counts(const FreeSpaceInput& input, double cell);

}  // namespace floorscan::walls
