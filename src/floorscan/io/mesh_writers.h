#pragma once

#include <string>
#include <vector>

#include "floorscan/core/point_cloud.h"

namespace floorscan::io {

// Mesh files for the simulator and round-trip tests, written atomically. `format` is one of
// mesh_file_formats(): "glb" and "gltf" (glTF 2.0, written here: one buffer, embedded as base64
// in a .gltf), "fbx" (binary FBX 7.4, written here), "stl" (binary), "dae" and "3ds" (through
// Assimp's exporters).
struct MeshWriteOptions {
    // The mesh's axis that points up ("+y" or "+z") and its unit in metres, recorded where the
    // format has a place for them (FBX GlobalSettings, COLLADA <asset>). glTF must be y up in
    // metres by its specification: other values are refused.
    std::string up = "+z";
    double unit_to_m = 1.0;
    void validate(const std::string& format) const;
};

std::vector<std::string> mesh_file_formats();
void write_mesh(const std::string& path, const TriangleMesh& mesh, const std::string& format,
                const MeshWriteOptions& options = {});

void write_gltf(const std::string& path, const TriangleMesh& mesh, bool binary);
void write_fbx(const std::string& path, const TriangleMesh& mesh, const MeshWriteOptions& options);
void write_stl(const std::string& path, const TriangleMesh& mesh);

}  // namespace floorscan::io
