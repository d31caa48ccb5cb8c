#pragma once

#include <Eigen/Core>
#include <string>

#include "floorscan/cloud/up_axis.h"
#include "floorscan/core/point_cloud.h"
#include "floorscan/io/reader.h"

namespace floorscan::cloud {

struct LoadOptions {
    std::string units = "auto";                 // m|cm|mm|in|ft|auto
    std::string up = "auto";                    // auto|+x|-x|+y|-y|+z|-z|a vector "x,y,z"
    double mesh_spacing_m = 0.01;               // surface sampling spacing for meshes (m)
    std::size_t mesh_max_samples = 20'000'000;  // the sampling budget (io::MeshSamplingOptions)
    double mesh_max_widening = 4;               // beyond: refused; infinity: never refused
    double voxel_m = 0;                         // > 0: downsample while reading (m), bounded memory
    bool estimate_spacing = true;  // fill LoadedScan::spacing_m (a KD-tree over <= 1 M points)
    void validate() const;
};

// A scan in metres with z up:
// point = up_rotation * (scale_to_m * handedness * (point_in_input - origin_in_input)),
// where handedness is the identity, or diag(1, 1, -1) for files whose frame is left-handed
// (3DTK): a left-handed frame cannot be levelled by a rotation alone without mirroring the plan,
// so its third axis is negated first and up_rotation stays a proper rotation. Axes a file stores
// mirrored (FileInfo::mirrored_axes: negative LAS scales) are negated instead.
// plan_from_input is the whole linear map.
struct LoadedScan {
    io::FileInfo info;
    PointCloud cloud;  // metres, z up; meshes are sampled at mesh_spacing_m
    Eigen::Matrix3d up_rotation = Eigen::Matrix3d::Identity();
    double scale_to_m = 1;
    std::string units;           // the unit chosen, e.g. "cm"
    std::string units_evidence;  // why
    std::string up_axis;         // the input axis that points up, e.g. "+y"
    std::string up_evidence;     // why
    double up_confidence = 1;    // 0..1 (1 when given by the caller)
    double read_seconds = 0;
    Eigen::Matrix3d handedness = Eigen::Matrix3d::Identity();
    Eigen::Matrix3d plan_from_input = Eigen::Matrix3d::Identity();
    // The reader's origin in file units (a georeferenced scan's offset, exact): the float
    // positions of `cloud` are relative to it; cloud.origin is the same point in metres, z up.
    Eigen::Vector3d origin_in_input = Eigen::Vector3d::Zero();
    double spacing_m = 0;    // median nearest-neighbour distance of `cloud` (m); 0: not estimated
    bool from_mesh = false;  // `cloud` was sampled from the file's faces
};

// What a file's format says about its up direction (scanner formats are z up).
UpPrior up_prior_of(io::Format format);

// Reads any supported file (io::read_points), samples meshes, detects or applies units and the
// up axis, and returns the levelled cloud. Throws InputError when no valid point remains.
LoadedScan load_scan(const std::string& path, const LoadOptions& options = {});

}  // namespace floorscan::cloud
