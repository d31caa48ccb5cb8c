#include <cstring>
#include <string>
#include <vector>

#include "floorscan/core/atomic_file.h"
#include "floorscan/core/error.h"
#include "floorscan/io/mesh_writers.h"

// Binary FBX 7.4: a 27-byte header, then node records, each
//   uint32 end offset (absolute), uint32 property count, uint32 property bytes,
//   uint8 name length, name, properties, nested records, and a 13-byte null record closing
//   the nested list when there is one (or when the record has no properties);
// the top-level list ends with a null record too. Properties are a type code and the value:
// 'I' int32, 'D' double, 'L' int64, 'S' string (uint32 length + bytes), 'd'/'i' arrays (uint32
// count, uint32 encoding 0 = raw, uint32 byte length, the values). All little-endian. The
// content is the least a reader needs for one mesh: the header extension with the version, the
// GlobalSettings with the axes and unit, one Geometry and one Model connected to the scene root.
namespace floorscan::io {

namespace {

class Node {
public:
    explicit Node(std::string name) : name_(std::move(name)) {}

    Node& i32(std::int32_t v) { return raw('I', &v, 4); }
    Node& f64(double v) { return raw('D', &v, 8); }
    Node& i64(std::int64_t v) { return raw('L', &v, 8); }
    Node& str(const std::string& s) {
        props_.push_back('S');
        put32(props_, static_cast<std::uint32_t>(s.size()));
        props_ += s;
        ++count_;
        return *this;
    }
    template <typename T>
    Node& array(char code, const std::vector<T>& values) {
        props_.push_back(code);
        put32(props_, static_cast<std::uint32_t>(values.size()));
        put32(props_, 0);
        put32(props_, static_cast<std::uint32_t>(values.size() * sizeof(T)));
        props_.append(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(T));
        ++count_;
        return *this;
    }
    Node& child(Node node) {
        children_.push_back(std::move(node));
        return children_.back();
    }
    // A Properties70 "P" record: name, type, label, flags, then the value.
    Node& property(const std::string& name, const std::string& type, const std::string& label,
                   std::int32_t value) {
        child(Node("P").str(name).str(type).str(label).str("").i32(value));
        return *this;
    }
    Node& property(const std::string& name, double value) {
        child(Node("P").str(name).str("double").str("Number").str("").f64(value));
        return *this;
    }

    void write(std::string& out) const {
        const std::size_t start = out.size();
        put32(out, 0);  // end offset, filled in below
        put32(out, count_);
        put32(out, static_cast<std::uint32_t>(props_.size()));
        out.push_back(static_cast<char>(name_.size()));
        out += name_;
        out += props_;
        for (const auto& c : children_) c.write(out);
        if (!children_.empty() || count_ == 0) out.append(13, '\0');
        const auto end = static_cast<std::uint32_t>(out.size());
        std::memcpy(&out[start], &end, 4);
    }

    static void put32(std::string& out, std::uint32_t v) {
        for (int k = 0; k < 4; ++k) out.push_back(static_cast<char>((v >> (8 * k)) & 0xFF));
    }

private:
    Node& raw(char code, const void* value, std::size_t bytes) {
        props_.push_back(code);
        props_.append(static_cast<const char*>(value), bytes);
        ++count_;
        return *this;
    }

    std::string name_;
    std::string props_;
    std::uint32_t count_ = 0;
    std::vector<Node> children_;
};

// Binary FBX object names are "Name\0\1Class".
std::string fbx_name(const std::string& name, const std::string& cls) {
    return name + '\0' + '\1' + cls;
}

Node global_settings(const MeshWriteOptions& options) {
    // Right-handed axis systems: y up (front +z, coord +x) or z up (front -y, coord +x).
    const bool z_up = options.up == "+z";
    Node settings("GlobalSettings");
    settings.child(Node("Version").i32(1000));
    Node& p = settings.child(Node("Properties70"));
    p.property("UpAxis", "int", "Integer", z_up ? 2 : 1);
    p.property("UpAxisSign", "int", "Integer", 1);
    p.property("FrontAxis", "int", "Integer", z_up ? 1 : 2);
    p.property("FrontAxisSign", "int", "Integer", z_up ? -1 : 1);
    p.property("CoordAxis", "int", "Integer", 0);
    p.property("CoordAxisSign", "int", "Integer", 1);
    p.property("UnitScaleFactor", 100.0 * options.unit_to_m);  // centimetres per unit
    p.property("OriginalUnitScaleFactor", 100.0 * options.unit_to_m);
    return settings;
}

Node geometry(const TriangleMesh& mesh, std::int64_t id) {
    std::vector<double> vertices;
    vertices.reserve(3 * mesh.vertices.size());
    for (const auto& v : mesh.vertices) vertices.insert(vertices.end(), {v.x(), v.y(), v.z()});
    // The last corner of each polygon is written as -(index + 1).
    std::vector<std::int32_t> corners;
    corners.reserve(3 * mesh.triangles.size());
    for (const auto& t : mesh.triangles) {
        corners.push_back(static_cast<std::int32_t>(t[0]));
        corners.push_back(static_cast<std::int32_t>(t[1]));
        corners.push_back(-static_cast<std::int32_t>(t[2]) - 1);
    }
    Node g("Geometry");
    g.i64(id).str(fbx_name("scan", "Geometry")).str("Mesh");
    g.child(Node("GeometryVersion").i32(124));
    g.child(Node("Vertices")).array('d', vertices);
    g.child(Node("PolygonVertexIndex")).array('i', corners);
    return g;
}

}  // namespace

void write_fbx(const std::string& path, const TriangleMesh& mesh, const MeshWriteOptions& options) {
    // 32-bit offsets and signed 32-bit indices: about 4 GB of file.
    if (24.0 * static_cast<double>(mesh.vertices.size()) +
            12.0 * static_cast<double>(mesh.triangles.size()) >
        4.0e9) {
        throw OutputError("io", path, "", "the mesh is too large for FBX 7.4's 32-bit offsets");
    }
    constexpr std::int64_t kGeometry = 1000001, kModel = 1000002;
    std::vector<Node> top;
    Node header("FBXHeaderExtension");
    header.child(Node("FBXHeaderVersion").i32(1003));
    header.child(Node("FBXVersion").i32(7400));
    header.child(Node("Creator").str("floorscan"));
    top.push_back(std::move(header));
    top.push_back(global_settings(options));
    Node objects("Objects");
    objects.child(geometry(mesh, kGeometry));
    Node& model = objects.child(Node("Model"));
    model.i64(kModel).str(fbx_name("scan", "Model")).str("Mesh");
    model.child(Node("Version").i32(232));
    top.push_back(std::move(objects));
    Node connections("Connections");
    connections.child(Node("C").str("OO").i64(kGeometry).i64(kModel));
    connections.child(Node("C").str("OO").i64(kModel).i64(0));
    top.push_back(std::move(connections));

    std::string out("Kaydara FBX Binary  \0\x1a\0", 23);
    Node::put32(out, 7400);
    for (const auto& node : top) node.write(out);
    out.append(13, '\0');
    write_file_atomic(path, out);
}

}  // namespace floorscan::io
