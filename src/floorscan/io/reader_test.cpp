#include "floorscan/io/reader.h"

#include <gtest/gtest.h>
#include <zlib.h>

#include <string>

#include "floorscan/core/error.h"
#include "floorscan/io/text_writers.h"
#include "floorscan/io/writers.h"
#include "support/test_support.h"

namespace floorscan::io {
namespace {

using floorscan::testing::read_text;
using floorscan::testing::temp_dir;
using floorscan::testing::write_text;

void gzip_file(const std::string& from, const std::string& to) {
    std::string content = read_text(from);
    gzFile f = gzopen(to.c_str(), "wb");
    ASSERT_NE(f, nullptr);
    gzwrite(f, content.data(), static_cast<unsigned>(content.size()));
    gzclose(f);
}

PointCloud small_cloud() {
    PointCloud c;
    for (int i = 0; i < 50; ++i) c.positions.emplace_back(0.1f * i, 1.0f, -0.5f * i);
    return c;
}

TEST(Reader, FormatComesFromContentNotExtension) {
    auto dir = temp_dir("detect");
    PointCloud c = small_cloud();
    write_ply(dir + "/ply.txt", c);
    write_pcd(dir + "/pcd.xyz", c, PcdEncoding::kBinary);
    write_las(dir + "/las.ply", c);
    write_xyz(dir + "/xyz.las.txt", c);
    write_text(dir + "/e57.bin", "ASTM-E57" + std::string(100, '\1'));
    EXPECT_EQ(detect_format(dir + "/ply.txt"), Format::kPly);
    EXPECT_EQ(detect_format(dir + "/pcd.xyz"), Format::kPcd);
    EXPECT_EQ(detect_format(dir + "/las.ply"), Format::kLas);
    EXPECT_EQ(detect_format(dir + "/xyz.las.txt"), Format::kXyz);
    EXPECT_EQ(detect_format(dir + "/e57.bin"), Format::kE57);
    for (const char* name : {"ply.txt", "pcd.xyz", "las.ply", "xyz.las.txt"}) {
        SCOPED_TRACE(name);
        Scan s = read_scan(dir + "/" + name);
        ASSERT_EQ(s.cloud.size(), c.size());
        Vec3d p = s.cloud.origin + s.cloud.positions[49].cast<double>();
        EXPECT_NEAR((p - c.positions[49].cast<double>()).norm(), 0.0, 1e-4);
    }
}

TEST(Reader, GzipWrapsEveryFormat) {
    auto dir = temp_dir("gzall");
    PointCloud c = small_cloud();
    write_ply(dir + "/a.ply", c);
    write_pcd(dir + "/a.pcd", c, PcdEncoding::kAscii);
    write_las(dir + "/a.las", c);
    write_xyz(dir + "/a.xyz", c);
    TriangleMesh m;
    m.vertices = {Vec3f(0, 0, 0), Vec3f(1, 0, 0), Vec3f(0, 1, 0)};
    m.triangles = {{0, 1, 2}};
    write_obj(dir + "/a.obj", m);
    for (const char* name : {"a.ply", "a.pcd", "a.las", "a.xyz", "a.obj"}) {
        SCOPED_TRACE(name);
        std::string gz = dir + "/" + name + ".gz";
        gzip_file(dir + "/" + name, gz);
        Scan plain = read_scan(dir + "/" + name);
        Scan packed = read_scan(gz);
        EXPECT_TRUE(packed.info.gzip);
        EXPECT_EQ(packed.info.path, gz);
        EXPECT_EQ(packed.info.format, plain.info.format);
        ASSERT_EQ(packed.cloud.size(), plain.cloud.size());
        EXPECT_EQ(packed.cloud.positions, plain.cloud.positions);
        EXPECT_EQ(packed.mesh.has_value(), plain.mesh.has_value());
    }
}

TEST(Reader, UnknownEmptyAndMissingFiles) {
    auto dir = temp_dir("unknown");
    write_text(dir + "/bin.dat",
               std::string("\x01\x02\x00\x03\xff\xfe", 6) + std::string(200, '\0'));
    EXPECT_EQ(detect_format(dir + "/bin.dat"), Format::kUnknown);
    try {
        read_scan(dir + "/bin.dat");
        ADD_FAILURE() << "no error";
    } catch (const FormatError& e) {
        EXPECT_EQ(e.file(), dir + "/bin.dat");
        EXPECT_NE(std::string(e.what()).find("unrecognised"), std::string::npos);
    }
    write_text(dir + "/empty.ply", "");
    EXPECT_THROW(read_scan(dir + "/empty.ply"), InputError);
    EXPECT_THROW(read_scan(dir + "/missing.xyz"), InputError);
    EXPECT_THROW(read_scan(dir), InputError);  // a folder
    write_text(dir + "/empty.gz", std::string("\x1f\x8b", 2));
    EXPECT_THROW(read_scan(dir + "/empty.gz"), InputError);
}

TEST(Reader, FormatNames) {
    EXPECT_STREQ(format_name(Format::kLaz), "LAZ");
    EXPECT_STREQ(format_name(Format::kXyz), "XYZ");
    EXPECT_STREQ(format_name(Format::kUnknown), "unknown");
}

}  // namespace
}  // namespace floorscan::io
