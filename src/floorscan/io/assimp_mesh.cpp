#include <assimp/DefaultIOSystem.h>
#include <assimp/config.h>
#include <assimp/metadata.h>
#include <assimp/scene.h>

#include <Eigen/Core>
#include <algorithm>
#include <assimp/Importer.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <pugixml.hpp>
#include <string>

#include "floorscan/core/error.h"
#include "floorscan/core/log.h"
#include "floorscan/io/formats.h"
#include "floorscan/io/gz_input.h"

// glTF 2.0 / GLB, FBX, STL, COLLADA and 3DS meshes through Assimp. Only the geometry is taken:
// every mesh of every node, placed by the node transforms (composed in double precision), its
// polygons fanned into triangles; points and lines are kept as points when the file has no faces
// at all (glTF point clouds). Units and the up axis are taken from the file where its format
// declares them (docs/inputs.md, "Mesh formats through Assimp").
namespace floorscan::io::detail {

namespace {

const char* virtual_extension(Format format) {
    switch (format) {
        case Format::kGltf:
            return "gltf";
        case Format::kGlb:
            return "glb";
        case Format::kFbx:
            return "fbx";
        case Format::kStl:
            return "stl";
        case Format::kDae:
            return "dae";
        case Format::k3ds:
            return "3ds";
        case Format::kObj:
            return "obj";
        default:
            return "ply";
    }
}

// Assimp picks its importer by the file name's extension, so the file is opened under a name
// whose extension is the format detected by content (a .bin that is a GLB still reads); every
// other name (a glTF's external buffers) resolves as usual, beside that name. Nothing is ever
// opened for writing.
class ScanIOSystem : public Assimp::DefaultIOSystem {
public:
    ScanIOSystem(std::string virtual_name, std::string data_path)
        : virtual_name_(std::move(virtual_name)), data_path_(std::move(data_path)) {}
    bool Exists(const char* file) const override {
        return DefaultIOSystem::Exists(map(file).c_str());
    }
    Assimp::IOStream* Open(const char* file, const char* mode) override {
        const std::string m = mode ? mode : "rb";
        if (m.find_first_of("wa+") != std::string::npos) return nullptr;
        return DefaultIOSystem::Open(map(file).c_str(), "rb");
    }

private:
    std::string map(const char* file) const {
        return file && virtual_name_ == file ? data_path_ : std::string(file ? file : "");
    }
    std::string virtual_name_;
    std::string data_path_;
};

bool metadata_number(const aiScene& scene, const char* key, double& value) {
    if (!scene.mMetaData) return false;
    const aiMetadata& m = *scene.mMetaData;
    for (unsigned k = 0; k < m.mNumProperties; ++k) {
        if (std::string(m.mKeys[k].C_Str()) != key || !m.mValues[k].mData) continue;
        const aiMetadataEntry& e = m.mValues[k];
        switch (e.mType) {
            case AI_INT32:
                value = *static_cast<const std::int32_t*>(e.mData);
                return true;
            case AI_UINT64:
                value = static_cast<double>(*static_cast<const std::uint64_t*>(e.mData));
                return true;
            case AI_FLOAT:
                value = *static_cast<const float*>(e.mData);
                return true;
            case AI_DOUBLE:
                value = *static_cast<const double*>(e.mData);
                return true;
            default:
                return false;
        }
    }
    return false;
}

std::string metadata_text(const aiScene& scene, const char* key) {
    aiString s;
    if (scene.mMetaData && scene.mMetaData->Get(key, s)) return s.C_Str();
    return "";
}

// FBX GlobalSettings: UpAxis 0/1/2 with UpAxisSign +-1, UnitScaleFactor in centimetres per
// unit. Assimp keeps the file's axes and units and reports both as metadata. Assimp's own FBX
// exporter writes UnitScaleFactor 1 whatever the data's units, so its files declare no unit.
void fbx_declarations(const aiScene& scene, FileInfo& info) {
    double axis = -1, sign = 1, unit = 0;
    if (metadata_number(scene, "UpAxis", axis) && axis >= 0 && axis <= 2) {
        metadata_number(scene, "UpAxisSign", sign);
        info.declared_up = std::string(sign < 0 ? "-" : "+") + "xyz"[static_cast<int>(axis)];
        info.declared_up_evidence = "FBX GlobalSettings UpAxis";
    }
    const std::string generator = metadata_text(scene, "SourceAsset_Generator");
    if (metadata_number(scene, "UnitScaleFactor", unit) && std::isfinite(unit) && unit > 0 &&
        generator.find("Open Asset Import Library") == std::string::npos) {
        info.unit_to_m = unit / 100.0;
        info.unit_evidence = "FBX GlobalSettings UnitScaleFactor " + log::str(unit) + " cm/unit";
    }
}

// COLLADA <asset>: <unit meter="..."/> (1 when absent) and <up_axis> (Y_UP when absent), from
// the start of the document, where <asset> opens it (COLLADA 1.4, 5-19).
struct ColladaAsset {
    double meter = 1.0;
    std::string up = "+y";
};

ColladaAsset collada_asset(const std::string& head) {
    ColladaAsset asset;
    const std::size_t end = head.find("</asset>");
    const std::string a = head.substr(0, end);
    if (auto u = a.find("<unit"); u != std::string::npos) {
        if (auto m = a.find("meter=", u); m != std::string::npos && m + 7 < a.size()) {
            double v = std::strtod(a.c_str() + m + 7, nullptr);
            if (std::isfinite(v) && v > 0) asset.meter = v;
        }
    }
    if (auto u = a.find("<up_axis>"); u != std::string::npos && u + 9 < a.size()) {
        const char axis = a[u + 9];
        if (axis == 'X' || axis == 'Y' || axis == 'Z')
            asset.up = std::string("+") + static_cast<char>(axis - 'A' + 'a');
    }
    return asset;
}

void declarations(const aiScene& scene, const ColladaAsset& collada, FileInfo& info) {
    switch (info.format) {
        case Format::kGltf:
        case Format::kGlb:
            info.declared_up = "+y";
            info.declared_up_evidence = "glTF 2.0 is y up by its specification";
            info.unit_to_m = 1.0;
            info.unit_evidence = "glTF 2.0 is in metres by its specification";
            break;
        case Format::kDae:
            info.declared_up = collada.up;
            info.declared_up_evidence = "COLLADA <up_axis>";
            info.unit_to_m = collada.meter;
            info.unit_evidence = "COLLADA <unit meter> (1 m when absent)";
            break;
        case Format::kFbx:
            fbx_declarations(scene, info);
            break;
        default:
            break;
    }
}

// Assimp turns some formats into its own y-up frame in the root transform; this undoes it, so
// that coordinates stay the file's: 3DS (z up, turned by a quarter turn about x) and COLLADA
// (scaled by <unit meter>; its <up_axis> turn is switched off in import()).
Eigen::Matrix4d undo_assimp_frame(Format format, const ColladaAsset& collada) {
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    if (format == Format::k3ds) {
        m.topLeftCorner<3, 3>() << 1, 0, 0, 0, 0, -1, 0, 1, 0;
    } else if (format == Format::kDae) {
        m.topLeftCorner<3, 3>() /= collada.meter;
    }
    return m;
}

// The geometry of the scene in one mesh. Vertices are placed by the composed node transforms.
class SceneFlattener {
public:
    SceneFlattener(const aiScene& scene, const std::string& path, const Eigen::Matrix4d& root)
        : scene_(scene), path_(path), root_(root) {}

    void run() {
        colors_ = true;
        bool any = false;
        for (unsigned m = 0; m < scene_.mNumMeshes; ++m) {
            const aiMesh* mesh = scene_.mMeshes[m];
            if (!mesh || mesh->mNumVertices == 0) continue;
            any = true;
            colors_ = colors_ && mesh->HasVertexColors(0);
        }
        colors_ = colors_ && any;
        if (scene_.mRootNode) node(*scene_.mRootNode, root_, 0);
    }
    TriangleMesh& mesh() { return mesh_; }
    std::vector<Vec3f>& loose_points() { return points_; }
    bool colors() const { return colors_; }
    std::uint64_t polygons() const { return polygons_; }
    std::uint64_t instances() const { return instances_; }

private:
    static Eigen::Matrix4d matrix(const aiMatrix4x4& m) {
        Eigen::Matrix4d out;
        out << m.a1, m.a2, m.a3, m.a4, m.b1, m.b2, m.b3, m.b4, m.c1, m.c2, m.c3, m.c4, m.d1, m.d2,
            m.d3, m.d4;
        return out;
    }

    void node(const aiNode& n, const Eigen::Matrix4d& parent, int depth) {
        if (depth > 1000) {
            throw FormatError("io", path_, "", "the scene's node hierarchy is deeper than 1000");
        }
        const Eigen::Matrix4d world = parent * matrix(n.mTransformation);
        for (unsigned k = 0; k < n.mNumMeshes; ++k) {
            if (n.mMeshes && n.mMeshes[k] < scene_.mNumMeshes && scene_.mMeshes[n.mMeshes[k]]) {
                add(*scene_.mMeshes[n.mMeshes[k]], world);
            }
        }
        for (unsigned c = 0; c < n.mNumChildren; ++c) {
            if (n.mChildren && n.mChildren[c]) node(*n.mChildren[c], world, depth + 1);
        }
    }

    void add(const aiMesh& m, const Eigen::Matrix4d& world) {
        if (!m.mVertices || m.mNumVertices == 0) return;
        if (mesh_.vertices.size() + m.mNumVertices >= (1ull << 32) - 1) {
            throw FormatError("io", path_, "", "more than 4 billion vertices");
        }
        ++instances_;
        const auto base = static_cast<std::uint32_t>(mesh_.vertices.size());
        const Eigen::Matrix3d linear = world.topLeftCorner<3, 3>();
        const Eigen::Vector3d shift = world.topRightCorner<3, 1>();
        bool faces = false;
        for (unsigned f = 0; f < m.mNumFaces && m.mFaces; ++f)
            faces |= m.mFaces[f].mNumIndices >= 3;
        for (unsigned v = 0; v < m.mNumVertices; ++v) {
            const aiVector3D& p = m.mVertices[v];
            const Vec3f q = (linear * Eigen::Vector3d(p.x, p.y, p.z) + shift).cast<float>();
            mesh_.vertices.push_back(q);
            if (!faces) points_.push_back(q);
            if (colors_) mesh_.vertex_colors.push_back(color(m.mColors[0][v]));
        }
        for (unsigned f = 0; f < m.mNumFaces && m.mFaces; ++f) {
            const aiFace& face = m.mFaces[f];
            if (face.mNumIndices < 3 || !face.mIndices) continue;
            ++polygons_;
            for (unsigned k = 0; k < face.mNumIndices; ++k) {
                if (face.mIndices[k] >= m.mNumVertices) {
                    throw FormatError("io", path_, "",
                                      "a face refers to vertex " +
                                          std::to_string(face.mIndices[k]) + " of a mesh with " +
                                          std::to_string(m.mNumVertices));
                }
            }
            // A fan: exact for the convex polygons that scanners and modellers write.
            for (unsigned k = 1; k + 1 < face.mNumIndices; ++k) {
                mesh_.triangles.push_back({base + face.mIndices[0], base + face.mIndices[k],
                                           base + face.mIndices[k + 1]});
            }
        }
    }

    static Rgb8 color(const aiColor4D& c) {
        auto channel = [](float v) {
            return static_cast<std::uint8_t>(
                std::lround(std::clamp(std::isfinite(v) ? v : 0.0f, 0.0f, 1.0f) * 255.0f));
        };
        return {channel(c.r), channel(c.g), channel(c.b)};
    }

    const aiScene& scene_;
    const std::string& path_;
    const Eigen::Matrix4d root_;
    TriangleMesh mesh_;
    std::vector<Vec3f> points_;
    bool colors_ = false;
    std::uint64_t polygons_ = 0, instances_ = 0;
};

void deliver(const std::vector<Vec3f>& points, const std::vector<Rgb8>& colors, PointSink& sink,
             const ReadOptions& options, FileInfo& info) {
    PointCloud chunk;
    for (std::size_t i = 0; i < points.size(); ++i) {
        if (!points[i].allFinite()) {
            ++info.dropped_invalid;
            continue;
        }
        chunk.positions.push_back(points[i]);
        if (!colors.empty() && options.keep_colors) chunk.colors.push_back(colors[i]);
        if (chunk.size() >= options.chunk_points) {
            info.points += chunk.size();
            sink.consume(chunk);
            chunk.clear();
        }
    }
    if (!chunk.empty()) {
        info.points += chunk.size();
        sink.consume(chunk);
    }
}

// COLLADA's numeric lists checked before Assimp reads them: its parser sizes its buffers by the
// lists' `count` attributes and polygon counts, and a stray byte in a list (a fuzzed or damaged
// file) made it allocate gigabytes. Every array's `count` must match its tokens, every token be a
// number, and a polylist's `<p>` hold its `<vcount>` total times its inputs' stride.
bool is_space(char c) { return c == ' ' || c == '\n' || c == '\t' || c == '\r'; }

// The number of tokens of a COLLADA list, each checked to be a number; `sum`, if given, gets the
// total of an integer list.
std::size_t numeric_tokens(const char* text, bool integers, const std::string& path,
                           const char* element, unsigned long long* sum = nullptr) {
    std::size_t n = 0;
    const char* c = text;
    while (*c) {
        while (is_space(*c)) ++c;
        if (!*c) break;
        char* end = nullptr;
        if (integers) {
            const long long v = std::strtoll(c, &end, 10);
            if (sum && v > 0) *sum += static_cast<unsigned long long>(v);
        } else {
            std::strtod(c, &end);
        }
        if (end == c || (*end && !is_space(*end))) {
            throw FormatError("io", path,
                              std::string("<") + element + "> token " + std::to_string(n + 1),
                              "not a number in a COLLADA list");
        }
        c = end;
        ++n;
    }
    return n;
}

void check_collada_lists(const std::string& path, const std::string& data_path) {
    pugi::xml_document doc;
    if (!doc.load_file(data_path.c_str())) throw FormatError("io", path, "", "not well-formed XML");
    for (const char* name : {"float_array", "int_array"}) {
        for (const auto& x : doc.select_nodes((std::string("//") + name).c_str())) {
            const pugi::xml_node a = x.node();
            const std::size_t n = numeric_tokens(a.child_value(), name[0] == 'i', path, name);
            if (a.attribute("count") && a.attribute("count").as_ullong() != n) {
                throw FormatError(
                    "io", path,
                    std::string("<") + name + " id=\"" + a.attribute("id").value() + "\">",
                    "count " + std::string(a.attribute("count").value()) + " but " +
                        std::to_string(n) + " values");
            }
        }
    }
    for (const auto& x : doc.select_nodes("//polylist | //triangles | //polygons | //lines")) {
        const pugi::xml_node prim = x.node();
        std::size_t stride = 0, corners = 0;
        for (const auto& in : prim.children("input"))
            stride = std::max<std::size_t>(stride, in.attribute("offset").as_ullong() + 1);
        if (const pugi::xml_node vc = prim.child("vcount")) {
            unsigned long long total = 0;
            numeric_tokens(vc.child_value(), true, path, "vcount", &total);
            corners += total;
        }
        std::size_t indices = 0;
        for (const auto& p : prim.children("p"))
            indices += numeric_tokens(p.child_value(), true, path, "p");
        const std::string kind = prim.name();
        if (kind == "triangles" || kind == "lines")
            corners = prim.attribute("count").as_ullong() * (kind == "triangles" ? 3 : 2);
        const bool counted = prim.child("vcount") || kind == "triangles" || kind == "lines";
        if (counted && indices != corners * std::max<std::size_t>(stride, 1)) {
            throw FormatError("io", path, "<" + kind + ">",
                              std::to_string(indices) + " indices for " + std::to_string(corners) +
                                  " corners of " + std::to_string(stride) + " inputs");
        }
    }
}

std::unique_ptr<Assimp::Importer> import(const std::string& path, const std::string& data_path,
                                         Format format) {
    auto importer = std::make_unique<Assimp::Importer>();
    const std::string dir = std::filesystem::path(path).parent_path().string();
    const std::string name =
        (dir.empty() ? std::string(".") : dir) + "/floorscan-input." + virtual_extension(format);
    importer->SetIOHandler(new ScanIOSystem(name, data_path));  // the importer owns it
    importer->SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
    if (format == Format::kDae) check_collada_lists(path, data_path);
    const aiScene* scene = nullptr;
    try {
        scene = importer->ReadFile(name, 0);
    } catch (const std::exception& e) {
        throw FormatError("io", path, "", std::string("Assimp: ") + e.what());
    }
    if (!scene) {
        std::string why = importer->GetErrorString();
        throw FormatError("io", path, "", "Assimp cannot read it: " + (why.empty() ? "?" : why));
    }
    return importer;
}

}  // namespace

void read_assimp(const std::string& path, const std::string& data_path, PointSink& sink,
                 const ReadOptions& options, FileInfo& info) {
    std::unique_ptr<Assimp::Importer> importer = import(path, data_path, info.format);
    const aiScene& scene = *importer->GetScene();
    const ColladaAsset collada = info.format == Format::kDae
                                     ? collada_asset(read_head(data_path, 1u << 16))
                                     : ColladaAsset{};
    declarations(scene, collada, info);
    const std::string generator = metadata_text(scene, "SourceAsset_Generator");
    if (!generator.empty()) info.comments.push_back("generator: " + generator);
    SceneFlattener flat(scene, path, undo_assimp_frame(info.format, collada));
    flat.run();
    importer.reset();  // the scene's memory goes before the points are handed on

    TriangleMesh& mesh = flat.mesh();
    info.faces = flat.polygons();
    info.fields = {"x", "y", "z"};
    if (flat.colors()) info.fields.insert(info.fields.end(), {"red", "green", "blue"});
    info.encoding +=
        (info.encoding.empty() ? "" : ", ") + std::to_string(flat.instances()) + " mesh instances";
    sink.begin(info);
    if (mesh.triangles.empty()) {
        if (flat.loose_points().empty()) {
            throw FormatError("io", path, "", "no vertices in any mesh of the scene");
        }
        deliver(flat.loose_points(), {}, sink, options, info);
    } else {
        deliver(mesh.vertices, mesh.vertex_colors, sink, options, info);
        sink.mesh(std::move(mesh));
    }
    if (info.points == 0) {
        throw InputError(
            "io", path, "",
            "no valid vertices (" + std::to_string(info.dropped_invalid) + " dropped as NaN/Inf)");
    }
    sink.end(info);
}

}  // namespace floorscan::io::detail
