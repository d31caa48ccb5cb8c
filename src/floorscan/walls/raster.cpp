#include "floorscan/walls/raster.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "floorscan/core/error.h"

namespace floorscan::walls {

void RayOptions::validate() const {
    if (!(voxel > 0 && skip_near >= 0 && skip_end >= 0 && stop_short >= 0)) {
        throw UsageError("walls", "", "", "rays: voxel > 0, skip_near, skip_end, stop_short >= 0");
    }
    if (!(max_blocked_share >= 0 && max_blocked_share <= 1) || test_rays < 100) {
        throw UsageError("walls", "", "", "rays: max_blocked_share in [0, 1], test_rays >= 100");
    }
}

Raster::Raster(const Vec2d& min, const Vec2d& max, double cell_size, int type, int margin)
    : origin(min - Vec2d::Constant(margin * cell_size)), cell(cell_size) {
    int cols = static_cast<int>(std::ceil((max.x() - min.x()) / cell)) + 2 * margin + 1;
    int rows = static_cast<int>(std::ceil((max.y() - min.y()) / cell)) + 2 * margin + 1;
    image = cv::Mat::zeros(std::max(rows, 1), std::max(cols, 1), type);
}

cv::Point Raster::pixel_of(const Vec2d& p) const {
    return {static_cast<int>(std::floor((p.x() - origin.x()) / cell)),
            static_cast<int>(std::floor((p.y() - origin.y()) / cell))};
}

Vec2d Raster::center_of(int row, int col) const {
    return origin + Vec2d((col + 0.5) * cell, (row + 0.5) * cell);
}

Raster Raster::like(int type) const {
    Raster r;
    r.origin = origin;
    r.cell = cell;
    r.image = cv::Mat::zeros(image.rows, image.cols, type);
    return r;
}

bool is_floor_or_ceiling(const FreeSpaceInput& input, std::size_t i) {
    const PointCloud& cloud = *input.cloud;
    const double z = cloud.positions[i].z();
    const bool floor = std::abs(z - input.floor_z) < 0.06;
    const bool ceiling = z > input.ceiling_low_z - 0.15 && z < input.ceiling_high_z + 0.15;
    return (floor || ceiling) && std::abs(cloud.normals[i].z()) >= 0.8f;
}

bool is_floor(const FreeSpaceInput& input, std::size_t i) {
    const PointCloud& cloud = *input.cloud;
    return std::abs(cloud.positions[i].z() - input.floor_z) < 0.06 &&
           std::abs(cloud.normals[i].z()) >= 0.8f;
}

Raster horizontal_counts(const FreeSpaceInput& input, double cell, bool floor_only) {
    Raster raster(input.min, input.max, cell, CV_32F);
    const PointCloud& cloud = *input.cloud;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        if (floor_only ? !is_floor(input, i) : !is_floor_or_ceiling(input, i)) continue;
        const Vec3f& p = cloud.positions[i];
        cv::Point px = raster.pixel_of(Vec2d(p.x(), p.y()));
        if (raster.contains(px.y, px.x)) raster.image.at<float>(px.y, px.x) += 1;
    }
    return raster;
}

Raster free_space(const FreeSpaceInput& input, double cell, int close_cells) {
    Raster counts = horizontal_counts(input, cell);
    Raster raster = counts.like(CV_8U);
    raster.image = counts.image > 0;
    if (close_cells > 0) {
        cv::Mat kernel = cv::getStructuringElement(
            cv::MORPH_ELLIPSE, cv::Size(2 * close_cells + 1, 2 * close_cells + 1));
        cv::morphologyEx(raster.image, raster.image, cv::MORPH_CLOSE, kernel);
    }
    return raster;
}

namespace {

// Discs of `radius` (m) about the set cells of a binary image.
void dilate_by(cv::Mat& image, double radius, double cell) {
    const int r = static_cast<int>(std::lround(radius / cell));
    if (r < 1) return;
    cv::Mat kernel = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * r + 1, 2 * r + 1));
    cv::dilate(image, image, kernel);
}

}  // namespace

Raster sparse_free_space(const FreeSpaceInput& input, double cell, double floor_radius,
                         const std::vector<Vec2d>& wall_xy, double wall_radius) {
    Raster raster = free_space(input, cell, 0);
    dilate_by(raster.image, floor_radius, cell);
    cv::Mat wall = cv::Mat::zeros(raster.rows(), raster.cols(), CV_8U);
    for (const Vec2d& p : wall_xy) {
        const cv::Point px = raster.pixel_of(p);
        if (raster.contains(px.y, px.x)) wall.at<std::uint8_t>(px.y, px.x) = 255;
    }
    dilate_by(wall, wall_radius, cell);
    raster.image.setTo(0, wall);
    return raster;
}

RayFreeSpace ray_free_space(const FreeSpaceInput& input, const Vec3d& viewpoint, double cell,
                            const RayOptions& options) {
    RayFreeSpace out;
    const PointCloud& cloud = *input.cloud;
    const double z_lo = input.floor_z + 0.1, z_hi = input.ceiling_high_z + 0.1;
    std::vector<std::size_t> storey;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        const double z = cloud.positions[i].z();
        if (z < z_lo || z > z_hi) continue;
        if ((cloud.positions[i].cast<double>() - viewpoint).norm() <
            options.skip_near + options.skip_end)
            continue;
        storey.push_back(i);
    }
    if (storey.size() < 100) return out;

    // Occupancy of the storey (and the viewpoint) at `voxel`, dense over the bounds; a huge
    // extent (stray far returns of an outdoor scan) is not worth the memory.
    const double v = options.voxel;
    Vec3d lo(input.min.x(), input.min.y(), input.floor_z - 0.1),
        hi(input.max.x(), input.max.y(), z_hi + 0.1);
    lo = lo.cwiseMin(viewpoint);
    hi = hi.cwiseMax(viewpoint);
    const long nx = static_cast<long>((hi.x() - lo.x()) / v) + 1,
               ny = static_cast<long>((hi.y() - lo.y()) / v) + 1,
               nz = static_cast<long>((hi.z() - lo.z()) / v) + 1;
    // In double: a georeferenced scan's far viewpoint makes the product overflow a long.
    if (static_cast<double>(nx) * static_cast<double>(ny) * static_cast<double>(nz) > 2e8)
        return out;
    std::vector<std::uint8_t> occupied(static_cast<std::size_t>(nx * ny * nz), 0);
    auto index = [&](const Vec3d& p) -> long {
        long x = static_cast<long>((p.x() - lo.x()) / v),
             y = static_cast<long>((p.y() - lo.y()) / v),
             z = static_cast<long>((p.z() - lo.z()) / v);
        if (x < 0 || y < 0 || z < 0 || x >= nx || y >= ny || z >= nz) return -1;
        return (z * ny + y) * nx + x;
    };
    for (const auto& p : cloud.positions) {
        long k = index(p.cast<double>());
        if (k >= 0) occupied[static_cast<std::size_t>(k)] = 1;
    }
    auto blocked = [&](const Vec3d& p) {
        const Vec3d d = p - viewpoint;
        const double length = d.norm();
        const double step = 0.5 * v;
        for (double t = options.skip_near; t < length - options.skip_end; t += step) {
            long k = index(viewpoint + (t / length) * d);
            if (k >= 0 && occupied[static_cast<std::size_t>(k)]) return true;
        }
        return false;
    };
    const std::size_t stride = std::max<std::size_t>(1, storey.size() / options.test_rays);
    std::size_t tested = 0, hit = 0;
    for (std::size_t k = 0; k < storey.size(); k += stride) {
        ++tested;
        hit += blocked(cloud.positions[storey[k]].cast<double>());
    }
    out.blocked_share = static_cast<double>(hit) / static_cast<double>(tested);
    out.single_viewpoint = out.blocked_share <= options.max_blocked_share;
    if (!out.single_viewpoint) return out;

    out.free = Raster(input.min, input.max, cell, CV_8U);
    const cv::Point from = out.free.pixel_of(viewpoint.head<2>());
    for (std::size_t i : storey) {
        const Vec3d p = cloud.positions[i].cast<double>();
        // Rays that do meet another surface (a shelf, a lamp, a ray through a window's frame)
        // carve nothing.
        if (blocked(p)) continue;
        const Vec2d d = p.head<2>() - viewpoint.head<2>();
        const double length = d.norm();
        if (length <= options.stop_short + cell) continue;
        const Vec2d end = viewpoint.head<2>() + ((length - options.stop_short) / length) * d;
        cv::line(out.free.image, from, out.free.pixel_of(end), cv::Scalar(255), 1, cv::LINE_8);
    }
    // Far from the sensor neighbouring rays are cells apart: close the fan between them.
    cv::morphologyEx(out.free.image, out.free.image, cv::MORPH_CLOSE,
                     cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(3, 3)));
    return out;
}

}  // namespace floorscan::walls
