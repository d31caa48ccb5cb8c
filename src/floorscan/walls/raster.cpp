#include "floorscan/walls/raster.h"

#include <cmath>
#include <opencv2/imgproc.hpp>

namespace floorscan::walls {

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

Raster horizontal_counts(const FreeSpaceInput& input, double cell) {
    Raster raster(input.min, input.max, cell, CV_32F);
    const PointCloud& cloud = *input.cloud;
    const float min_nz = 0.8f;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        const Vec3f& p = cloud.positions[i];
        double z = p.z();
        bool floor = std::abs(z - input.floor_z) < 0.06;
        bool ceiling = z > input.ceiling_low_z - 0.15 && z < input.ceiling_high_z + 0.15;
        if (!(floor || ceiling) || std::abs(cloud.normals[i].z()) < min_nz) continue;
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

}  // namespace floorscan::walls
