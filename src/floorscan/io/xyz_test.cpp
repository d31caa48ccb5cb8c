#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>
#include <random>
#include <string>

#include "floorscan/core/error.h"
#include "floorscan/core/timing.h"
#include "floorscan/io/reader.h"
#include "floorscan/io/text_writers.h"
#include "support/test_support.h"

namespace floorscan::io {
namespace {

using floorscan::testing::temp_dir;
using floorscan::testing::write_text;

void write_gz(const std::string& path, const std::string& content) {
    gzFile f = gzopen(path.c_str(), "wb");
    ASSERT_NE(f, nullptr);
    ASSERT_EQ(gzwrite(f, content.data(), static_cast<unsigned>(content.size())),
              static_cast<int>(content.size()));
    gzclose(f);
}

std::string expect_format_error(const std::string& path) {
    try {
        read_scan(path);
    } catch (const FormatError& e) {
        EXPECT_EQ(e.file(), path);
        return e.what();
    } catch (const InputError& e) {
        ADD_FAILURE() << "InputError instead of FormatError: " << e.what();
        return e.what();
    }
    ADD_FAILURE() << "no error for " << path;
    return "";
}

TEST(Xyz, WhitespaceCommaSemicolonTab) {
    auto dir = temp_dir("xyz");
    write_text(dir + "/a.xyz", "1 2 3\n4.5 -5 6e-1\n\n7\t8\t9\n");
    write_text(dir + "/b.csv", "1,2,3\n4.5,-5,0.6\r\n7 , 8 , 9\n");
    write_text(dir + "/c.txt", "1;2;3\n4.5;-5;0.6\n7;8;9\n");
    write_text(dir + "/d.txt", "1,0;2,0;3,0\n4,5;-5,0;0,6\n7;8;9\n");
    for (const char* name : {"a.xyz", "b.csv", "c.txt", "d.txt"}) {
        SCOPED_TRACE(name);
        Scan s = read_scan(dir + "/" + name);
        ASSERT_EQ(s.cloud.size(), 3u);
        EXPECT_EQ(s.info.format, Format::kXyz);
        EXPECT_FLOAT_EQ(s.cloud.positions[1].x(), 4.5f);
        EXPECT_FLOAT_EQ(s.cloud.positions[1].y(), -5.0f);
        EXPECT_FLOAT_EQ(s.cloud.positions[1].z(), 0.6f);
        EXPECT_FLOAT_EQ(s.cloud.positions[2].z(), 9.0f);
        EXPECT_FALSE(s.cloud.has_colors());
    }
}

TEST(Xyz, HeaderNamesFindTheColumns) {
    auto dir = temp_dir("hdr");
    write_text(dir + "/aria.csv",
               "uid,graph_uid,px_world,py_world,pz_world,inv_dist_std,dist_std\n"
               "25,ea7288b8-b6a0-012d,-2.0,-1.5,-1.25,0.007,0.06\n"
               "33,ea7288b8-b6a0-012d,-2.5,-1.0,-1.5,0.008,0.07\n");
    Scan a = read_scan(dir + "/aria.csv");
    ASSERT_EQ(a.cloud.size(), 2u);
    EXPECT_FLOAT_EQ(a.cloud.positions[0].x(), -2.0f);
    EXPECT_FLOAT_EQ(a.cloud.positions[1].z(), -1.5f);
    ASSERT_EQ(a.info.fields.size(), 7u);
    EXPECT_EQ(a.info.fields[2], "px_world");

    write_text(dir + "/rgb.txt", "X Y Z R G B\n1 2 3 255 0 10\n4 5 6 1 2 3\n");
    Scan b = read_scan(dir + "/rgb.txt");
    ASSERT_TRUE(b.cloud.has_colors());
    EXPECT_EQ(b.cloud.colors[0][0], 255);
    EXPECT_EQ(b.cloud.colors[0][2], 10);

    // Columns in another order, CloudCompare-style "//" header.
    write_text(dir + "/cc.txt", "//Z,Y,X,Intensity\n3,2,1,0.5\n6,5,4,0.25\n");
    Scan c = read_scan(dir + "/cc.txt");
    ASSERT_EQ(c.cloud.size(), 2u);
    EXPECT_FLOAT_EQ(c.cloud.positions[0].x(), 1.0f);
    EXPECT_FLOAT_EQ(c.cloud.positions[0].z(), 3.0f);
    ASSERT_TRUE(c.cloud.has_intensities());
    EXPECT_FLOAT_EQ(c.cloud.intensities[1], 0.25f);
}

TEST(Xyz, ExtraColumnsByLayout) {
    auto dir = temp_dir("cols");
    write_text(dir + "/i.xyz", "1 2 3 100\n4 5 6 200\n");
    Scan i = read_scan(dir + "/i.xyz");
    ASSERT_TRUE(i.cloud.has_intensities());
    EXPECT_FLOAT_EQ(i.cloud.intensities[1], 200.0f);

    write_text(dir + "/rgb.xyz", "1 2 3 255 128 0\n4 5 6 10 20 30\n");
    Scan rgb = read_scan(dir + "/rgb.xyz");
    ASSERT_TRUE(rgb.cloud.has_colors());
    EXPECT_FALSE(rgb.cloud.has_normals());
    EXPECT_EQ(rgb.cloud.colors[0][1], 128);

    write_text(dir + "/n.xyz", "1 2 3 0 0 1\n4 5 6 0.6 0.8 0\n");
    Scan n = read_scan(dir + "/n.xyz");
    ASSERT_TRUE(n.cloud.has_normals());
    EXPECT_FALSE(n.cloud.has_colors());
    EXPECT_FLOAT_EQ(n.cloud.normals[1].y(), 0.8f);

    write_text(dir + "/irgb.xyz", "1 2 3 -100 255 128 0\n4 5 6 7 10 20 30\n");
    Scan irgb = read_scan(dir + "/irgb.xyz");
    ASSERT_TRUE(irgb.cloud.has_colors());
    ASSERT_TRUE(irgb.cloud.has_intensities());
    EXPECT_FLOAT_EQ(irgb.cloud.intensities[0], -100.0f);
    EXPECT_EQ(irgb.cloud.colors[1][2], 30);

    write_text(dir + "/rgbn.xyz", "1 2 3 255 128 0 0 0 1\n4 5 6 10 20 30 1 0 0\n");
    Scan rgbn = read_scan(dir + "/rgbn.xyz");
    ASSERT_TRUE(rgbn.cloud.has_colors());
    ASSERT_TRUE(rgbn.cloud.has_normals());
    EXPECT_FLOAT_EQ(rgbn.cloud.normals[1].x(), 1.0f);

    // Six columns that are neither colours nor unit normals: only x y z are used.
    write_text(dir + "/amb.xyz", "1 2 3 0.5 7.25 9\n4 5 6 1.5 2 3\n");
    Scan amb = read_scan(dir + "/amb.xyz");
    EXPECT_FALSE(amb.cloud.has_colors());
    EXPECT_FALSE(amb.cloud.has_normals());
    EXPECT_EQ(amb.cloud.size(), 2u);
}

TEST(Xyz, PtsCountLineAnd3dtkHeader) {
    auto dir = temp_dir("pts");
    write_text(dir + "/a.pts", "3\n1 2 3 -50 10 20 30\n4 5 6 0 1 2 3\n7 8 9 5 4 5 6\n");
    Scan a = read_scan(dir + "/a.pts");
    EXPECT_EQ(a.cloud.size(), 3u);
    EXPECT_EQ(a.info.declared_points, 3u);
    EXPECT_NE(a.info.encoding.find("PTS"), std::string::npos);
    ASSERT_TRUE(a.cloud.has_colors());
    EXPECT_EQ(a.cloud.colors[2][0], 4);

    write_text(dir + "/bad.pts", "4\n1 2 3\n4 5 6\n7 8 9\n");
    std::string msg = expect_format_error(dir + "/bad.pts");
    EXPECT_NE(msg.find("declares 4 points"), std::string::npos) << msg;

    write_text(dir + "/absurd.pts", "4000000000000\n1 2 3\n");
    msg = expect_format_error(dir + "/absurd.pts");
    EXPECT_NE(msg.find("more than a file of"), std::string::npos) << msg;

    write_text(dir + "/scan000.3d", "360 x 225\n100 50 20\n-100 250.5 3000\n");
    Scan u = read_scan(dir + "/scan000.3d");
    ASSERT_EQ(u.cloud.size(), 2u);
    EXPECT_TRUE(u.info.left_handed);
    EXPECT_FLOAT_EQ(u.cloud.positions[1].y(), 250.5f);
}

TEST(Xyz, GzipIsTransparent) {
    auto dir = temp_dir("gz");
    std::string text = "x,y,z\n";
    for (int i = 0; i < 20000; ++i) {
        text += std::to_string(i * 0.001) + "," + std::to_string(-i * 0.002) + ",1.5\n";
    }
    write_gz(dir + "/p.csv.gz", text);
    Scan s = read_scan(dir + "/p.csv.gz");
    EXPECT_TRUE(s.info.gzip);
    ASSERT_EQ(s.cloud.size(), 20000u);
    EXPECT_NEAR(s.cloud.positions[19999].x(), 19.999f, 1e-4f);
    EXPECT_NEAR(s.cloud.positions[19999].y(), -39.998f, 1e-4f);

    // Truncated gzip data: a clear error, not a crash or a silent short read.
    std::string gz = floorscan::testing::read_text(dir + "/p.csv.gz");
    write_text(dir + "/cut.csv.gz", gz.substr(0, gz.size() / 2));
    std::string msg = expect_format_error(dir + "/cut.csv.gz");
    EXPECT_NE(msg.find("gzip"), std::string::npos) << msg;
}

TEST(Xyz, NanAndInfAreDroppedAndCounted) {
    auto dir = temp_dir("nan");
    write_text(dir + "/n.xyz", "1 2 3\nnan 1 1\n4 inf 6\n7 8 9\n");
    Scan s = read_scan(dir + "/n.xyz");
    EXPECT_EQ(s.cloud.size(), 2u);
    EXPECT_EQ(s.info.dropped_invalid, 2u);
    write_text(dir + "/all.xyz", "nan nan nan\nnan 1 1\n");
    EXPECT_THROW(read_scan(dir + "/all.xyz"), InputError);
}

TEST(Xyz, BadInputNamesFileAndLine) {
    auto dir = temp_dir("bad");
    write_text(dir + "/short.xyz", "1 2 3\n4 5 6\n7 8\n");
    std::string msg = expect_format_error(dir + "/short.xyz");
    EXPECT_NE(msg.find("line 3"), std::string::npos) << msg;
    write_text(dir + "/word.xyz", "1 2 3\n4 five 6\n");
    msg = expect_format_error(dir + "/word.xyz");
    EXPECT_NE(msg.find("line 2"), std::string::npos) << msg;
    EXPECT_NE(msg.find("five"), std::string::npos) << msg;
    write_text(dir + "/text.txt", "hello world\nthis is not a scan\n");
    msg = expect_format_error(dir + "/text.txt");
    EXPECT_NE(msg.find("not a point list"), std::string::npos) << msg;
    write_text(dir + "/empty.xyz", "");
    EXPECT_THROW(read_scan(dir + "/empty.xyz"), InputError);
    write_text(dir + "/header_only.csv", "x,y,z\n");
    EXPECT_THROW(read_scan(dir + "/header_only.csv"), InputError);
}

TEST(Xyz, LargeCoordinatesKeepPrecisionThroughOrigin) {
    auto dir = temp_dir("utm");
    write_text(dir + "/utm.xyz", "500123.456 5400000.125 312.5\n500124.457 5400001.126 313.5\n");
    Scan s = read_scan(dir + "/utm.xyz");
    ASSERT_EQ(s.cloud.size(), 2u);
    Vec3d p = s.cloud.origin + s.cloud.positions[1].cast<double>();
    EXPECT_NEAR(p.x(), 500124.457, 1e-3);
    EXPECT_NEAR(p.y(), 5400001.126, 1e-3);
}

TEST(Xyz, WriterRoundTripAllAttributes) {
    auto dir = temp_dir("rt");
    PointCloud c;
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> u(-3, 3);
    for (int i = 0; i < 500; ++i) {
        c.positions.emplace_back(u(rng), u(rng), u(rng));
        c.intensities.push_back(static_cast<float>(i % 100));
        c.colors.push_back({static_cast<std::uint8_t>(i % 256), 7, 200});
        c.normals.push_back(Vec3f(u(rng), u(rng), u(rng)).normalized());
    }
    for (char delimiter : {' ', ','}) {
        for (bool header : {false, true}) {
            std::string path =
                dir + "/rt" + std::to_string(header) + (delimiter == ',' ? ".csv" : ".xyz");
            write_xyz(path, c, delimiter, header);
            Scan s = read_scan(path);
            ASSERT_EQ(s.cloud.size(), c.size());
            ASSERT_TRUE(s.cloud.has_colors() && s.cloud.has_normals() && s.cloud.has_intensities());
            for (std::size_t i = 0; i < c.size(); i += 37) {
                EXPECT_EQ(s.cloud.positions[i], c.positions[i]);
                EXPECT_EQ(s.cloud.colors[i], c.colors[i]);
                EXPECT_FLOAT_EQ(s.cloud.intensities[i], c.intensities[i]);
                EXPECT_NEAR((s.cloud.normals[i] - c.normals[i]).norm(), 0.0f, 1e-6f);
            }
        }
    }
}

TEST(Xyz, ChunksAreDeliveredInBoundedSizes) {
    auto dir = temp_dir("chunks");
    std::string text;
    for (int i = 0; i < 1000; ++i) text += std::to_string(i) + " 0 0\n";
    write_text(dir + "/c.xyz", text);
    struct Counter : PointSink {
        std::size_t chunks = 0, points = 0, largest = 0;
        void consume(const PointCloud& chunk) override {
            ++chunks;
            points += chunk.size();
            largest = std::max(largest, chunk.size());
        }
    } sink;
    ReadOptions opt;
    opt.chunk_points = 100;
    FileInfo info = read_points(dir + "/c.xyz", sink, opt);
    EXPECT_EQ(sink.points, 1000u);
    EXPECT_EQ(sink.chunks, 10u);
    EXPECT_EQ(sink.largest, 100u);
    EXPECT_EQ(info.points, 1000u);
}

TEST(Xyz, ParsesMillionsOfPointsPerSecond) {
    auto dir = temp_dir("speed");
    std::string text;
    std::mt19937 rng(1);
    std::uniform_real_distribution<double> u(-10, 10);
    char buf[96];
    const int n = 400000;
    for (int i = 0; i < n; ++i) {
        std::snprintf(buf, sizeof buf, "%.4f %.4f %.4f\n", u(rng), u(rng), u(rng));
        text += buf;
    }
    write_text(dir + "/s.xyz", text);
    Stopwatch watch;
    Scan s = read_scan(dir + "/s.xyz");
    double seconds = watch.seconds();
    ASSERT_EQ(s.cloud.size(), static_cast<std::size_t>(n));
    // Not a timed test: the speed is printed for BENCHMARKS.md; the bound only catches a
    // pathological slowdown (it holds under sanitizers too).
    std::printf("xyz: %.1f M points/s\n", n / seconds / 1e6);
    EXPECT_LT(seconds, 5.0);
}

}  // namespace
}  // namespace floorscan::io
