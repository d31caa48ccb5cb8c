#include <gtest/gtest.h>
#include <lzf.h>

#include <charconv>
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

template <typename T>
void put(std::string& out, T v) {
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    out.append(b, sizeof(T));
}

std::string file_with(const std::string& name, const std::string& content) {
    auto path = temp_dir("pcd") + "/" + name;
    write_text(path, content);
    return path;
}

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

std::string header(const std::string& fields, const std::string& size, const std::string& type,
                   const std::string& count, std::uint32_t width, std::uint32_t height,
                   const std::string& data, const std::string& viewpoint = "0 0 0 1 0 0 0") {
    return "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS " + fields + "\nSIZE " +
           size + "\nTYPE " + type + "\nCOUNT " + count + "\nWIDTH " + std::to_string(width) +
           "\nHEIGHT " + std::to_string(height) + "\nVIEWPOINT " + viewpoint + "\nPOINTS " +
           std::to_string(std::uint64_t{width} * height) + "\nDATA " + data + "\n";
}

float punned(std::uint32_t bits) {
    float f;
    std::memcpy(&f, &bits, 4);
    return f;
}

TEST(ReadPcd, AsciiFieldsInAnyOrderWithCountAndPackedColour) {
    // rgb first (integer form), then a 3-value descriptor to skip, z before x and y.
    // Old PCL versions print the float whose bits are 0x00RRGGBB (a subnormal) instead.
    char old_style[64];
    auto res = std::to_chars(old_style, old_style + sizeof old_style, punned(0x00102030u));
    std::string s = header("rgb desc z intensity x y", "4 4 4 4 4 4", "U F F F F F", "1 3 1 1 1 1",
                           2, 1, "ascii") +
                    "16711680 0.1 0.2 0.3 3.5 7 1 2\n" + std::string(old_style, res.ptr) +
                    " 9 9 9 -1 0.5 -2 -3\n";
    auto scan = read_scan(file_with("a.pcd", s));
    EXPECT_EQ(scan.info.format, Format::kPcd);
    EXPECT_EQ(scan.info.encoding, "ascii");
    EXPECT_EQ(scan.info.fields,
              (std::vector<std::string>{"rgb", "desc", "z", "intensity", "x", "y"}));
    ASSERT_EQ(scan.cloud.size(), 2u);
    EXPECT_EQ(scan.cloud.positions[0], Vec3f(1, 2, 3.5f));
    EXPECT_EQ(scan.cloud.positions[1], Vec3f(-2, -3, -1));
    EXPECT_EQ(scan.cloud.colors[0], (Rgb8{255, 0, 0}));
    EXPECT_EQ(scan.cloud.colors[1], (Rgb8{0x10, 0x20, 0x30}));
    EXPECT_FLOAT_EQ(scan.cloud.intensities[0], 7.0f);
    EXPECT_FLOAT_EQ(scan.cloud.intensities[1], 0.5f);
    EXPECT_EQ(scan.info.width, 0u);
    ASSERT_GE(scan.info.comments.size(), 1u);
    EXPECT_EQ(scan.info.comments[0], ".PCD v0.7 - Point Cloud Data file format");
}

TEST(ReadPcd, BinaryMixedTypesAndFpfhSkipped) {
    std::string s =
        header("fpfh x y z normal_x normal_y normal_z rgba intensity", "4 8 4 2 4 4 4 4 2",
               "F F F I F F F U U", "33 1 1 1 1 1 1 1 1", 2, 1, "binary");
    for (int i = 0; i < 2; ++i) {
        for (int k = 0; k < 33; ++k) put<float>(s, 99.0f);
        put<double>(s, 1.5 + i);
        put<float>(s, -0.25f);
        put<std::int16_t>(s, static_cast<std::int16_t>(-7 * (i + 1)));
        put<float>(s, 0.0f);
        put<float>(s, 1.0f);
        put<float>(s, 0.0f);
        put<std::uint32_t>(s, 0xFF102030u);
        put<std::uint16_t>(s, 4000);
    }
    auto scan = read_scan(file_with("b.pcd", s));
    EXPECT_EQ(scan.info.encoding, "binary");
    ASSERT_EQ(scan.cloud.size(), 2u);
    EXPECT_EQ(scan.cloud.positions[1], Vec3f(2.5f, -0.25f, -14.0f));
    EXPECT_EQ(scan.cloud.normals[0], Vec3f(0, 1, 0));
    EXPECT_EQ(scan.cloud.colors[1], (Rgb8{0x10, 0x20, 0x30}));
    EXPECT_FLOAT_EQ(scan.cloud.intensities[1], 4000.0f);
}

TEST(ReadPcd, OrganisedWithNanPoints) {
    std::string s = header("x y z", "4 4 4", "F F F", "1 1 1", 3, 2, "binary");
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const float v[6][3] = {{0, 0, 1}, {nan, nan, nan}, {1, 0, 1},
                           {0, 1, 1}, {nan, 0, 0},     {1, 1, 1}};
    for (const auto& p : v) {
        for (float c : p) put<float>(s, c);
    }
    auto scan = read_scan(file_with("org.pcd", s));
    EXPECT_EQ(scan.info.width, 3u);
    EXPECT_EQ(scan.info.height, 2u);
    EXPECT_EQ(scan.info.declared_points, 6u);
    EXPECT_EQ(scan.info.dropped_invalid, 2u);
    ASSERT_EQ(scan.cloud.size(), 4u);
    EXPECT_EQ(scan.cloud.positions[3], Vec3f(1, 1, 1));

    std::string a = header("x y z", "4 4 4", "F F F", "1 1 1", 2, 2, "ascii") +
                    "nan nan nan\n1 2 3\n4 5 6\nnan nan nan\n";
    auto ascii = read_scan(file_with("org.txt.pcd", a));
    EXPECT_EQ(ascii.info.dropped_invalid, 2u);
    EXPECT_EQ(ascii.cloud.size(), 2u);
    EXPECT_EQ(ascii.info.height, 2u);
}

TEST(ReadPcd, ViewpointAppliedToPointsAndNormals) {
    // A quarter turn about z (qw = qz = sqrt(1/2)) then a shift by (10, 20, 30).
    const std::string vp = "10 20 30 0.70710678118654752 0 0 0.70710678118654752";
    std::string s = header("x y z normal_x normal_y normal_z", "4 4 4 4 4 4", "F F F F F F",
                           "1 1 1 1 1 1", 1, 1, "ascii", vp) +
                    "1 0 0 1 0 0\n";
    auto scan = read_scan(file_with("vp.pcd", s));
    ASSERT_EQ(scan.cloud.size(), 1u);
    Vec3d p = scan.cloud.origin + scan.cloud.positions[0].cast<double>();
    EXPECT_NEAR(p.x(), 10.0, 1e-5);
    EXPECT_NEAR(p.y(), 21.0, 1e-5);
    EXPECT_NEAR(p.z(), 30.0, 1e-5);
    EXPECT_NEAR(scan.cloud.normals[0].x(), 0.0f, 1e-6);
    EXPECT_NEAR(scan.cloud.normals[0].y(), 1.0f, 1e-6);

    // The same rotation on the binary_compressed path, and a far translation kept in `origin`.
    PointCloud c;
    c.positions = {{1, 0, 0}, {0, 2, 0}};
    auto dir = temp_dir("pcd");
    write_pcd(dir + "/c.pcd", c, PcdEncoding::kBinaryCompressed);
    auto text = floorscan::testing::read_text(dir + "/c.pcd");
    auto at = text.find("VIEWPOINT 0 0 0 1 0 0 0");
    ASSERT_NE(at, std::string::npos);
    text.replace(at, 23, "VIEWPOINT 500000 0 0 0.70710678118654752 0 0 0.70710678118654752");
    write_text(dir + "/far.pcd", text);
    auto far = read_scan(dir + "/far.pcd");
    ASSERT_EQ(far.cloud.size(), 2u);
    EXPECT_EQ(far.cloud.origin, Vec3d(500000, 0, 0));
    EXPECT_NEAR(far.cloud.positions[1].x(), -2.0f, 1e-6);
    EXPECT_NEAR(far.cloud.positions[1].y(), 0.0f, 1e-6);
}

TEST(ReadPcd, OldHeaderWithoutVersionCountViewpointOrPoints) {
    std::string s =
        "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\nHEIGHT 1\nDATA ascii\n1 2 3\n4 5 6\n";
    auto scan = read_scan(file_with("v5.pcd", s));
    ASSERT_EQ(scan.cloud.size(), 2u);
    EXPECT_EQ(scan.cloud.positions[1], Vec3f(4, 5, 6));
}

PointCloud attribute_cloud(std::size_t n) {
    PointCloud c;
    for (std::size_t i = 0; i < n; ++i) {
        float f = static_cast<float>(i);
        c.positions.emplace_back(0.01f * f, -f, 3.0f + f * f);
        c.normals.push_back(Vec3f(1, f, 2).normalized());
        c.colors.push_back(
            Rgb8{static_cast<std::uint8_t>(i), static_cast<std::uint8_t>(i * 3), 200});
        c.intensities.push_back(0.5f * f);
    }
    return c;
}

void expect_same_points(const PointCloud& got, const PointCloud& want) {
    ASSERT_EQ(got.size(), want.size());
    EXPECT_EQ(got.positions, want.positions);
    EXPECT_EQ(got.normals, want.normals);
    EXPECT_EQ(got.colors, want.colors);
    EXPECT_EQ(got.intensities, want.intensities);
}

TEST(ReadPcd, RoundTripEveryEncoding) {
    const PointCloud c = attribute_cloud(500);
    auto dir = temp_dir("pcd");
    for (auto enc : {PcdEncoding::kAscii, PcdEncoding::kBinary, PcdEncoding::kBinaryCompressed}) {
        write_pcd(dir + "/rt.pcd", c, enc);
        expect_same_points(read_scan(dir + "/rt.pcd").cloud, c);
    }
    PointCloud far;
    far.origin = Vec3d(700000.0, 4100000.0, 0.0);
    far.positions = {{0.001f, 0.002f, 0.003f}, {5, 6, 7}};
    for (auto enc : {PcdEncoding::kAscii, PcdEncoding::kBinary, PcdEncoding::kBinaryCompressed}) {
        write_pcd(dir + "/far.pcd", far, enc);
        auto scan = read_scan(dir + "/far.pcd");
        ASSERT_EQ(scan.cloud.size(), 2u);
        // Double fields without an origin of their own lose precision to float: within 0.1 m.
        for (std::size_t i = 0; i < 2; ++i) {
            Vec3d want = far.origin + far.positions[i].cast<double>();
            Vec3d got = scan.cloud.origin + scan.cloud.positions[i].cast<double>();
            EXPECT_LT((want - got).norm(), 0.5);
        }
    }
}

// More points than one decoding slice, so that the per-field LZF streams cross slice and
// field boundaries; every attribute must come back unchanged.
TEST(ReadPcd, CompressedLargerThanOneSlice) {
    PointCloud c = attribute_cloud(150001);
    for (std::size_t i = 0; i < c.size(); i += 7) c.positions[i].z() = 1.0f;  // runs compress
    auto dir = temp_dir("pcd");
    write_pcd(dir + "/big.pcd", c, PcdEncoding::kBinaryCompressed);
    expect_same_points(read_scan(dir + "/big.pcd").cloud, c);
}

TEST(ReadPcd, RealPclRoomScan) {
    FLOORSCAN_REQUIRE_SHARED("pcl-room-scans/room_scan1.pcd");
    auto scan = read_scan(floorscan::testing::shared_data("pcl-room-scans/room_scan1.pcd"));
    EXPECT_EQ(scan.info.encoding, "binary_compressed");
    EXPECT_EQ(scan.info.declared_points, 112586u);
    EXPECT_EQ(scan.cloud.size(), 112586u);
    EXPECT_EQ(scan.info.dropped_invalid, 0u);
    Bounds3 b = bounds_of(scan.cloud);
    // SOURCE.md: min (-13.80, -6.49, -1.35), max (15.45, 7.98, 1.71), to two decimals.
    EXPECT_NEAR(b.min.x(), -13.80, 0.006);
    EXPECT_NEAR(b.min.y(), -6.49, 0.006);
    EXPECT_NEAR(b.min.z(), -1.35, 0.006);
    EXPECT_NEAR(b.max.x(), 15.45, 0.006);
    EXPECT_NEAR(b.max.y(), 7.98, 0.006);
    EXPECT_NEAR(b.max.z(), 1.71, 0.006);
}

TEST(ReadPcdErrors, Headers) {
    expect_format_error(
        file_with("h1.pcd", "FIELDS x y z\nSIZE 4 4\nTYPE F F F\nWIDTH 1\nDATA ascii\n1 2 3\n"),
        "line 2", "SIZE lists 2 values for 3 FIELDS");
    expect_format_error(
        file_with("h2.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F Q\nWIDTH 1\nDATA ascii\n1 2 3\n"),
        "line 3", "unknown TYPE");
    expect_format_error(
        file_with("h3.pcd", "FIELDS x y z\nSIZE 4 4 3\nTYPE F F F\nWIDTH 1\nDATA ascii\n1 2 3\n"),
        "line 2", "SIZE 3");
    expect_format_error(
        file_with("h4.pcd", "FIELDS x y z\nSIZE 4 4 2\nTYPE F F F\nWIDTH 1\nDATA ascii\n1 2 3\n"),
        "line 3", "TYPE F needs SIZE 4 or 8");
    expect_format_error(file_with("h5.pcd",
                                  "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\nHEIGHT 2\n"
                                  "POINTS 5\nDATA ascii\n"),
                        "line 7", "disagrees");
    expect_format_error(file_with("h6.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\n"),
                        "line 4", "without a DATA line");
    expect_format_error(
        file_with("h7.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nDATA lz4\n"), "line 5",
        "unknown DATA encoding");
    expect_format_error(
        file_with("h8.pcd", "FIELDS a b c\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nDATA ascii\n1 2 3\n"),
        "line 1", "no x, y and z");
    expect_format_error(
        file_with("h9.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH -3\nDATA ascii\n"),
        "line 4", "WIDTH");
    expect_format_error(file_with("h10.pcd",
                                  "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\n"
                                  "VIEWPOINT 0 0 0 1 0 0\nDATA ascii\n1 2 3\n"),
                        "line 6", "VIEWPOINT");
    expect_format_error(file_with("h11.pcd",
                                  "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nBOGUS 1\n"
                                  "DATA ascii\n1 2 3\n"),
                        "line 5", "unknown PCD header keyword");
}

TEST(ReadPcdErrors, EmptyFileIsInputError) {
    EXPECT_THROW(read_scan(file_with("empty.pcd", "")), InputError);
}

TEST(ReadPcdErrors, TruncatedAndAbsurdBinary) {
    std::string s = header("x y z", "4 4 4", "F F F", "1 1 1", 4, 1, "binary");
    const std::size_t data_at = s.size();
    for (int i = 0; i < 10; ++i) put<float>(s, 1.0f);
    expect_format_error(file_with("t.pcd", s), "byte " + std::to_string(data_at + 40),
                        "ends after 3 of 4 points");
    std::string huge =
        header("x y z", "4 4 4", "F F F", "1 1 1", 4000000000u, 4000000000u, "binary");
    put<float>(huge, 1.0f);
    expect_format_error(file_with("huge.pcd", huge), "byte",
                        "ends after 0 of 16000000000000000000 points");
}

TEST(ReadPcdErrors, BrokenCompressedData) {
    auto dir = temp_dir("pcd");
    write_pcd(dir + "/c.pcd", attribute_cloud(200), PcdEncoding::kBinaryCompressed);
    const std::string good = floorscan::testing::read_text(dir + "/c.pcd");
    const std::size_t body = good.find("DATA binary_compressed\n") + 23;

    expect_format_error(file_with("c1.pcd", good.substr(0, body + 5)), "byte",
                        "before the binary_compressed sizes");
    expect_format_error(file_with("c2.pcd", good.substr(0, good.size() - 10)),
                        "byte " + std::to_string(body), "truncated");
    std::string wrong_raw = good;
    std::uint32_t raw = 12345;
    std::memcpy(&wrong_raw[body + 4], &raw, 4);
    expect_format_error(file_with("c3.pcd", wrong_raw), "byte " + std::to_string(body + 4), "need");
    std::string corrupt = good;
    for (std::size_t i = body + 8; i < body + 40; ++i) corrupt[i] = static_cast<char>(0xE0);
    expect_format_error(file_with("c4.pcd", corrupt), "byte " + std::to_string(body + 8),
                        "corrupt LZF");
    // Millions of points claimed from a few compressed bytes.
    std::string bomb =
        header("x y z", "4 4 4", "F F F", "1 1 1", 100000000, 1, "binary_compressed");
    put<std::uint32_t>(bomb, 16);
    put<std::uint32_t>(bomb, 1200000000u);
    bomb.append(16, '\0');
    expect_format_error(file_with("c5.pcd", bomb), "byte", "more than LZF can encode");
}

TEST(ReadPcdErrors, AsciiValuesAndCounts) {
    const std::string h = header("x y z", "4 4 4", "F F F", "1 1 1", 2, 1, "ascii");
    expect_format_error(file_with("a1.pcd", h + "1 2 3\n4 x 6\n"), "line 13", "found \"x\"");
    expect_format_error(file_with("a2.pcd", h + "1 2 3\n4    5\n"), "line 13",
                        "ends in point 1 of 2");
    expect_format_error(file_with("a3.pcd", h + "1 2 3\n4 5 6\n7 8 9\n"), "line 14", "more data");
    expect_format_error(
        file_with("a4.pcd",
                  header("x y z", "4 4 4", "F F F", "1 1 1", 1000000, 1, "ascii") + "1 2 3\n"),
        "byte", "declares 1000000 points");
}

TEST(ReadPcdErrors, ZeroValidPointsIsInputError) {
    const std::string s =
        header("x y z", "4 4 4", "F F F", "1 1 1", 2, 1, "ascii") + "nan 1 2\n1 inf 2\n";
    auto path = file_with("nan.pcd", s);
    try {
        read_scan(path);
        FAIL();
    } catch (const FormatError&) {
        FAIL() << "zero valid points is an InputError, not a FormatError";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("no valid points (2 dropped"), std::string::npos);
    }
}

}  // namespace
}  // namespace floorscan::io
