#include "floorscan/io/mesh_writers.h"

#include <assimp/scene.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <assimp/Exporter.hpp>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>

#include "floorscan/core/atomic_file.h"
#include "floorscan/core/error.h"
#include "floorscan/io/writers.h"

namespace floorscan::io {

namespace {

void put32(std::string& out, std::uint32_t v) {
    for (int k = 0; k < 4; ++k) out.push_back(static_cast<char>((v >> (8 * k)) & 0xFF));
}
void put_float(std::string& out, float f) {
    std::uint32_t v;
    std::memcpy(&v, &f, 4);
    put32(out, v);
}

std::string base64(const std::string& bytes) {
    static constexpr const char* kAlphabet =
        "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    out.reserve((bytes.size() + 2) / 3 * 4);
    for (std::size_t i = 0; i < bytes.size(); i += 3) {
        std::uint32_t v = static_cast<unsigned char>(bytes[i]) << 16;
        if (i + 1 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 1]) << 8;
        if (i + 2 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 2]);
        out.push_back(kAlphabet[(v >> 18) & 63]);
        out.push_back(kAlphabet[(v >> 12) & 63]);
        out.push_back(i + 1 < bytes.size() ? kAlphabet[(v >> 6) & 63] : '=');
        out.push_back(i + 2 < bytes.size() ? kAlphabet[v & 63] : '=');
    }
    return out;
}

void check_mesh(const std::string& path, const TriangleMesh& mesh) {
    for (const auto& t : mesh.triangles) {
        for (auto v : t) {
            if (v >= mesh.vertices.size()) {
                throw OutputError("io", path, "", "a triangle refers to a vertex beyond the mesh");
            }
        }
    }
}

// The glTF 2.0 document and its one buffer: positions (float VEC3), vertex colours when present
// (normalised unsigned byte VEC4, glTF 3.7.2.1), triangle indices (unsigned int).
std::pair<nlohmann::json, std::string> gltf_document(const TriangleMesh& mesh) {
    using nlohmann::json;
    std::string buffer;
    Vec3f lo = Vec3f::Constant(std::numeric_limits<float>::max()), hi = -lo;
    for (const auto& v : mesh.vertices) {
        for (int k = 0; k < 3; ++k) put_float(buffer, v[k]);
        lo = lo.cwiseMin(v);
        hi = hi.cwiseMax(v);
    }
    if (mesh.vertices.empty()) lo = hi = Vec3f::Zero();
    json views = json::array(), accessors = json::array();
    auto n = static_cast<std::uint64_t>(mesh.vertices.size());
    views.push_back(
        {{"buffer", 0}, {"byteOffset", 0}, {"byteLength", buffer.size()}, {"target", 34962}});
    accessors.push_back({{"bufferView", 0},
                         {"componentType", 5126},
                         {"count", n},
                         {"type", "VEC3"},
                         {"min", {lo.x(), lo.y(), lo.z()}},
                         {"max", {hi.x(), hi.y(), hi.z()}}});
    json attributes = {{"POSITION", 0}};
    if (!mesh.vertex_colors.empty() && mesh.vertex_colors.size() == mesh.vertices.size()) {
        const std::size_t start = buffer.size();
        for (const auto& c : mesh.vertex_colors) {
            buffer.append(reinterpret_cast<const char*>(c.data()), 3);
            buffer.push_back(static_cast<char>(255));
        }
        views.push_back({{"buffer", 0},
                         {"byteOffset", start},
                         {"byteLength", buffer.size() - start},
                         {"target", 34962}});
        accessors.push_back({{"bufferView", 1},
                             {"componentType", 5121},
                             {"normalized", true},
                             {"count", n},
                             {"type", "VEC4"}});
        attributes["COLOR_0"] = 1;
    }
    const std::size_t start = buffer.size();
    for (const auto& t : mesh.triangles) {
        for (auto v : t) put32(buffer, v);
    }
    views.push_back({{"buffer", 0},
                     {"byteOffset", start},
                     {"byteLength", buffer.size() - start},
                     {"target", 34963}});
    accessors.push_back({{"bufferView", views.size() - 1},
                         {"componentType", 5125},
                         {"count", 3 * static_cast<std::uint64_t>(mesh.triangles.size())},
                         {"type", "SCALAR"}});
    json doc = {
        {"asset", {{"version", "2.0"}, {"generator", "floorscan"}}},
        {"scene", 0},
        {"scenes", json::array({{{"nodes", {0}}}})},
        {"nodes", json::array({{{"mesh", 0}, {"name", "scan"}}})},
        {"meshes", json::array({{{"primitives", json::array({{{"attributes", attributes},
                                                              {"indices", accessors.size() - 1},
                                                              {"mode", 4}}})}}})},
        {"accessors", accessors},
        {"bufferViews", views},
        {"buffers", json::array({{{"byteLength", buffer.size()}}})}};
    return {doc, buffer};
}

// An aiScene holding `mesh`, split into parts of at most `max_vertices` vertices (3DS indices
// are 16-bit). The scene owns everything it points to.
std::unique_ptr<aiScene> assimp_scene(const TriangleMesh& mesh, std::size_t max_vertices) {
    auto scene = std::make_unique<aiScene>();
    std::vector<aiMesh*> parts;
    std::size_t t = 0;
    while (t < mesh.triangles.size()) {
        std::map<std::uint32_t, unsigned> local;
        std::vector<std::array<unsigned, 3>> faces;
        for (; t < mesh.triangles.size() && local.size() + 3 <= max_vertices; ++t) {
            std::array<unsigned, 3> f{};
            for (int k = 0; k < 3; ++k) {
                auto it = local.emplace(mesh.triangles[t][k], local.size()).first;
                f[k] = it->second;
            }
            faces.push_back(f);
        }
        auto* m = new aiMesh();
        m->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
        m->mNumVertices = static_cast<unsigned>(local.size());
        m->mVertices = new aiVector3D[local.size()];
        for (const auto& [global, index] : local) {
            const Vec3f& v = mesh.vertices[global];
            m->mVertices[index] = aiVector3D(v.x(), v.y(), v.z());
        }
        m->mNumFaces = static_cast<unsigned>(faces.size());
        m->mFaces = new aiFace[faces.size()];
        for (std::size_t f = 0; f < faces.size(); ++f) {
            m->mFaces[f].mNumIndices = 3;
            m->mFaces[f].mIndices = new unsigned[3]{faces[f][0], faces[f][1], faces[f][2]};
        }
        parts.push_back(m);
    }
    scene->mNumMeshes = static_cast<unsigned>(parts.size());
    scene->mMeshes = new aiMesh*[parts.size() + 1];
    std::copy(parts.begin(), parts.end(), scene->mMeshes);
    scene->mNumMaterials = 1;
    scene->mMaterials = new aiMaterial* [1] { new aiMaterial() };
    scene->mRootNode = new aiNode("scan");
    scene->mRootNode->mNumMeshes = scene->mNumMeshes;
    scene->mRootNode->mMeshes = new unsigned[parts.size() + 1];
    for (unsigned k = 0; k < scene->mNumMeshes; ++k) scene->mRootNode->mMeshes[k] = k;
    return scene;
}

std::string replace_once(std::string text, const std::string& from, const std::string& to,
                         const std::string& path) {
    auto at = text.find(from);
    if (at == std::string::npos) {
        throw OutputError("io", path, "", "Assimp's COLLADA exporter wrote no " + from);
    }
    return text.replace(at, from.size(), to);
}

void write_with_assimp(const std::string& path, const TriangleMesh& mesh, const char* format_id,
                       const MeshWriteOptions& options) {
    std::unique_ptr<aiScene> scene =
        assimp_scene(mesh, std::string(format_id) == "3ds" ? 65535 : (1u << 31));
    Assimp::Exporter exporter;
    const aiExportDataBlob* blob = exporter.ExportToBlob(scene.get(), format_id);
    if (!blob || !blob->data) {
        throw OutputError("io", path, "",
                          std::string("Assimp cannot write it: ") + exporter.GetErrorString());
    }
    std::string data(static_cast<const char*>(blob->data), blob->size);
    if (std::string(format_id) == "collada") {
        // Assimp writes metres and Y_UP whatever the data is; the <asset> records what it is.
        char unit[64];
        std::snprintf(unit, sizeof unit, "meter=\"%.9g\"", options.unit_to_m);
        data = replace_once(data, "meter=\"1\"", unit, path);
        if (options.up == "+z") {
            data = replace_once(data, "<up_axis>Y_UP</up_axis>", "<up_axis>Z_UP</up_axis>", path);
        }
    }
    write_file_atomic(path, data);
}

}  // namespace

void MeshWriteOptions::validate(const std::string& format) const {
    if (up != "+y" && up != "+z") throw UsageError("io", "", "up", "expected +y or +z");
    if (!(unit_to_m > 0) || !std::isfinite(unit_to_m))
        throw UsageError("io", "", "unit_to_m", "must be positive");
    if ((format == "glb" || format == "gltf") && (up != "+y" || unit_to_m != 1.0)) {
        throw UsageError("io", "", "--format",
                         "glTF is y up and in metres by its specification; write it with --up +y "
                         "and --units m");
    }
}

std::vector<std::string> mesh_file_formats() {
    return {"glb", "gltf", "fbx", "stl", "dae", "3ds", "ply-mesh"};
}

void write_mesh(const std::string& path, const TriangleMesh& mesh, const std::string& format,
                const MeshWriteOptions& options) {
    options.validate(format);
    check_mesh(path, mesh);
    if (format == "glb" || format == "gltf") {
        write_gltf(path, mesh, format == "glb");
    } else if (format == "fbx") {
        write_fbx(path, mesh, options);
    } else if (format == "stl") {
        write_stl(path, mesh);
    } else if (format == "dae") {
        write_with_assimp(path, mesh, "collada", options);
    } else if (format == "3ds") {
        write_with_assimp(path, mesh, "3ds", options);
    } else if (format == "ply-mesh") {
        write_ply_mesh(path, mesh);
    } else {
        throw UsageError("io", path, "", "unknown mesh format \"" + format + "\"");
    }
}

void write_gltf(const std::string& path, const TriangleMesh& mesh, bool binary) {
    check_mesh(path, mesh);
    auto [doc, buffer] = gltf_document(mesh);
    if (!binary) {
        doc["buffers"][0]["uri"] = "data:application/octet-stream;base64," + base64(buffer);
        write_file_atomic(path, doc.dump() + "\n");
        return;
    }
    // GLB (glTF 2.0, section 4.4): a 12-byte header, the JSON chunk padded with spaces and the
    // BIN chunk padded with zeros to 4 bytes.
    std::string json = doc.dump();
    json.append((4 - json.size() % 4) % 4, ' ');
    buffer.append((4 - buffer.size() % 4) % 4, '\0');
    std::string out = "glTF";
    put32(out, 2);
    put32(out, static_cast<std::uint32_t>(12 + 8 + json.size() + 8 + buffer.size()));
    put32(out, static_cast<std::uint32_t>(json.size()));
    put32(out, 0x4E4F534A);  // "JSON"
    out += json;
    put32(out, static_cast<std::uint32_t>(buffer.size()));
    put32(out, 0x004E4942);  // "BIN\0"
    out += buffer;
    write_file_atomic(path, out);
}

void write_stl(const std::string& path, const TriangleMesh& mesh) {
    check_mesh(path, mesh);
    // An 80-byte header that must not start with "solid" (the ASCII form's keyword).
    std::string out = "binary STL written by floorscan";
    out.resize(80, ' ');
    put32(out, static_cast<std::uint32_t>(mesh.triangles.size()));
    for (const auto& t : mesh.triangles) {
        const Vec3f &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
        Vec3f n = (b - a).cross(c - a);
        if (n.norm() > 0) n.normalize();
        for (const Vec3f* v : {static_cast<const Vec3f*>(&n), &a, &b, &c}) {
            for (int k = 0; k < 3; ++k) put_float(out, (*v)[k]);
        }
        out.append(2, '\0');
    }
    write_file_atomic(path, out);
}

}  // namespace floorscan::io
