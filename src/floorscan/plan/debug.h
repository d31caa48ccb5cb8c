#pragma once

#include <opencv2/core.hpp>
#include <string>

#include "floorscan/core/point_cloud.h"
#include "floorscan/rooms/rooms.h"
#include "floorscan/walls/storey_walls.h"

namespace floorscan::plan {

// Where `floorscan plan --debug` writes the intermediate clouds and images; a default-made sink
// writes nothing.
class DebugSink {
public:
    DebugSink() = default;
    explicit DebugSink(std::string dir) : dir_(std::move(dir)) {}

    bool on() const { return !dir_.empty(); }
    const std::string& dir() const { return dir_; }
    void cloud(const std::string& name, const PointCloud& cloud) const;
    void image(const std::string& name, const cv::Mat& image) const;
    // level<k>_faces.png (faces over the side-probe free space) and level<k>_rays.png.
    void storey_walls(std::size_t storey, const walls::StoreyWalls& walls) const;
    // level<k>_free.png and level<k>_rooms.png (room labels in distinct colours, faces black).
    void storey_rooms(std::size_t storey, const rooms::RoomSegmentation& rooms) const;

private:
    std::string path(const std::string& name) const { return dir_ + "/" + name; }
    std::string dir_;
};

}  // namespace floorscan::plan
