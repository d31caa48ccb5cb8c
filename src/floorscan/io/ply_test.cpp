#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "floorscan/core/error.h"
#include "floorscan/io/reader.h"
#include "floorscan/io/writers.h"
#include "support/test_support.h"

namespace floorscan::io {
namespace {

using floorscan::testing::temp_dir;
using floorscan::testing::write_text;

// Appends the bytes of `v`, reversed for big-endian files.
template <typename T>
void put(std::string& out, T v, bool big_endian = false) {
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    if (big_endian) std::reverse(b, b + sizeof(T));
    out.append(b, sizeof(T));
}

std::string file_with(const std::string& name, const std::string& content) {
    auto path = temp_dir("ply") + "/" + name;
    write_text(path, content);
    return path;
}

// Expects read_scan to throw a FormatError whose message names the file and `position`.
void expect_format_error(const std::string& path, const std::string& position,
                         const std::string& what) {
    try {
        read_scan(path);
        FAIL() << "no error for " << path;
    } catch (const FormatError& e) {
        EXPECT_EQ(e.file(), path);
        EXPECT_NE(e.position().find(position), std::string::npos) << e.what();
        EXPECT_NE(e.detail().find(what), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find(path), std::string::npos);
    }
}

TEST(ReadPly, AsciiWithCommentsColoursAndIntensity) {
    auto path = file_with("a.ply",
                          "ply\nformat ascii 1.0\ncomment made by hand\nobj_info scanner 7\n"
                          "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                          "property uchar red\nproperty uchar green\nproperty uchar blue\n"
                          "property float scalar_intensity\nend_header\n"
                          "1 2 3 255 0 10 0.5\n-1.5e2 +4 0.25 1 2 3 7\n\n  7 8 9 0 0 0 1e-1\n");
    auto scan = read_scan(path);
    EXPECT_EQ(scan.info.format, Format::kPly);
    EXPECT_EQ(scan.info.encoding, "ascii");
    EXPECT_EQ(scan.info.declared_points, 3u);
    EXPECT_EQ(scan.info.points, 3u);
    ASSERT_EQ(scan.info.comments.size(), 2u);
    EXPECT_EQ(scan.info.comments[0], "made by hand");
    EXPECT_EQ(scan.info.comments[1], "scanner 7");
    EXPECT_EQ(scan.info.fields.size(), 7u);
    ASSERT_EQ(scan.cloud.size(), 3u);
    EXPECT_FLOAT_EQ(scan.cloud.positions[1].x(), -150.0f);
    EXPECT_FLOAT_EQ(scan.cloud.positions[1].y(), 4.0f);
    ASSERT_TRUE(scan.cloud.has_colors());
    EXPECT_EQ(scan.cloud.colors[0], (Rgb8{255, 0, 10}));
    ASSERT_TRUE(scan.cloud.has_intensities());
    EXPECT_FLOAT_EQ(scan.cloud.intensities[2], 0.1f);
    EXPECT_FALSE(scan.cloud.has_normals());
    EXPECT_FALSE(scan.mesh.has_value());
}

TEST(ReadPly, BinaryMixedTypesXyzNotFirst) {
    std::string s =
        "ply\nformat binary_little_endian 1.0\nelement vertex 2\nproperty int16 label\n"
        "property double x\nproperty uint8 flags\nproperty double y\nproperty double z\n"
        "property float32 nx\nproperty float32 ny\nproperty float32 nz\nproperty float "
        "diffuse_red\n"
        "property float diffuse_green\nproperty float diffuse_blue\nend_header\n";
    for (int i = 0; i < 2; ++i) {
        put<std::int16_t>(s, -3);
        put<double>(s, 1.25 + i);
        put<std::uint8_t>(s, 9);
        put<double>(s, -2.5);
        put<double>(s, 1e-3);
        put<float>(s, 0);
        put<float>(s, 0);
        put<float>(s, 1);
        put<float>(s, 1.0f);
        put<float>(s, 0.5f);
        put<float>(s, 0.0f);
    }
    auto scan = read_scan(file_with("b.ply", s));
    ASSERT_EQ(scan.cloud.size(), 2u);
    EXPECT_TRUE(scan.cloud.origin.isZero());
    EXPECT_FLOAT_EQ(scan.cloud.positions[1].x(), 2.25f);
    EXPECT_FLOAT_EQ(scan.cloud.positions[1].y(), -2.5f);
    EXPECT_FLOAT_EQ(scan.cloud.positions[1].z(), 1e-3f);
    ASSERT_TRUE(scan.cloud.has_normals());
    EXPECT_FLOAT_EQ(scan.cloud.normals[0].z(), 1.0f);
    ASSERT_TRUE(scan.cloud.has_colors());
    EXPECT_EQ(scan.cloud.colors[0], (Rgb8{255, 128, 0}));
}

TEST(ReadPly, BigEndianWithUshortColour) {
    std::string s =
        "ply\r\nformat binary_big_endian 1.0\r\nelement vertex 1\r\nproperty float x\r\n"
        "property float y\r\nproperty float z\r\nproperty ushort red\r\nproperty ushort green\r\n"
        "property ushort blue\r\nproperty int intensity\r\nend_header\r\n";
    put<float>(s, 10.5f, true);
    put<float>(s, -20.0f, true);
    put<float>(s, 3.0f, true);
    put<std::uint16_t>(s, 65535, true);
    put<std::uint16_t>(s, 0, true);
    put<std::uint16_t>(s, 257 * 100, true);
    put<std::int32_t>(s, 1234, true);
    auto scan = read_scan(file_with("be.ply", s));
    EXPECT_EQ(scan.info.encoding, "binary_big_endian");
    ASSERT_EQ(scan.cloud.size(), 1u);
    EXPECT_FLOAT_EQ(scan.cloud.positions[0].x(), 10.5f);
    EXPECT_FLOAT_EQ(scan.cloud.positions[0].y(), -20.0f);
    EXPECT_EQ(scan.cloud.colors[0], (Rgb8{255, 0, 100}));
    EXPECT_FLOAT_EQ(scan.cloud.intensities[0], 1234.0f);
}

TEST(ReadPly, GeoreferencedDoublesKeepPrecisionThroughOrigin) {
    std::string s =
        "ply\nformat binary_little_endian 1.0\nelement vertex 2\nproperty double x\n"
        "property double y\nproperty double z\nend_header\n";
    put<double>(s, 512345.1234);
    put<double>(s, 5412345.5678);
    put<double>(s, 301.25);
    put<double>(s, 512346.0004);
    put<double>(s, 5412344.0);
    put<double>(s, 299.0);
    auto scan = read_scan(file_with("geo.ply", s));
    ASSERT_EQ(scan.cloud.size(), 2u);
    Vec3d p0 = scan.cloud.origin + scan.cloud.positions[0].cast<double>();
    Vec3d p1 = scan.cloud.origin + scan.cloud.positions[1].cast<double>();
    EXPECT_NEAR(p0.x(), 512345.1234, 1e-4);
    EXPECT_NEAR(p0.y(), 5412345.5678, 1e-4);
    EXPECT_NEAR(p1.x(), 512346.0004, 1e-4);
    EXPECT_NEAR(p1.z(), 299.0, 1e-4);
}

std::string mesh_header(const std::string& encoding, const std::string& count_type,
                        const std::string& index_type) {
    return "ply\nformat " + encoding +
           " 1.0\nelement material 1\nproperty uchar ambient_red\nproperty list uchar float "
           "coeffs\nelement vertex 5\nproperty float x\nproperty float y\nproperty float z\n"
           "element face 2\nproperty uchar flags\nproperty list " +
           count_type + " " + index_type +
           " vertex_indices\nproperty list uchar float texcoord\nelement edge 1\n"
           "property int vertex1\nproperty int vertex2\nend_header\n";
}

void check_mesh(const Scan& scan) {
    ASSERT_EQ(scan.cloud.size(), 5u);
    EXPECT_EQ(scan.info.faces, 2u);
    ASSERT_TRUE(scan.mesh.has_value());
    ASSERT_EQ(scan.mesh->vertices.size(), 5u);
    // A quad (0 1 2 3) becomes the fan (0 1 2), (0 2 3); then the triangle (1 4 2).
    ASSERT_EQ(scan.mesh->triangles.size(), 3u);
    EXPECT_EQ(scan.mesh->triangles[0], (std::array<std::uint32_t, 3>{0, 1, 2}));
    EXPECT_EQ(scan.mesh->triangles[1], (std::array<std::uint32_t, 3>{0, 2, 3}));
    EXPECT_EQ(scan.mesh->triangles[2], (std::array<std::uint32_t, 3>{1, 4, 2}));
    EXPECT_FLOAT_EQ(scan.mesh->vertices[4].z(), 2.0f);
    EXPECT_FLOAT_EQ(scan.cloud.positions[4].z(), 2.0f);
}

template <typename Count, typename Index>
std::string binary_mesh(const std::string& count_type, const std::string& index_type, bool be) {
    std::string s =
        mesh_header(be ? "binary_big_endian" : "binary_little_endian", count_type, index_type);
    put<std::uint8_t>(s, 7);
    put<std::uint8_t>(s, 2);
    put<float>(s, 0.5f, be);
    put<float>(s, 0.25f, be);
    const float v[5][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {2, 0, 2}};
    for (const auto& p : v) {
        for (float c : p) put<float>(s, c, be);
    }
    put<std::uint8_t>(s, 1);
    put<Count>(s, 4, be);
    for (Index i : {0, 1, 2, 3}) put<Index>(s, i, be);
    put<std::uint8_t>(s, 0);
    put<std::uint8_t>(s, 1);
    put<Count>(s, 3, be);
    for (Index i : {1, 4, 2}) put<Index>(s, i, be);
    put<std::uint8_t>(s, 2);
    put<float>(s, 0.1f, be);
    put<float>(s, 0.2f, be);
    put<std::int32_t>(s, 0, be);
    put<std::int32_t>(s, 4, be);
    return s;
}

TEST(ReadPly, FacesWithEveryCountAndIndexType) {
    check_mesh(read_scan(
        file_with("m1.ply", binary_mesh<std::uint8_t, std::int32_t>("uchar", "int", false))));
    check_mesh(read_scan(
        file_with("m2.ply", binary_mesh<std::uint8_t, std::uint32_t>("uint8", "uint32", false))));
    check_mesh(read_scan(
        file_with("m3.ply", binary_mesh<std::uint16_t, std::int32_t>("ushort", "int32", false))));
    check_mesh(read_scan(
        file_with("m4.ply", binary_mesh<std::uint16_t, std::uint32_t>("ushort", "uint", true))));
    check_mesh(read_scan(
        file_with("m5.ply", binary_mesh<std::int32_t, std::uint16_t>("int", "ushort", true))));
    check_mesh(read_scan(
        file_with("m6.ply", mesh_header("ascii", "uchar", "int") +
                                "7 2 0.5 0.25\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n2 0 2\n1 4 0 1 2 3 0\n"
                                "1 3 1 4 2 2 0.1 0.2\n0 4\n")));
}

TEST(ReadPly, VertexElementAfterFaces) {
    std::string s =
        "ply\nformat ascii 1.0\nelement face 1\nproperty list uchar uint vertex_index\n"
        "element vertex 3\nproperty float x\nproperty float y\nproperty float z\nend_header\n"
        "3 2 1 0\n0 0 0\n1 0 0\n0 1 0\n";
    auto scan = read_scan(file_with("late.ply", s));
    ASSERT_EQ(scan.cloud.size(), 3u);
    ASSERT_TRUE(scan.mesh.has_value());
    ASSERT_EQ(scan.mesh->triangles.size(), 1u);
    EXPECT_EQ(scan.mesh->triangles[0], (std::array<std::uint32_t, 3>{2, 1, 0}));
}

TEST(ReadPly, InvalidPointsDroppedAndMeshRemapped) {
    std::string s =
        "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
        "property float z\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n"
        "0 0 0\nnan 0 0\n1 0 0\n0 1 inf\n3 0 1 2\n3 0 2 3\n";
    auto scan = read_scan(file_with("nan.ply", s));
    EXPECT_EQ(scan.info.dropped_invalid, 2u);
    EXPECT_EQ(scan.info.points, 2u);
    ASSERT_EQ(scan.cloud.size(), 2u);
    ASSERT_TRUE(scan.mesh.has_value());
    EXPECT_EQ(scan.mesh->vertices.size(), 2u);
    EXPECT_TRUE(scan.mesh->triangles.empty());
}

TEST(ReadPly, BinaryNanDroppedOnFastPath) {
    std::string s =
        "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
        "property float y\nproperty float z\nend_header\n";
    for (float v : {1.f, 2.f, 3.f, NAN, 0.f, 0.f, 4.f, 5.f, 6.f}) put<float>(s, v);
    auto scan = read_scan(file_with("fast.ply", s));
    ASSERT_EQ(scan.cloud.size(), 2u);
    EXPECT_EQ(scan.info.dropped_invalid, 1u);
    EXPECT_FLOAT_EQ(scan.cloud.positions[1].x(), 4.0f);
}

class CountingSink : public PointSink {
public:
    void begin(const FileInfo& info) override { declared = info.declared_points; }
    void consume(const PointCloud& chunk) override {
        ++chunks;
        total += chunk.size();
        max_chunk = std::max(max_chunk, chunk.size());
    }
    void end(const FileInfo& info) override { ended_points = info.points; }
    std::uint64_t declared = 0, total = 0, ended_points = 0;
    std::size_t chunks = 0, max_chunk = 0;
};

TEST(ReadPly, StreamsInChunks) {
    PointCloud c;
    for (int i = 0; i < 1000; ++i) c.positions.emplace_back(i, 0.5f * i, -i);
    auto dir = temp_dir("ply");
    for (auto enc : {PlyEncoding::kBinaryLittleEndian, PlyEncoding::kAscii}) {
        write_ply(dir + "/c.ply", c, enc);
        CountingSink sink;
        ReadOptions options;
        options.chunk_points = 64;
        read_points(dir + "/c.ply", sink, options);
        EXPECT_EQ(sink.declared, 1000u);
        EXPECT_EQ(sink.total, 1000u);
        EXPECT_EQ(sink.ended_points, 1000u);
        EXPECT_EQ(sink.chunks, 16u);
        EXPECT_EQ(sink.max_chunk, 64u);
    }
}

TEST(ReadPly, RoundTripEveryEncoding) {
    PointCloud c;
    for (int i = 0; i < 300; ++i) {
        c.positions.emplace_back(0.001f * i, -3.25f + i, 1e5f / (i + 1));
        c.normals.push_back(Vec3f(i, 1, 0).normalized());
        c.colors.push_back(
            Rgb8{static_cast<std::uint8_t>(i), 7, static_cast<std::uint8_t>(255 - i % 256)});
        c.intensities.push_back(0.25f * i);
    }
    auto dir = temp_dir("ply");
    for (auto enc :
         {PlyEncoding::kBinaryLittleEndian, PlyEncoding::kBinaryBigEndian, PlyEncoding::kAscii}) {
        write_ply(dir + "/rt.ply", c, enc);
        auto scan = read_scan(dir + "/rt.ply");
        ASSERT_EQ(scan.cloud.size(), c.size());
        for (std::size_t i = 0; i < c.size(); ++i) {
            ASSERT_EQ(scan.cloud.positions[i], c.positions[i]) << i;
            ASSERT_EQ(scan.cloud.normals[i], c.normals[i]) << i;
            ASSERT_EQ(scan.cloud.colors[i], c.colors[i]) << i;
            ASSERT_EQ(scan.cloud.intensities[i], c.intensities[i]) << i;
        }
    }
    // Far from zero: the writer stores doubles; the reader restores an origin.
    PointCloud far;
    far.origin = Vec3d(650000.0, 5200000.0, 400.0);
    far.positions = {{0.125f, 0.25f, 0.5f}, {-1.0f, 2.0f, 3.0f}};
    for (auto enc : {PlyEncoding::kBinaryLittleEndian, PlyEncoding::kAscii}) {
        write_ply(dir + "/far.ply", far, enc);
        auto scan = read_scan(dir + "/far.ply");
        ASSERT_EQ(scan.cloud.size(), 2u);
        for (std::size_t i = 0; i < 2; ++i) {
            Vec3d want = far.origin + far.positions[i].cast<double>();
            Vec3d got = scan.cloud.origin + scan.cloud.positions[i].cast<double>();
            EXPECT_LT((want - got).norm(), 1e-6);
        }
    }
}

TEST(ReadPly, MeshRoundTrip) {
    TriangleMesh m;
    m.vertices = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 1}};
    m.triangles = {{0, 1, 2}, {0, 2, 3}};
    m.vertex_colors = {Rgb8{1, 2, 3}, Rgb8{4, 5, 6}, Rgb8{7, 8, 9}, Rgb8{10, 11, 12}};
    auto dir = temp_dir("ply");
    for (auto enc :
         {PlyEncoding::kBinaryLittleEndian, PlyEncoding::kBinaryBigEndian, PlyEncoding::kAscii}) {
        write_ply_mesh(dir + "/m.ply", m, enc);
        auto scan = read_scan(dir + "/m.ply");
        ASSERT_TRUE(scan.mesh.has_value());
        EXPECT_EQ(scan.mesh->vertices, m.vertices);
        EXPECT_EQ(scan.mesh->triangles, m.triangles);
        EXPECT_EQ(scan.mesh->vertex_colors, m.vertex_colors);
        EXPECT_EQ(scan.cloud.positions, m.vertices);
        EXPECT_EQ(scan.info.faces, 2u);
    }
}

TEST(ReadPly, OptionsDropAttributes) {
    PointCloud c;
    c.positions = {{1, 2, 3}};
    c.normals = {{0, 0, 1}};
    c.colors = {Rgb8{1, 2, 3}};
    c.intensities = {5};
    auto path = temp_dir("ply") + "/o.ply";
    write_ply(path, c);
    ReadOptions options;
    options.keep_normals = options.keep_colors = options.keep_intensities = false;
    auto scan = read_scan(path, options);
    ASSERT_EQ(scan.cloud.size(), 1u);
    EXPECT_FALSE(scan.cloud.has_normals() || scan.cloud.has_colors() ||
                 scan.cloud.has_intensities());
}

const std::string kXyzHeader =
    "ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\n"
    "property float y\nproperty float z\nend_header\n";

TEST(ReadPlyErrors, EmptyFile) {
    auto path = file_with("empty.ply", "");
    EXPECT_THROW(read_scan(path), InputError);
}

TEST(ReadPlyErrors, MalformedHeaders) {
    expect_format_error(file_with("h1.ply", "ply\nformat binary_middle_endian 1.0\nend_header\n"),
                        "line 2", "unknown PLY encoding");
    expect_format_error(file_with("h2.ply",
                                  "ply\nformat ascii 1.0\nelement vertex 1\n"
                                  "property float128 x\nend_header\n"),
                        "line 4", "unknown PLY type");
    expect_format_error(
        file_with("h3.ply", "ply\nformat ascii 1.0\nelement vertex -5\nend_header\n"), "line 3",
        "count");
    expect_format_error(file_with("h4.ply",
                                  "ply\nformat ascii 1.0\nelement vertex 1\n"
                                  "property float x\n"),
                        "line 4", "end_header");
    expect_format_error(file_with("h5.ply",
                                  "ply\nformat ascii 1.0\nelement vertex 1\nproperty "
                                  "float x\nproperty float y\nend_header\n1 2\n"),
                        "line 3", "no x, y and z");
    expect_format_error(file_with("h6.ply", "ply\nformat ascii 1.0\nelement face 0\nend_header\n"),
                        "line", "no vertex element");
    expect_format_error(file_with("h7.ply", "ply\nformat ascii 1.0\nfrobnicate\nend_header\n"),
                        "line 3", "unknown header keyword");
    expect_format_error(file_with("h8.ply",
                                  "ply\nformat ascii 1.0\nelement vertex 1\n"
                                  "property list float int x\nend_header\n"),
                        "line 4", "integer");
}

TEST(ReadPlyErrors, TruncatedBinary) {
    std::string s = kXyzHeader;
    for (int i = 0; i < 10; ++i) put<float>(s, 1.0f);  // 4 points need 12 floats
    expect_format_error(file_with("trunc.ply", s), "line 3", "declares 4 rows");
}

TEST(ReadPlyErrors, TruncatedFaces) {
    std::string s =
        "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
        "property float y\nproperty float z\nelement face 2\nproperty list uchar int "
        "vertex_indices\nend_header\n";
    for (int i = 0; i < 9; ++i) put<float>(s, 0.5f * i);
    const std::size_t faces_at = s.size();
    put<std::uint8_t>(s, 3);
    for (int i : {0, 1, 2}) put<std::int32_t>(s, i);
    put<std::uint8_t>(s, 200);  // a list far longer than the rest of the file
    put<std::int32_t>(s, 0);
    expect_format_error(file_with("tf.ply", s), "byte " + std::to_string(faces_at + 13),
                        "beyond the end of the file");
}

TEST(ReadPlyErrors, AbsurdCountRejectedBeforeAllocating) {
    std::string s =
        "ply\nformat binary_little_endian 1.0\nelement vertex 18446744073709551615\n"
        "property float x\nproperty float y\nproperty float z\nend_header\n";
    put<float>(s, 1.0f);
    expect_format_error(file_with("huge.ply", s), "line 3", "declares 18446744073709551615 rows");
    expect_format_error(
        file_with("huge2.ply",
                  "ply\nformat ascii 1.0\nelement vertex 4000000000\nproperty float x\n"
                  "property float y\nproperty float z\nend_header\n1 2 3\n"),
        "line 3", "declares 4000000000 rows");
}

TEST(ReadPlyErrors, EmptyElementsWithHugeCountsDoNotHang) {
    std::string s =
        "ply\nformat binary_little_endian 1.0\nelement nothing 18446744073709551615\n"
        "element vertex 1\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
    put<float>(s, 1.0f);
    put<float>(s, 2.0f);
    put<float>(s, 3.0f);
    EXPECT_EQ(read_scan(file_with("nothing.ply", s)).cloud.size(), 1u);
}

TEST(ReadPlyErrors, AsciiBadValuesAndCounts) {
    const std::string h =
        "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
        "property float z\nend_header\n";
    expect_format_error(file_with("a1.ply", h + "1 2 3\n4 five 6\n"), "line 9", "found \"five\"");
    expect_format_error(file_with("a2.ply", h + "1 2 3\n4 5   \n"), "line 9", "ends in vertex 1");
    expect_format_error(file_with("a3.ply", h + "1 2 3\n4 5 6\n7 8 9\n"), "line 10", "more data");
    expect_format_error(
        file_with("a4.ply",
                  "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty "
                  "float y\nproperty float z\nelement face 1\nproperty list uchar int "
                  "vertex_indices\nend_header\n0 0 0\n3 0 1 2\n"),
        "line 11", "out of range");
    expect_format_error(
        file_with("a5.ply",
                  "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty "
                  "float y\nproperty float z\nelement face 1\nproperty list uchar int "
                  "vertex_indices\nend_header\n0 0 0\n3 0\n"),
        "line 11", "ends inside the list");
}

TEST(ReadPlyErrors, BinaryIndexOutOfRange) {
    std::string s =
        "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
        "property float y\nproperty float z\nelement face 1\nproperty list uchar int "
        "vertex_indices\nend_header\n";
    for (int i = 0; i < 9; ++i) put<float>(s, 0.5f * i);
    put<std::uint8_t>(s, 3);
    put<std::int32_t>(s, 0);
    const std::size_t bad_at = s.size();
    put<std::int32_t>(s, -1);
    put<std::int32_t>(s, 2);
    expect_format_error(file_with("idx.ply", s), "byte " + std::to_string(bad_at), "out of range");
}

TEST(ReadPlyErrors, ZeroValidPointsIsInputError) {
    std::string s = kXyzHeader;
    for (int i = 0; i < 12; ++i) put<float>(s, i % 3 == 0 ? NAN : 1.0f);
    auto path = file_with("allnan.ply", s);
    try {
        read_scan(path);
        FAIL();
    } catch (const FormatError&) {
        FAIL() << "zero valid points is an InputError, not a FormatError";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("no valid points"), std::string::npos);
        EXPECT_NE(std::string(e.what()).find("4 dropped"), std::string::npos);
    }
    EXPECT_THROW(read_scan(file_with("zero.ply",
                                     "ply\nformat ascii 1.0\nelement vertex 0\nproperty "
                                     "float x\nproperty float y\nproperty float z\n"
                                     "end_header\n")),
                 InputError);
}

}  // namespace
}  // namespace floorscan::io
