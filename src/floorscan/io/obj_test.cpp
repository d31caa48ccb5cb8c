#include <gtest/gtest.h>

#include <string>

#include "floorscan/core/error.h"
#include "floorscan/io/reader.h"
#include "floorscan/io/text_writers.h"
#include "support/test_support.h"

namespace floorscan::io {
namespace {

using floorscan::testing::temp_dir;
using floorscan::testing::write_text;

TEST(Obj, QuadsNegativeIndicesAndCornerForms) {
    auto dir = temp_dir("obj");
    write_text(dir + "/m.obj",
               "# a unit square and a triangle\n"
               "mtllib m.mtl\n"
               "o square\n"
               "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
               "vt 0 0\nvn 0 0 1\n"
               "g top\n"
               "usemtl white\n"
               "f 1/1/1 2/1/1 3/1/1 4/1/1\n"
               "o tri\n"
               "v 0 0 1\nv 1 0 1\nv 0 1 1\n"
               "g a b\n"
               "f -3//1 -2//1 -1//1\n"
               "f 5/1 6/1 7/1\n");
    EXPECT_EQ(detect_format(dir + "/m.obj"), Format::kObj);
    Scan s = read_scan(dir + "/m.obj");
    EXPECT_EQ(s.info.format, Format::kObj);
    EXPECT_EQ(s.cloud.size(), 7u);
    EXPECT_EQ(s.info.points, 7u);
    EXPECT_EQ(s.info.faces, 3u);
    ASSERT_TRUE(s.mesh.has_value());
    ASSERT_EQ(s.mesh->triangles.size(), 4u);  // the quad becomes two triangles
    EXPECT_EQ(s.mesh->triangles[0], (std::array<std::uint32_t, 3>{0, 1, 2}));
    EXPECT_EQ(s.mesh->triangles[1], (std::array<std::uint32_t, 3>{0, 2, 3}));
    EXPECT_EQ(s.mesh->triangles[2], (std::array<std::uint32_t, 3>{4, 5, 6}));
    EXPECT_EQ(s.mesh->triangles[3], (std::array<std::uint32_t, 3>{4, 5, 6}));
    EXPECT_NE(s.info.encoding.find("2 objects, 2 groups"), std::string::npos) << s.info.encoding;
}

TEST(Obj, DetectedByContentWithoutExtension) {
    auto dir = temp_dir("objc");
    write_text(dir + "/mesh.dat", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    EXPECT_EQ(detect_format(dir + "/mesh.dat"), Format::kObj);
}

TEST(Obj, VertexColoursAndWriterRoundTrip) {
    auto dir = temp_dir("objrgb");
    TriangleMesh m;
    m.vertices = {Vec3f(0, 0, 0), Vec3f(2, 0, 0), Vec3f(2, 3, 0), Vec3f(0, 3, 0.5f)};
    m.vertex_colors = {Rgb8{255, 0, 0}, Rgb8{0, 255, 0}, Rgb8{0, 0, 255}, Rgb8{10, 20, 30}};
    m.triangles = {{0, 1, 2}, {0, 2, 3}};
    write_obj(dir + "/rt.obj", m);
    Scan s = read_scan(dir + "/rt.obj");
    ASSERT_TRUE(s.mesh.has_value());
    EXPECT_EQ(s.mesh->vertices, m.vertices);
    EXPECT_EQ(s.mesh->triangles, m.triangles);
    ASSERT_EQ(s.mesh->vertex_colors.size(), 4u);
    EXPECT_EQ(s.mesh->vertex_colors[3], m.vertex_colors[3]);
    ASSERT_TRUE(s.cloud.has_colors());
    EXPECT_EQ(s.cloud.colors[1], m.vertex_colors[1]);

    write_text(dir + "/int.obj", "v 0 0 0 200 100 50\nv 1 0 0 0 0 0\nv 0 1 0 1 2 3\n");
    Scan c = read_scan(dir + "/int.obj");
    ASSERT_TRUE(c.cloud.has_colors());
    EXPECT_EQ(c.cloud.colors[0], (Rgb8{200, 100, 50}));
    EXPECT_FALSE(c.mesh.has_value());  // no faces: a point cloud
}

std::string error_of(const std::string& path) {
    try {
        read_scan(path);
    } catch (const FormatError& e) {
        EXPECT_EQ(e.file(), path);
        return e.what();
    }
    ADD_FAILURE() << "no FormatError for " << path;
    return "";
}

TEST(Obj, BadInputNamesTheLine) {
    auto dir = temp_dir("objbad");
    write_text(dir + "/range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n");
    std::string msg = error_of(dir + "/range.obj");
    EXPECT_NE(msg.find("line 4"), std::string::npos) << msg;
    EXPECT_NE(msg.find("vertex 9"), std::string::npos) << msg;
    write_text(dir + "/rel.obj", "v 0 0 0\nv 1 0 0\nf -1 -2 -3\n");
    EXPECT_NE(error_of(dir + "/rel.obj").find("line 3"), std::string::npos);
    write_text(dir + "/two.obj", "v 0 0 0\nv 1 0 0\nf 1 2\n");
    EXPECT_NE(error_of(dir + "/two.obj").find("at least 3 corners"), std::string::npos);
    write_text(dir + "/v.obj", "v 0 zero 0\n");
    EXPECT_NE(error_of(dir + "/v.obj").find("line 1"), std::string::npos);
    write_text(dir + "/zero.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n");
    EXPECT_NE(error_of(dir + "/zero.obj").find("v != 0"), std::string::npos);
    write_text(dir + "/none.obj", "# nothing\ng empty\n");
    EXPECT_NE(error_of(dir + "/none.obj").find("no vertices"), std::string::npos);
    write_text(dir + "/nan.obj", "v nan 0 0\nv 1 1 1\n");
    Scan s = read_scan(dir + "/nan.obj");
    EXPECT_EQ(s.cloud.size(), 1u);
    EXPECT_EQ(s.info.dropped_invalid, 1u);
}

}  // namespace
}  // namespace floorscan::io
