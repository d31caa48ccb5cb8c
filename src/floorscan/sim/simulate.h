#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "floorscan/model/floor_plan.h"
#include "floorscan/sim/capture.h"
#include "floorscan/sim/layout.h"

namespace floorscan::sim {

// How the simulated cloud is written. The file frame is reached from the world frame by
//   point_in_file = U * (R_z(rotate_deg) * point_in_world + offset) / scale_to_m
// where U turns z-up into the requested up axis; gt.json's frame records the inverse.
struct OutputOptions {
    double rotate_deg = 0;                             // about the vertical, degrees
    Eigen::Vector3d offset = Eigen::Vector3d::Zero();  // m, added after the rotation (z up)
    std::string units = "m";                           // m, cm or mm
    // The file's up: +z, -z, +x, -x, +y, -y, or a vector "X,Y,Z" (a tilted frame).
    std::string up = "+z";
    // Degrees about the file's up after the turn to it. Unset: 0 for the axis names, and for a
    // vector a spin drawn from the capture seed (a headset's start frame has any heading).
    std::optional<double> up_spin_deg;
    std::string format = "ply";  // one of output_formats()
    double voxel_m = 0.08;       // voxels and coarse meshes: the grid spacing
    void validate() const;
};

struct SimulateOptions {
    CaptureOptions capture;
    OutputOptions output;
    void validate() const;
};

std::vector<std::string> output_formats();
// Mesh outputs: the triangles some ray hit (obj-mesh, glb, gltf, fbx, stl, dae, 3ds, ply-mesh)
// and the fused meshes (coarse-mesh, coarse-mesh-obj).
bool is_mesh_format(const std::string& format);
// The up axis the file is written with: glTF and COLLADA are always y up (their convention).
std::string effective_up(const OutputOptions& output);
// "ply" -> "ply", "pcd-ascii" -> "pcd", "obj-mesh" -> "obj", ...
std::string format_extension(const std::string& format);

// The gt.json frame for these output options: maps file coordinates onto the world frame.
model::Frame file_to_world(const OutputOptions& output);
// U: turns the world's z-up frame into the file's (before units), with the spin about the up.
Eigen::Matrix3d up_matrix(const OutputOptions& output);
// The spin a vector --up gets when none is given: uniform in [0, 360) from the seed.
double default_up_spin_deg(std::uint64_t seed);

struct SimulateResult {
    std::string cloud_path;
    std::size_t points = 0;
    std::size_t triangles = 0;  // mesh output
    std::size_t rooms = 0;
    std::size_t levels = 0;
    std::size_t stops = 0;
    std::size_t rays = 0;
    double seconds = 0;
};

// Builds the scene, captures it and writes into `dir` (created if missing): scan.<ext>, gt.json
// and layout.json. `input` is recorded in gt.json (preset name, layout file, seed...).
SimulateResult simulate_to_folder(const Layout& layout, const SimulateOptions& options,
                                  const std::string& dir,
                                  nlohmann::json input = nlohmann::json::object());

}  // namespace floorscan::sim
