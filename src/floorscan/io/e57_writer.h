#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "floorscan/core/point_cloud.h"

namespace floorscan::io {

// How an E57 writer stores cartesian coordinates: 32-bit floats, or scaled integers of the
// fewest bits that span the scan at `scale_m` resolution (the bit-pack codec of ASTM E2807).
enum class E57Coordinates { kFloat, kScaledInteger };

struct E57WriteOptions {
    E57Coordinates coordinates = E57Coordinates::kFloat;
    double scale_m = 1e-4;  // scaled-integer resolution, metres
    void validate() const;
};

// One scan of an E57 file: its points in the scan's own frame (origin + position) and the pose
// that places them in the file's frame: point_in_file = rotation * point_in_scan + translation.
struct E57ScanToWrite {
    const PointCloud* cloud = nullptr;
    std::string name = "scan";
    Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
    Eigen::Vector3d translation = Eigen::Vector3d::Zero();
};

// Writes an E57 file (ASTM E2807 1.0) atomically: CRC-checked 1,024-byte pages, one compressed
// vector per scan with cartesianX/Y/Z, and intensity (float), colour (8-bit integers) and
// surface normals (the libE57 "nor" extension) when the cloud has them. A cloud's origin goes
// into the scan's pose, so float coordinates keep their precision far from zero.
void write_e57(const std::string& path, const std::vector<E57ScanToWrite>& scans,
               const E57WriteOptions& options = {});
void write_e57(const std::string& path, const PointCloud& cloud,
               const E57WriteOptions& options = {});

}  // namespace floorscan::io
