#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "floorscan/core/error.h"
#include "floorscan/io/reader.h"
#include "floorscan/io/text_writers.h"
#include "support/test_support.h"

namespace floorscan::io {
namespace {

using floorscan::testing::temp_dir;
using floorscan::testing::write_text;

struct LasPoint {
    std::int32_t x, y, z;
    std::uint16_t intensity;
    std::uint16_t r, g, b;
};

template <typename T>
void put_at(std::string& s, std::size_t offset, T v) {
    if (s.size() < offset + sizeof v) s.resize(offset + sizeof v, '\0');
    std::memcpy(&s[offset], &v, sizeof v);
}

constexpr std::uint16_t kRecord[11] = {20, 28, 26, 34, 57, 63, 30, 36, 38, 59, 67};
constexpr std::uint16_t kRgb[11] = {0, 0, 20, 28, 0, 28, 0, 30, 30, 0, 30};

// A LAS file laid out by hand after the ASPRS tables: public header, one VLR-free gap, records.
std::string make_las(int minor, int format, const std::vector<LasPoint>& pts, double scale,
                     Vec3d offset, int extra_bytes = 0, bool legacy_count = true) {
    std::size_t header = minor >= 4 ? 375 : minor == 3 ? 235 : 227;
    std::size_t record = kRecord[format] + static_cast<std::size_t>(extra_bytes);
    std::string s(header, '\0');
    std::memcpy(&s[0], "LASF", 4);
    put_at<std::uint8_t>(s, 24, 1);
    put_at<std::uint8_t>(s, 25, static_cast<std::uint8_t>(minor));
    put_at<std::uint16_t>(s, 94, static_cast<std::uint16_t>(header));
    put_at<std::uint32_t>(s, 96, static_cast<std::uint32_t>(header));
    put_at<std::uint8_t>(s, 104, static_cast<std::uint8_t>(format));
    put_at<std::uint16_t>(s, 105, static_cast<std::uint16_t>(record));
    put_at<std::uint32_t>(s, 107, legacy_count ? static_cast<std::uint32_t>(pts.size()) : 0u);
    for (int k = 0; k < 3; ++k) put_at<double>(s, 131 + 8 * k, scale);
    for (int k = 0; k < 3; ++k) put_at<double>(s, 155 + 8 * k, offset[k]);
    if (minor >= 4) put_at<std::uint64_t>(s, 247, pts.size());
    for (const auto& p : pts) {
        std::string r(record, '\0');
        put_at(r, 0, p.x);
        put_at(r, 4, p.y);
        put_at(r, 8, p.z);
        put_at(r, 12, p.intensity);
        if (kRgb[format]) {
            put_at(r, kRgb[format], p.r);
            put_at(r, kRgb[format] + 2u, p.g);
            put_at(r, kRgb[format] + 4u, p.b);
        }
        s += r;
    }
    return s;
}

const std::vector<LasPoint> kPoints = {{1000, 2000, 3000, 10, 65535, 0, 256 * 7},
                                       {-1500, 0, 250, 20, 0, 65535, 0},
                                       {0, 1, 2, 30, 0, 0, 0}};

TEST(Las, FormatsWithScaleAndOffset) {
    auto dir = temp_dir("las");
    struct Case {
        int minor, format;
    };
    for (Case c : {Case{2, 0}, Case{2, 1}, Case{2, 2}, Case{2, 3}, Case{0, 1}, Case{3, 3},
                   Case{4, 6}, Case{4, 7}, Case{4, 8}, Case{4, 10}}) {
        SCOPED_TRACE("LAS 1." + std::to_string(c.minor) + " format " + std::to_string(c.format));
        std::string path =
            dir + "/f" + std::to_string(c.format) + "_" + std::to_string(c.minor) + ".las";
        write_text(path, make_las(c.minor, c.format, kPoints, 0.001, Vec3d(10, 20, 30), 3));
        EXPECT_EQ(detect_format(path), Format::kLas);
        Scan s = read_scan(path);
        ASSERT_EQ(s.cloud.size(), 3u);
        EXPECT_EQ(s.info.declared_points, 3u);
        Vec3d p0 = s.cloud.origin + s.cloud.positions[0].cast<double>();
        EXPECT_NEAR(p0.x(), 11.0, 1e-5);
        EXPECT_NEAR(p0.y(), 22.0, 1e-5);
        EXPECT_NEAR(p0.z(), 33.0, 1e-5);
        Vec3d p1 = s.cloud.origin + s.cloud.positions[1].cast<double>();
        EXPECT_NEAR(p1.x(), 8.5, 1e-5);
        EXPECT_NEAR(p1.z(), 30.25, 1e-5);
        ASSERT_TRUE(s.cloud.has_intensities());
        EXPECT_FLOAT_EQ(s.cloud.intensities[2], 30.0f);
        bool rgb = kRgb[c.format] != 0;
        ASSERT_EQ(s.cloud.has_colors(), rgb);
        if (rgb) {
            EXPECT_EQ(s.cloud.colors[0][0], 255);
            EXPECT_EQ(s.cloud.colors[0][2], 7);
            EXPECT_EQ(s.cloud.colors[1][1], 255);
        }
        EXPECT_NE(s.info.encoding.find("format " + std::to_string(c.format)), std::string::npos);
    }
}

TEST(Las, Las14ExtendedCountAndLargeOffsets) {
    auto dir = temp_dir("las14");
    // Georeferenced: offsets in the hundreds of km; float positions relative to cloud.origin.
    std::string path = dir + "/geo.las";
    write_text(path, make_las(4, 6, kPoints, 0.0001, Vec3d(512000, 5400000, 100), 0, false));
    Scan s = read_scan(path);
    ASSERT_EQ(s.cloud.size(), 3u);
    EXPECT_GT(s.cloud.origin.norm(), 1e5);
    Vec3d p1 = s.cloud.origin + s.cloud.positions[1].cast<double>();
    EXPECT_NEAR(p1.x(), 511999.85, 1e-4);
    EXPECT_NEAR(p1.y(), 5400000.0, 1e-4);
    EXPECT_NEAR(p1.z(), 100.025, 1e-4);
}

TEST(Las, WriterRoundTrip) {
    auto dir = temp_dir("laswr");
    PointCloud c;
    for (int i = 0; i < 1000; ++i) {
        c.positions.emplace_back(0.001f * i, -0.5f * i, 2.0f);
        c.colors.push_back({static_cast<std::uint8_t>(i % 256), 3, 250});
        c.intensities.push_back(static_cast<float>(i));
    }
    write_las(dir + "/rt.las", c);
    Scan s = read_scan(dir + "/rt.las");
    ASSERT_EQ(s.cloud.size(), c.size());
    EXPECT_NE(s.info.encoding.find("1.2 point format 2"), std::string::npos);
    for (std::size_t i = 0; i < c.size(); i += 99) {
        Vec3d p = s.cloud.origin + s.cloud.positions[i].cast<double>();
        EXPECT_NEAR((p - c.positions[i].cast<double>()).norm(), 0.0, 1e-4);
        EXPECT_EQ(s.cloud.colors[i], c.colors[i]);
        EXPECT_FLOAT_EQ(s.cloud.intensities[i], c.intensities[i]);
    }
    c.colors.clear();
    write_las(dir + "/rt0.las", c);
    Scan s0 = read_scan(dir + "/rt0.las");
    EXPECT_FALSE(s0.cloud.has_colors());
    EXPECT_NE(s0.info.encoding.find("format 0"), std::string::npos);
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

TEST(Las, BadHeadersAreRejectedBeforeAllocating) {
    auto dir = temp_dir("lasbad");
    std::string good = make_las(2, 0, kPoints, 0.01, Vec3d::Zero());

    write_text(dir + "/short.las", good.substr(0, 100));
    EXPECT_NE(error_of(dir + "/short.las").find("truncated LAS header"), std::string::npos);

    write_text(dir + "/cut.las", good.substr(0, good.size() - 5));
    std::string msg = error_of(dir + "/cut.las");
    EXPECT_NE(msg.find("declares 3 points"), std::string::npos) << msg;

    std::string absurd = good;
    put_at<std::uint32_t>(absurd, 107, 4000000000u);
    write_text(dir + "/absurd.las", absurd);
    EXPECT_NE(error_of(dir + "/absurd.las").find("holds only 3"), std::string::npos);

    std::string offset = good;
    put_at<std::uint32_t>(offset, 96, 1u << 30);
    write_text(dir + "/offset.las", offset);
    EXPECT_NE(error_of(dir + "/offset.las").find("byte 96"), std::string::npos);

    std::string record = good;
    put_at<std::uint16_t>(record, 105, 12);
    write_text(dir + "/record.las", record);
    EXPECT_NE(error_of(dir + "/record.las").find("shorter than format 0"), std::string::npos);

    std::string format = good;
    put_at<std::uint8_t>(format, 104, 11);
    write_text(dir + "/format.las", format);
    EXPECT_NE(error_of(dir + "/format.las").find("unknown point data format 11"),
              std::string::npos);

    std::string version = good;
    put_at<std::uint8_t>(version, 25, 9);
    write_text(dir + "/version.las", version);
    EXPECT_NE(error_of(dir + "/version.las").find("unsupported LAS version 1.9"),
              std::string::npos);

    std::string scale = good;
    put_at<double>(scale, 131, 0.0);
    write_text(dir + "/scale.las", scale);
    EXPECT_NE(error_of(dir + "/scale.las").find("scale"), std::string::npos);

    write_text(dir + "/none.las", make_las(2, 0, {}, 0.01, Vec3d::Zero()));
    EXPECT_THROW(read_scan(dir + "/none.las"), InputError);
}

TEST(Las, LazWithoutLaszipVlrIsRefused) {
    auto dir = temp_dir("laz");
    std::string laz = make_las(2, 3, kPoints, 0.01, Vec3d::Zero());
    put_at<std::uint8_t>(laz, 104, 0x83);  // LAZ: bit 7 of the point data format
    write_text(dir + "/a.las", laz);
    EXPECT_EQ(detect_format(dir + "/a.las"), Format::kLaz);
    std::string msg = error_of(dir + "/a.las");
    EXPECT_NE(msg.find("LAZ"), std::string::npos);
    EXPECT_NE(msg.find("LASzip VLR"), std::string::npos) << msg;

    // Uncompressed points named .laz are read as LAS.
    write_text(dir + "/b.laz", make_las(2, 0, kPoints, 0.01, Vec3d::Zero()));
    EXPECT_EQ(detect_format(dir + "/b.laz"), Format::kLaz);
    EXPECT_EQ(read_scan(dir + "/b.laz").cloud.size(), kPoints.size());
}

}  // namespace
}  // namespace floorscan::io
