#include "floorscan/plan/debug.h"

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "floorscan/core/log.h"
#include "floorscan/io/writers.h"
#include "floorscan/plan/png.h"

namespace floorscan::plan {

namespace {

// Distinct hues by the golden angle, light enough for the black faces to stand out.
cv::Vec3b label_colour(int label) {
    const double h = std::fmod(label * 137.508, 360.0) / 60.0;
    const double x = 1 - std::abs(std::fmod(h, 2.0) - 1);
    const int map[6][3] = {{0, 1, 2}, {1, 0, 2}, {2, 0, 1}, {2, 1, 0}, {1, 2, 0}, {0, 2, 1}};
    const int sector = static_cast<int>(h);
    double rgb[3] = {0, 0, 0};
    rgb[map[sector][0]] = 1;
    rgb[map[sector][1]] = x;
    cv::Vec3b px;
    for (int ch = 0; ch < 3; ++ch) px[ch] = static_cast<std::uint8_t>(100 + 130 * rgb[ch]);
    return px;
}

cv::Mat to_rgb_labels(const cv::Mat& labels, const cv::Mat& walls) {
    cv::Mat out(labels.rows, labels.cols, CV_8UC3, cv::Scalar(255, 255, 255));
    for (int r = 0; r < labels.rows; ++r) {
        for (int c = 0; c < labels.cols; ++c) {
            const int k = labels.at<int>(r, c);
            auto& px = out.at<cv::Vec3b>(r, c);
            if (walls.at<std::uint8_t>(r, c)) {
                px = cv::Vec3b(0, 0, 0);
            } else if (k > 0) {
                px = label_colour(k);
            }
        }
    }
    return out;
}

std::string level_name(std::size_t storey, const char* what) {
    return log::str("level", storey + 1, "_", what, ".png");
}

}  // namespace

void DebugSink::cloud(const std::string& name, const PointCloud& cloud) const {
    if (on()) io::write_ply(path(name), cloud);
}

void DebugSink::image(const std::string& name, const cv::Mat& image) const {
    if (on()) write_png(path(name), image);
}

void DebugSink::storey_walls(std::size_t storey, const walls::StoreyWalls& walls) const {
    if (!on()) return;
    if (walls.rays.single_viewpoint) image(level_name(storey, "rays"), walls.rays.free.image);
    const walls::Raster& free = walls.side_free;
    cv::Mat img;
    cv::cvtColor(free.image / 2 + 127, img, cv::COLOR_GRAY2RGB);
    for (const auto& f : walls.faces) {
        cv::line(img, free.pixel_of(f.start()), free.pixel_of(f.end()), cv::Scalar(200, 0, 0), 2);
        const Vec2d mid = 0.5 * (f.start() + f.end());
        cv::line(img, free.pixel_of(mid), free.pixel_of(mid + 0.15 * f.normal),
                 cv::Scalar(0, 0, 200), 1);
    }
    image(level_name(storey, "faces"), img);
}

void DebugSink::storey_rooms(std::size_t storey, const rooms::RoomSegmentation& rooms) const {
    if (!on()) return;
    image(level_name(storey, "free"), rooms.free.image);
    image(level_name(storey, "rooms"), to_rgb_labels(rooms.labels.image, rooms.walls.image));
}

}  // namespace floorscan::plan
