#include "floorscan/io/writers.h"

#include <gtest/gtest.h>
#include <lzf.h>

#include <cstring>
#include <filesystem>
#include <string>

#include "floorscan/core/error.h"
#include "support/test_support.h"

namespace floorscan::io {
namespace {

using floorscan::testing::read_text;
using floorscan::testing::temp_dir;

PointCloud sample_cloud(bool attributes) {
    PointCloud c;
    c.positions = {{1.5f, -2.25f, 3.0f}, {0.125f, 1e-3f, -7.0f}};
    if (attributes) {
        c.normals = {{0, 0, 1}, {1, 0, 0}};
        c.colors = {Rgb8{255, 128, 0}, Rgb8{1, 2, 3}};
        c.intensities = {0.5f, 42.0f};
    }
    return c;
}

std::size_t header_end(const std::string& text, const std::string& marker) {
    auto pos = text.find(marker);
    EXPECT_NE(pos, std::string::npos);
    return pos + marker.size();
}

float float_at(const std::string& s, std::size_t off) {
    float v;
    std::memcpy(&v, s.data() + off, 4);
    return v;
}

TEST(WritePly, BinaryLittleEndianLayout) {
    auto path = temp_dir("ply") + "/c.ply";
    write_ply(path, sample_cloud(true));
    auto text = read_text(path);
    EXPECT_EQ(text.rfind("ply\nformat binary_little_endian 1.0\n", 0), 0u);
    EXPECT_NE(text.find("element vertex 2\n"), std::string::npos);
    EXPECT_NE(text.find("property float nx\n"), std::string::npos);
    EXPECT_NE(text.find("property uchar red\n"), std::string::npos);
    EXPECT_NE(text.find("property float intensity\n"), std::string::npos);
    auto body = header_end(text, "end_header\n");
    // x y z nx ny nz (6 floats), rgb (3 bytes), intensity (1 float) per point.
    ASSERT_EQ(text.size() - body, 2u * (6 * 4 + 3 + 4));
    EXPECT_FLOAT_EQ(float_at(text, body), 1.5f);
    EXPECT_FLOAT_EQ(float_at(text, body + 4), -2.25f);
    EXPECT_EQ(static_cast<unsigned char>(text[body + 24]), 255u);
    EXPECT_FLOAT_EQ(float_at(text, body + 27), 0.5f);
}

TEST(WritePly, BigEndianSwapsBytes) {
    auto path = temp_dir("ply") + "/c.ply";
    write_ply(path, sample_cloud(false), PlyEncoding::kBinaryBigEndian);
    auto text = read_text(path);
    EXPECT_NE(text.find("format binary_big_endian 1.0\n"), std::string::npos);
    auto body = header_end(text, "end_header\n");
    ASSERT_EQ(text.size() - body, 2u * 12);
    std::uint32_t bits;
    std::memcpy(&bits, text.data() + body, 4);
    bits = __builtin_bswap32(bits);
    float x;
    std::memcpy(&x, &bits, 4);
    EXPECT_FLOAT_EQ(x, 1.5f);
}

TEST(WritePly, AsciiLines) {
    auto path = temp_dir("ply") + "/c.ply";
    write_ply(path, sample_cloud(true), PlyEncoding::kAscii);
    auto text = read_text(path);
    auto body = header_end(text, "end_header\n");
    EXPECT_EQ(text.substr(body),
              "1.5 -2.25 3 0 0 1 255 128 0 0.5\n0.125 0.001 -7 1 0 0 1 2 3 42\n");
}

TEST(WritePly, OriginWrittenAsDoubles) {
    auto path = temp_dir("ply") + "/c.ply";
    PointCloud c;
    c.origin = Vec3d(500000.0, 4000000.0, 10.0);
    c.positions = {{0.25f, 0.5f, 1.0f}};
    write_ply(path, c, PlyEncoding::kAscii);
    auto text = read_text(path);
    EXPECT_NE(text.find("property double x\n"), std::string::npos);
    EXPECT_EQ(text.substr(header_end(text, "end_header\n")), "500000.25 4000000.5 11\n");
}

TEST(WritePly, MeshHasFaceElement) {
    auto path = temp_dir("ply") + "/m.ply";
    TriangleMesh m;
    m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    m.triangles = {{0, 1, 2}};
    write_ply_mesh(path, m, PlyEncoding::kAscii);
    auto text = read_text(path);
    EXPECT_NE(text.find("element face 1\nproperty list uchar int vertex_indices\n"),
              std::string::npos);
    EXPECT_EQ(text.substr(header_end(text, "end_header\n")), "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");

    write_ply_mesh(path, m);
    text = read_text(path);
    auto body = header_end(text, "end_header\n");
    ASSERT_EQ(text.size() - body, 3u * 12 + 1 + 12);
    EXPECT_EQ(text[body + 36], 3);
}

TEST(WritePly, MeshWithBadIndexIsRefused) {
    auto path = temp_dir("ply") + "/m.ply";
    TriangleMesh m;
    m.vertices = {{0, 0, 0}};
    m.triangles = {{0, 1, 2}};
    EXPECT_THROW(write_ply_mesh(path, m), UsageError);
    EXPECT_FALSE(std::filesystem::exists(path));
}

TEST(WritePcd, HeaderAndBinary) {
    auto path = temp_dir("pcd") + "/c.pcd";
    write_pcd(path, sample_cloud(true));
    auto text = read_text(path);
    EXPECT_NE(text.find("FIELDS x y z normal_x normal_y normal_z rgb intensity\n"),
              std::string::npos);
    EXPECT_NE(text.find("SIZE 4 4 4 4 4 4 4 4\nTYPE F F F F F F F F\nCOUNT 1 1 1 1 1 1 1 1\n"),
              std::string::npos);
    EXPECT_NE(text.find("WIDTH 2\nHEIGHT 1\n"), std::string::npos);
    auto body = header_end(text, "DATA binary\n");
    ASSERT_EQ(text.size() - body, 2u * 32);
    std::uint32_t rgb;
    std::memcpy(&rgb, text.data() + body + 24, 4);
    EXPECT_EQ(rgb, 0x00FF8000u);
}

TEST(WritePcd, AsciiPacksColourAsInteger) {
    auto path = temp_dir("pcd") + "/c.pcd";
    write_pcd(path, sample_cloud(true), PcdEncoding::kAscii);
    auto text = read_text(path);
    EXPECT_EQ(text.substr(header_end(text, "DATA ascii\n")),
              "1.5 -2.25 3 0 0 1 16744448 0.5\n0.125 0.001 -7 1 0 0 66051 42\n");
}

TEST(WritePcd, BinaryCompressedIsColumnMajorLzf) {
    auto path = temp_dir("pcd") + "/c.pcd";
    write_pcd(path, sample_cloud(false), PcdEncoding::kBinaryCompressed);
    auto text = read_text(path);
    auto body = header_end(text, "DATA binary_compressed\n");
    std::uint32_t sizes[2];
    std::memcpy(sizes, text.data() + body, 8);
    ASSERT_EQ(sizes[1], 2u * 12);
    ASSERT_EQ(text.size() - body - 8, sizes[0]);
    char raw[24];
    ASSERT_EQ(lzf_decompress(text.data() + body + 8, sizes[0], raw, sizeof raw), 24u);
    EXPECT_FLOAT_EQ(float_at(std::string(raw, 24), 0), 1.5f);    // x0
    EXPECT_FLOAT_EQ(float_at(std::string(raw, 24), 4), 0.125f);  // x1
    EXPECT_FLOAT_EQ(float_at(std::string(raw, 24), 8), -2.25f);  // y0
}

TEST(WritePcd, InconsistentCloudIsRefused) {
    auto path = temp_dir("pcd") + "/c.pcd";
    PointCloud c = sample_cloud(false);
    c.intensities = {1.0f};
    EXPECT_THROW(write_pcd(path, c), UsageError);
    EXPECT_FALSE(std::filesystem::exists(path));
}

}  // namespace
}  // namespace floorscan::io
