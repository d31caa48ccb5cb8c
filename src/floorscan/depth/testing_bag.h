#pragma once

// A minimal ROS bag v2.0 writer for tests and fuzz seeds: it writes what read_bag() needs (a bag
// header record, one chunk holding connection and message records, uncompressed or as an LZ4
// frame) so that the reader can be checked against known frames without a real recording.

#include <lz4frame.h>

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace floorscan::depth::testing {

inline void put_u32(std::string& out, std::uint32_t v) {
    out.append(reinterpret_cast<char*>(&v), 4);
}

inline std::string field(const std::string& name, const std::string& value) {
    std::string f = name + "=" + value;
    std::string out;
    put_u32(out, static_cast<std::uint32_t>(f.size()));
    return out + f;
}

inline std::string u32_bytes(std::uint32_t v) {
    return std::string(reinterpret_cast<char*>(&v), 4);
}

inline std::string record(const std::string& header, const std::string& data) {
    std::string out;
    put_u32(out, static_cast<std::uint32_t>(header.size()));
    out += header;
    put_u32(out, static_cast<std::uint32_t>(data.size()));
    return out + data;
}

inline std::string ros_string(const std::string& s) {
    std::string out;
    put_u32(out, static_cast<std::uint32_t>(s.size()));
    return out + s;
}

inline std::string ros_header() {
    std::string out;
    put_u32(out, 1);
    put_u32(out, 100);
    put_u32(out, 0);
    return out + ros_string("depth");
}

inline std::string connection(std::uint32_t id, const std::string& topic, const std::string& type) {
    return record(
        field("op", std::string(1, '\x07')) + field("conn", u32_bytes(id)) + field("topic", topic),
        field("topic", topic) + field("type", type) + field("md5sum", "0"));
}

inline std::string message(std::uint32_t id, std::uint32_t sec, const std::string& data) {
    std::string time = u32_bytes(sec) + u32_bytes(0);
    return record(
        field("op", std::string(1, '\x02')) + field("conn", u32_bytes(id)) + field("time", time),
        data);
}

inline std::string image_message(int width, int height, const std::vector<std::uint16_t>& px,
                                 const std::string& encoding = "mono16") {
    std::string out = ros_header();
    put_u32(out, height);
    put_u32(out, width);
    out += ros_string(encoding);
    out += '\0';
    put_u32(out, width * 2);
    put_u32(out, static_cast<std::uint32_t>(px.size() * 2));
    out.append(reinterpret_cast<const char*>(px.data()), px.size() * 2);
    return out;
}

inline std::string image_message_f32(int width, int height, const std::vector<float>& px) {
    std::string out = ros_header();
    put_u32(out, height);
    put_u32(out, width);
    out += ros_string("32FC1");
    out += '\0';
    put_u32(out, width * 4);
    put_u32(out, static_cast<std::uint32_t>(px.size() * 4));
    out.append(reinterpret_cast<const char*>(px.data()), px.size() * 4);
    return out;
}

inline std::string camera_info_message(double fx, double fy, double cx, double cy) {
    std::string out = ros_header();
    put_u32(out, 480);
    put_u32(out, 640);
    out += ros_string("Brown Conrady");
    put_u32(out, 5);
    double zero = 0;
    for (int i = 0; i < 5; ++i) out.append(reinterpret_cast<char*>(&zero), 8);
    double k[9] = {fx, 0, cx, 0, fy, cy, 0, 0, 1};
    out.append(reinterpret_cast<char*>(k), sizeof k);
    return out;
}

inline std::string float_message(float v) { return std::string(reinterpret_cast<char*>(&v), 4); }

inline std::string bag_file(const std::string& chunk, bool lz4, std::uint32_t connections) {
    std::string data = chunk;
    if (lz4) {
        std::string packed(LZ4F_compressFrameBound(chunk.size(), nullptr), '\0');
        std::size_t n =
            LZ4F_compressFrame(packed.data(), packed.size(), chunk.data(), chunk.size(), nullptr);
        packed.resize(n);
        data = packed;
    }
    std::string out = "#ROSBAG V2.0\n";
    out +=
        record(field("op", std::string(1, '\x03')) + field("conn_count", u32_bytes(connections)) +
                   field("chunk_count", u32_bytes(1)),
               std::string(16, ' '));
    out += record(field("op", std::string(1, '\x05')) + field("compression", lz4 ? "lz4" : "none") +
                      field("size", u32_bytes(static_cast<std::uint32_t>(chunk.size()))),
                  data);
    return out;
}

// A bag of the given frames (millimetres, whole multiples of depth_units_m): mono16 raw units
// with the "Depth Units" option, or with `float_metres` 32FC1 metres.
inline std::string make_bag_of(int width, int height, const std::vector<std::vector<float>>& mm,
                               float depth_units_m, bool float_metres) {
    std::string chunk;
    chunk += connection(0, "/device_0/sensor_0/Depth_0/image/data", "sensor_msgs/Image");
    chunk += connection(1, "/device_0/sensor_0/Depth_0/info/camera_info", "sensor_msgs/CameraInfo");
    chunk += connection(2, "/device_0/sensor_0/option/Depth Units/value", "std_msgs/Float32");
    chunk += message(1, 1, camera_info_message(400.0, 400.0, width / 2.0, height / 2.0));
    chunk += message(2, 1, float_message(depth_units_m));
    for (std::size_t i = 0; i < mm.size(); ++i) {
        std::vector<std::uint16_t> raw;
        std::vector<float> metres;
        for (float v : mm[i]) {
            raw.push_back(static_cast<std::uint16_t>(v / (depth_units_m * 1000.0) + 0.5));
            metres.push_back(static_cast<float>(v / 1000.0));
        }
        chunk += message(0, 2 + static_cast<std::uint32_t>(i),
                         float_metres ? image_message_f32(width, height, metres)
                                      : image_message(width, height, raw));
    }
    return bag_file(chunk, true, 3);
}

// A bag with `frames` depth images (all pixels of frame i = base + i), intrinsics, depth units
// 0.001 and a 50 mm baseline; `lz4` selects the chunk compression.
inline std::string make_bag(int width, int height, int frames, std::uint16_t base, bool lz4) {
    std::string chunk;
    chunk += connection(0, "/device_0/sensor_0/Depth_0/image/data", "sensor_msgs/Image");
    chunk += connection(1, "/device_0/sensor_0/Depth_0/info/camera_info", "sensor_msgs/CameraInfo");
    chunk += connection(2, "/device_0/sensor_0/option/Depth Units/value", "std_msgs/Float32");
    chunk += connection(3, "/device_0/sensor_0/option/Stereo Baseline/value", "std_msgs/Float32");
    chunk += message(1, 1, camera_info_message(400.0, 401.0, width / 2.0, height / 2.0));
    chunk += message(2, 1, float_message(0.001f));
    chunk += message(3, 1, float_message(50.0f));
    for (int i = 0; i < frames; ++i) {
        std::vector<std::uint16_t> px(static_cast<std::size_t>(width) * height,
                                      static_cast<std::uint16_t>(base + i));
        px[0] = 0;
        chunk += message(0, 2 + i, image_message(width, height, px));
    }
    return bag_file(chunk, lz4, 4);
}

}  // namespace floorscan::depth::testing
