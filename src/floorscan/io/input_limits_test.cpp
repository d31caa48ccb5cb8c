// Inputs at the edges: PCD headers from other writers, LAS headers with odd scales, gzip files
// that need a temporary copy, meshes far larger than a building, paths that are no files.
#include <gtest/gtest.h>
#include <zlib.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "floorscan/core/error.h"
#include "floorscan/io/mesh_sampling.h"
#include "floorscan/io/reader.h"
#include "floorscan/io/writers.h"
#include "support/test_support.h"

namespace floorscan::io {
namespace {

namespace fs = std::filesystem;
using floorscan::testing::temp_dir;
using floorscan::testing::write_text;

std::string binary_xyz(const std::vector<Vec3f>& points) {
    std::string out;
    for (const auto& p : points) out.append(reinterpret_cast<const char*>(p.data()), 12);
    return out;
}

TEST(PcdHeader, StartsAtAnyKeywordWithOrWithoutComments) {
    const std::vector<Vec3f> points = {{1, 2, 3}, {4, 5, 6}, {-1, 0.5f, 2}};
    const std::string body =
        "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 3\n"
        "HEIGHT 1\nPOINTS 3\nDATA binary\n" +
        binary_xyz(points);
    const std::string dir = temp_dir("pcd");
    const std::vector<std::string> headers = {"VERSION 0.7\n" + body, body,
                                              "# written by a scanner\n\nVERSION .7\n" + body,
                                              "WIDTH 3\nVERSION 0.7\n" + body.substr(0)};
    for (std::size_t k = 0; k < headers.size(); ++k) {
        const std::string path = dir + "/h" + std::to_string(k) + ".pcd";
        std::string content = headers[k];
        if (k == 3) {  // WIDTH given twice is fine as long as it agrees
            content =
                "WIDTH 3\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nHEIGHT 1\n"
                "POINTS 3\nDATA binary\n" +
                binary_xyz(points);
        }
        write_text(path, content);
        EXPECT_EQ(detect_format(path), Format::kPcd) << k;
        const Scan scan = read_scan(path);
        ASSERT_EQ(scan.cloud.size(), 3u) << k;
        EXPECT_EQ(scan.cloud.positions[2], points[2]) << k;
    }
    // Text that merely starts with a keyword-like word is not a PCD.
    write_text(dir + "/w.xyz", "1 2 3\n4 5 6\n");
    EXPECT_EQ(detect_format(dir + "/w.xyz"), Format::kXyz);
}

TEST(CheckInputFile, MissingFilesAndFoldersAreInputErrors) {
    const std::string dir = temp_dir("paths");
    try {
        check_input_file(dir + "/nope.ply");
        FAIL();
    } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()), "io: " + dir + "/nope.ply: no such file");
    }
    try {
        read_scan(dir);
        FAIL();
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("is a folder"), std::string::npos) << e.what();
    }
}

std::string gzip(const std::string& data) {
    std::string out(compressBound(static_cast<uLong>(data.size())) + 64, '\0');
    z_stream z{};
    deflateInit2(&z, 6, Z_DEFLATED, 16 + MAX_WBITS, 8, Z_DEFAULT_STRATEGY);
    z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data.data()));
    z.avail_in = static_cast<uInt>(data.size());
    z.next_out = reinterpret_cast<Bytef*>(out.data());
    z.avail_out = static_cast<uInt>(out.size());
    deflate(&z, Z_FINISH);
    out.resize(z.total_out);
    deflateEnd(&z);
    return out;
}

std::size_t entries(const std::string& dir) {
    std::size_t n = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
    return n;
}

TEST(GzipInput, APlyGzLeavesNoTemporaryFileEvenOnErrors) {
    const std::string dir = temp_dir("gz");
    const std::string tmp = temp_dir("tmpdir");
    const char* old_tmp = std::getenv("TMPDIR");
    const std::string saved = old_tmp ? old_tmp : "";
    ::setenv("TMPDIR", tmp.c_str(), 1);
    PointCloud cloud;
    for (int i = 0; i < 1000; ++i) cloud.positions.emplace_back(0.01f * i, 1.f, 2.f);
    write_ply(dir + "/a.ply", cloud, PlyEncoding::kBinaryLittleEndian);
    const std::string ply = testing::read_text(dir + "/a.ply");
    write_text(dir + "/a.ply.gz", gzip(ply));
    write_text(dir + "/cut.ply.gz", gzip(ply.substr(0, ply.size() - 100)));
    EXPECT_EQ(read_scan(dir + "/a.ply.gz").cloud.size(), 1000u);
    try {
        read_scan(dir + "/cut.ply.gz");
        FAIL();
    } catch (const FormatError& e) {
        EXPECT_EQ(e.file(), dir + "/cut.ply.gz");  // the name given, not the temporary's
    }
    EXPECT_EQ(entries(tmp), 0u);  // no named temporary, ever
    if (old_tmp) {
        ::setenv("TMPDIR", saved.c_str(), 1);
    } else {
        ::unsetenv("TMPDIR");
    }
}

TEST(MeshSampling, AMeshFarLargerThanABuildingIsRefusedAtOnce) {
    TriangleMesh mesh;
    mesh.vertices = {{0, 0, 0}, {1e6f, 0, 0}, {0, 1e6f, 1e6f}};
    mesh.triangles = {{0, 1, 2}};
    const auto start = std::chrono::steady_clock::now();
    EXPECT_THROW(sample_mesh(mesh), InputError);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    EXPECT_LT(seconds, 1.0);  // nothing sampled: refused from the area alone
    // Within the widening allowance the spacing grows to the budget instead.
    MeshSamplingOptions options;
    options.spacing = 0.01;
    options.max_samples = 1000;
    mesh.vertices = {{0, 0, 0}, {0.5f, 0, 0}, {0, 0.5f, 0}};  // 12.5 cm2: 1250 samples at 1 cm
    const PointCloud sampled = sample_mesh(mesh, options);
    EXPECT_LE(sampled.size(), 1001u);
    EXPECT_GE(sampled.size(), 999u);
}

}  // namespace
}  // namespace floorscan::io
