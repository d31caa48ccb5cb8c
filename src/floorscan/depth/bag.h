#pragma once

#include <string>
#include <vector>

#include "floorscan/depth/depth_frame.h"

namespace floorscan::depth {

// What a RealSense recording holds: its depth frames (millimetres), the depth intrinsics from the
// sensor_msgs/CameraInfo beside the depth topic, and the "Depth Units" and "Stereo Baseline"
// options the SDK writes into the file.
struct BagRecording {
    std::vector<DepthFrame> frames;
    Intrinsics intrinsics;
    std::string device;       // /device_0/info "Name", e.g. "Intel RealSense D435"
    std::string depth_topic;  // e.g. /device_0/sensor_0/Depth_0/image/data
    std::string encoding;     // mono16, 16UC1, z16 or 32FC1
    double depth_units_m = 0.001;
    bool depth_units_from_file = false;
    int chunks = 0;
    std::vector<std::string> compressions;  // per chunk: "lz4" or "none"
};

// Reads a ROS bag v2.0 file (http://wiki.ros.org/Bags/Format/2.0) without ROS: the records and
// their header fields, chunks stored uncompressed or as LZ4 frames (liblz4's LZ4F API; bz2 is
// refused), connections, and the sensor_msgs/Image messages of the depth topic. `max_frames`
// (0 = all) stops decoding after that many depth frames.
BagRecording read_bag(const std::string& path, std::size_t max_frames = 0);

}  // namespace floorscan::depth
