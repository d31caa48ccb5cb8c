#include <gtest/gtest.h>
#include <zlib.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <string>

#include "floorscan/core/error.h"
#include "floorscan/io/mesh_writers.h"
#include "floorscan/io/reader.h"
#include "support/test_support.h"

namespace floorscan::io {
namespace {

using floorscan::testing::read_text;
using floorscan::testing::temp_dir;
using floorscan::testing::write_text;

// A randomised closed box (a room 3-6 m by 2-5 m, 2.4-3 m high) with each face split into a
// grid of triangles, so the test does not hang on one fixed shape.
TriangleMesh random_box(unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    const Vec3f size(3 + 3 * u(rng), 2 + 3 * u(rng), 2.4f + 0.6f * u(rng));
    const Vec3f corner(-5 + 10 * u(rng), -5 + 10 * u(rng), -1 + 2 * u(rng));
    TriangleMesh m;
    const int n = 3;
    for (int axis = 0; axis < 3; ++axis) {
        for (int side = 0; side < 2; ++side) {
            const int a = (axis + 1) % 3, b = (axis + 2) % 3;
            const auto base = static_cast<std::uint32_t>(m.vertices.size());
            for (int i = 0; i <= n; ++i) {
                for (int j = 0; j <= n; ++j) {
                    Vec3f p = corner;
                    p[axis] += side * size[axis];
                    p[a] += size[a] * static_cast<float>(i) / n;
                    p[b] += size[b] * static_cast<float>(j) / n;
                    m.vertices.push_back(p);
                }
            }
            for (int i = 0; i < n; ++i) {
                for (int j = 0; j < n; ++j) {
                    const std::uint32_t v = base + static_cast<std::uint32_t>(i * (n + 1) + j);
                    m.triangles.push_back({v, v + n + 1, v + 1});
                    m.triangles.push_back({v + 1, v + n + 1, v + n + 2});
                }
            }
        }
    }
    return m;
}

// y up: (x, y, z) -> (x, z, -y), as glTF and the simulator's "+y" output have it.
TriangleMesh to_y_up(TriangleMesh m) {
    for (auto& v : m.vertices) v = Vec3f(v.x(), v.z(), -v.y());
    return m;
}

double mesh_area(const TriangleMesh& m) {
    double a = 0;
    for (const auto& t : m.triangles) {
        const Vec3d p = m.vertices[t[0]].cast<double>(), q = m.vertices[t[1]].cast<double>(),
                    r = m.vertices[t[2]].cast<double>();
        a += 0.5 * (q - p).cross(r - p).norm();
    }
    return a;
}

// Every triangle read comes back with the same corners (to float precision).
void expect_same_triangles(const TriangleMesh& written, const TriangleMesh& read,
                           double scale = 1.0) {
    ASSERT_EQ(read.triangles.size(), written.triangles.size());
    EXPECT_NEAR(mesh_area(read) * scale * scale, mesh_area(written), 1e-4 * mesh_area(written));
    for (std::size_t t = 0; t < written.triangles.size(); ++t) {
        for (int k = 0; k < 3; ++k) {
            const Vec3f a = written.vertices[written.triangles[t][k]];
            const Vec3f b = read.vertices[read.triangles[t][k]] * static_cast<float>(scale);
            ASSERT_LT((a - b).norm(), 1e-4f) << "triangle " << t << " corner " << k;
        }
    }
}

TEST(AssimpMesh, EveryWrittenFormatReadsBackWithItsDeclarations) {
    struct Case {
        const char* format;
        const char* file;
        Format detected;
        bool y_up;
        const char* declared_up;
        const char* encoding;
    };
    const Case cases[] = {
        {"glb", "room.glb", Format::kGlb, true, "+y", "binary"},
        {"gltf", "room.gltf", Format::kGltf, true, "+y", "JSON"},
        {"fbx", "room.fbx", Format::kFbx, false, "+z", "binary"},
        {"stl", "room.stl", Format::kStl, false, "", "binary"},
        {"dae", "room.dae", Format::kDae, false, "+z", "XML"},
        {"3ds", "room.3ds", Format::k3ds, false, "", "binary"},
    };
    auto dir = temp_dir("formats");
    for (unsigned seed = 1; seed <= 3; ++seed) {
        for (const Case& c : cases) {
            SCOPED_TRACE(std::string(c.format) + " seed " + std::to_string(seed));
            const TriangleMesh mesh = c.y_up ? to_y_up(random_box(seed)) : random_box(seed);
            MeshWriteOptions options;
            options.up = c.y_up ? "+y" : "+z";
            const std::string path = dir + "/" + c.file;
            write_mesh(path, mesh, c.format, options);
            EXPECT_EQ(detect_format(path), c.detected);
            Scan s = read_scan(path);
            EXPECT_EQ(s.info.format, c.detected);
            EXPECT_EQ(s.info.declared_up, c.declared_up);
            EXPECT_EQ(s.info.encoding.rfind(c.encoding, 0), 0u) << s.info.encoding;
            EXPECT_EQ(s.info.faces, mesh.triangles.size());
            ASSERT_TRUE(s.mesh.has_value());
            expect_same_triangles(mesh, *s.mesh);
            EXPECT_EQ(s.cloud.size(), s.mesh->vertices.size());
        }
    }
}

TEST(AssimpMesh, DeclaredUnitsComeFromTheFile) {
    auto dir = temp_dir("units");
    const TriangleMesh metres = random_box(7);
    TriangleMesh centimetres = metres;
    for (auto& v : centimetres.vertices) v *= 100.0f;
    MeshWriteOptions cm;
    cm.unit_to_m = 0.01;
    for (const char* format : {"fbx", "dae"}) {
        SCOPED_TRACE(format);
        const std::string path = dir + "/cm." + format;
        write_mesh(path, centimetres, format, cm);
        Scan s = read_scan(path);
        ASSERT_TRUE(s.info.unit_to_m.has_value()) << "no unit declared";
        EXPECT_NEAR(*s.info.unit_to_m, 0.01, 1e-12);
        EXPECT_FALSE(s.info.unit_evidence.empty());
        ASSERT_TRUE(s.mesh.has_value());
        expect_same_triangles(metres, *s.mesh, 0.01);  // coordinates stay in the file's units
    }
    // glTF is metres by its specification; STL and 3DS declare nothing.
    write_mesh(dir + "/m.glb", to_y_up(metres), "glb", MeshWriteOptions{"+y", 1.0});
    EXPECT_EQ(read_scan(dir + "/m.glb").info.unit_to_m.value_or(0), 1.0);
    write_mesh(dir + "/m.stl", metres, "stl");
    EXPECT_FALSE(read_scan(dir + "/m.stl").info.unit_to_m.has_value());
    EXPECT_THROW(write_mesh(dir + "/bad.glb", metres, "glb"), UsageError);  // +z glTF refused
}

TEST(AssimpMesh, DetectedByContentWhateverTheName) {
    auto dir = temp_dir("names");
    const TriangleMesh mesh = random_box(3);
    write_mesh(dir + "/a.glb", to_y_up(mesh), "glb", MeshWriteOptions{"+y", 1.0});
    write_mesh(dir + "/a.stl", mesh, "stl");
    write_mesh(dir + "/a.3ds", mesh, "3ds");
    write_mesh(dir + "/a.dae", mesh, "dae");
    write_mesh(dir + "/a.fbx", mesh, "fbx");
    write_text(dir + "/glb.bin", read_text(dir + "/a.glb"));
    write_text(dir + "/stl.dat", read_text(dir + "/a.stl"));
    write_text(dir + "/3ds.mesh", read_text(dir + "/a.3ds"));
    write_text(dir + "/dae.xml", read_text(dir + "/a.dae"));
    write_text(dir + "/fbx.ply", read_text(dir + "/a.fbx"));
    EXPECT_EQ(detect_format(dir + "/glb.bin"), Format::kGlb);
    EXPECT_EQ(detect_format(dir + "/stl.dat"), Format::kStl);
    EXPECT_EQ(detect_format(dir + "/3ds.mesh"), Format::k3ds);
    EXPECT_EQ(detect_format(dir + "/dae.xml"), Format::kDae);
    EXPECT_EQ(detect_format(dir + "/fbx.ply"), Format::kFbx);
    for (const char* name : {"glb.bin", "stl.dat", "3ds.mesh", "dae.xml", "fbx.ply"}) {
        SCOPED_TRACE(name);
        Scan s = read_scan(dir + "/" + name);
        ASSERT_TRUE(s.mesh.has_value());
        EXPECT_EQ(s.mesh->triangles.size(), mesh.triangles.size());
    }
    // An ASCII STL (with a binary STL's header word "solid" in it) and a gzipped GLB.
    std::string ascii = "solid box\n";
    for (const auto& t : mesh.triangles) {
        ascii += "facet normal 0 0 0\nouter loop\n";
        for (auto v : t) {
            const Vec3f& p = mesh.vertices[v];
            ascii += "vertex " + std::to_string(p.x()) + " " + std::to_string(p.y()) + " " +
                     std::to_string(p.z()) + "\n";
        }
        ascii += "endloop\nendfacet\n";
    }
    write_text(dir + "/ascii.stl", ascii + "endsolid box\n");
    EXPECT_EQ(detect_format(dir + "/ascii.stl"), Format::kStl);
    Scan s = read_scan(dir + "/ascii.stl");
    EXPECT_EQ(s.info.encoding.rfind("ascii", 0), 0u);
    EXPECT_EQ(s.mesh->triangles.size(), mesh.triangles.size());
    const std::string glb = read_text(dir + "/a.glb");
    gzFile f = gzopen((dir + "/a.glb.gz").c_str(), "wb");
    ASSERT_NE(f, nullptr);
    gzwrite(f, glb.data(), static_cast<unsigned>(glb.size()));
    gzclose(f);
    Scan z = read_scan(dir + "/a.glb.gz");
    EXPECT_TRUE(z.info.gzip);
    EXPECT_EQ(z.info.format, Format::kGlb);
    EXPECT_EQ(z.mesh->triangles.size(), mesh.triangles.size());
}

TEST(AssimpMesh, GltfWithAnExternalBufferAndNodeTransforms) {
    auto dir = temp_dir("external");
    // One triangle in a node translated by (10, 0, 0) and scaled by 2, its buffer beside it.
    std::string bin;
    auto f32 = [&](float v) { bin.append(reinterpret_cast<const char*>(&v), 4); };
    for (float v : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f}) f32(v);
    write_text(dir + "/tri.bin", bin);
    write_text(dir + "/tri.gltf", R"({"asset":{"version":"2.0"},"scene":0,
        "scenes":[{"nodes":[0]}],
        "nodes":[{"children":[1],"translation":[10,0,0]},{"mesh":0,"scale":[2,2,2]}],
        "meshes":[{"primitives":[{"attributes":{"POSITION":0},"mode":4}]}],
        "accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3",
                      "min":[0,0,0],"max":[1,1,0]}],
        "bufferViews":[{"buffer":0,"byteLength":36}],
        "buffers":[{"uri":"tri.bin","byteLength":36}]})");
    Scan s = read_scan(dir + "/tri.gltf");
    ASSERT_TRUE(s.mesh.has_value());
    ASSERT_EQ(s.mesh->triangles.size(), 1u);
    const auto& t = s.mesh->triangles[0];
    EXPECT_LT((s.mesh->vertices[t[0]] - Vec3f(10, 0, 0)).norm(), 1e-6f);
    EXPECT_LT((s.mesh->vertices[t[1]] - Vec3f(12, 0, 0)).norm(), 1e-6f);
    EXPECT_LT((s.mesh->vertices[t[2]] - Vec3f(10, 2, 0)).norm(), 1e-6f);
    // The buffer missing is one line naming the file.
    std::remove((dir + "/tri.bin").c_str());
    try {
        read_scan(dir + "/tri.gltf");
        FAIL() << "expected FormatError";
    } catch (const FormatError& e) {
        EXPECT_NE(std::string(e.what()).find("tri.gltf"), std::string::npos) << e.what();
    }
}

TEST(AssimpMesh, BrokenFilesAreOneClearError) {
    auto dir = temp_dir("broken");
    const TriangleMesh mesh = random_box(5);
    write_mesh(dir + "/a.glb", to_y_up(mesh), "glb", MeshWriteOptions{"+y", 1.0});
    write_mesh(dir + "/a.fbx", mesh, "fbx");
    write_mesh(dir + "/a.dae", mesh, "dae");
    for (const char* name : {"a.glb", "a.fbx", "a.dae"}) {
        SCOPED_TRACE(name);
        const std::string full = read_text(dir + "/" + name);
        const std::string cut = dir + "/cut-" + name;
        write_text(cut, full.substr(0, full.size() / 2));
        EXPECT_THROW(read_scan(cut), Error);
    }
    write_text(dir + "/empty.gltf", R"({"asset":{"version":"2.0"},"scenes":[{"nodes":[]}]})");
    EXPECT_THROW(read_scan(dir + "/empty.gltf"), FormatError);
}

TEST(AssimpMesh, DamagedColladaListsAreRefusedBeforeAssimpReadsThem) {
    // One stray byte in a <p> list made Assimp allocate gigabytes (found by mesh_fuzz).
    auto dir = temp_dir("collada_lists");
    write_mesh(dir + "/a.dae", random_box(5), "dae");
    const std::string good = read_text(dir + "/a.dae");
    EXPECT_NO_THROW(read_scan(dir + "/a.dae"));
    const std::size_t p = good.find("<p>");
    ASSERT_NE(p, std::string::npos);
    const std::size_t space = good.find(' ', p);
    std::string stray = good;
    stray.replace(space, 1, "\xd7");  // "65×67": two indices run together
    write_text(dir + "/stray.dae", stray);
    std::string counted = good;
    const std::size_t count = counted.find("count=\"", counted.find("<float_array"));
    counted.insert(count + 7, "999999");
    write_text(dir + "/count.dae", counted);
    for (const char* name : {"stray.dae", "count.dae"}) {
        SCOPED_TRACE(name);
        try {
            read_scan(dir + "/" + name);
            FAIL() << "expected FormatError";
        } catch (const FormatError& e) {
            EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
        }
    }
}

}  // namespace
}  // namespace floorscan::io
