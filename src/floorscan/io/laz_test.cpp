#include "floorscan/io/laz.h"

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "floorscan/core/error.h"
#include "floorscan/core/threads.h"
#include "floorscan/io/mapped_file.h"
#include "floorscan/io/reader.h"
#include "support/test_support.h"

namespace floorscan::io {
namespace {

using floorscan::testing::read_text;
using floorscan::testing::shared_data;
using floorscan::testing::temp_dir;
using floorscan::testing::write_text;

const char* const kLazDir = "laz-las-test-files";

struct Decoded {
    detail::LasHeader header;
    std::vector<laz::Record> records;
};

// Every point of a LAZ file as integer records, decoded chunk by chunk on this thread.
Decoded decode_laz(const std::string& path, laz::Wanted wanted = {}) {
    MappedFile file(path);
    Decoded out;
    out.header = detail::parse_las_header(path, file.data(), file.size());
    const auto vlr = detail::parse_laszip_vlr(path, file.data(), file.size(), out.header);
    const auto chunks = detail::read_chunk_table(path, file.data(), file.size(), out.header, vlr);
    auto decoder = vlr.layout.layered ? laz::make_layered_decoder(vlr.layout, wanted)
                                      : laz::make_pointwise_decoder(vlr.layout, wanted);
    for (const auto& c : chunks) {
        std::vector<laz::Record> r(c.points);
        const auto* b = reinterpret_cast<const std::uint8_t*>(file.data()) + c.offset;
        decoder->decode(b, b + c.bytes, c.offset, c.points, r.data());
        out.records.insert(out.records.end(), r.begin(), r.end());
    }
    return out;
}

// The records of an uncompressed LAS file.
Decoded read_las_records(const std::string& path) {
    MappedFile file(path);
    Decoded out;
    out.header = detail::parse_las_header(path, file.data(), file.size());
    const std::size_t rgb = detail::las_rgb_offset(out.header.format);
    for (std::uint64_t i = 0; i < out.header.count; ++i) {
        const char* p = file.data() + out.header.data_offset + i * out.header.record_length;
        laz::Record r{};
        std::memcpy(&r.x, p, 4);
        std::memcpy(&r.y, p + 4, 4);
        std::memcpy(&r.z, p + 8, 4);
        std::memcpy(&r.intensity, p + 12, 2);
        if (rgb) std::memcpy(r.rgb, p + rgb, 6);
        out.records.push_back(r);
    }
    return out;
}

std::string error_of(const std::string& path) {
    try {
        read_scan(path);
    } catch (const FormatError& e) {
        return e.what();
    } catch (const InputError& e) {
        return std::string("input error: ") + e.what();
    }
    return "";
}

TEST(Laz, PairsGiveTheirLasTwinsPoints) {
    FLOORSCAN_REQUIRE_SHARED(kLazDir);
    for (const char* name : {"simple", "1_4_w_evlr"}) {
        SCOPED_TRACE(name);
        const std::string base = shared_data(std::string(kLazDir) + "/" + name);
        Decoded laz = decode_laz(base + ".laz");
        Decoded las = read_las_records(base + ".las");
        ASSERT_EQ(laz.records.size(), las.header.count);
        ASSERT_EQ(laz.header.format, las.header.format);
        const bool rgb = detail::las_rgb_offset(las.header.format) != 0;
        std::size_t differ = 0;
        for (std::size_t i = 0; i < las.records.size(); ++i) {
            const auto& a = laz.records[i];
            const auto& b = las.records[i];
            bool same = a.x == b.x && a.y == b.y && a.z == b.z && a.intensity == b.intensity;
            if (rgb) same = same && std::memcmp(a.rgb, b.rgb, 6) == 0;
            if (!same && differ++ < 3) {
                ADD_FAILURE() << "point " << i << ": LAZ (" << a.x << ", " << a.y << ", " << a.z
                              << ", i " << a.intensity << ") LAS (" << b.x << ", " << b.y << ", "
                              << b.z << ", i " << b.intensity << ")";
            }
        }
        EXPECT_EQ(differ, 0u);
    }
}

// The Kaarta scan's PLY twin holds laz-perf's decoding as float32 (x, -z, y) after the axis
// turn of its SOURCE.md; our integers, scaled in double and rounded to float, must match it.
TEST(Laz, KaartaScanMatchesItsLazPerfTwin) {
    FLOORSCAN_REQUIRE_SHARED("kaarta-two-storey-laz/indoor.laz");
    const std::string dir = shared_data("kaarta-two-storey-laz");
    Decoded laz = decode_laz(dir + "/indoor.laz", {false, false});
    ASSERT_EQ(laz.records.size(), 808042u);
    Scan ply = read_scan(dir + "/indoor_zup.ply");
    ASSERT_EQ(ply.cloud.size(), laz.records.size());
    const Vec3d s = laz.header.scale, o = laz.header.offset;
    std::size_t differ = 0;
    for (std::size_t i = 0; i < laz.records.size(); ++i) {
        const auto& r = laz.records[i];
        const Vec3d p = ply.cloud.origin + ply.cloud.positions[i].cast<double>();
        const float x = static_cast<float>(r.x * s.x() + o.x());
        const float y = static_cast<float>(-(r.z * s.z() + o.z()));
        const float z = static_cast<float>(r.y * s.y() + o.y());
        // Tolerance: the PLY reader's float positions about its origin, 1e-5 m.
        if (std::abs(x - p.x()) > 1e-5 || std::abs(y - p.y()) > 1e-5 ||
            std::abs(z - p.z()) > 1e-5) {
            if (differ++ < 3) ADD_FAILURE() << "point " << i;
        }
    }
    EXPECT_EQ(differ, 0u);
}

// Files with no twin: every point lies in the header's bounding box (LAS 1.4 R15 offsets 179-226).
TEST(Laz, AerialAndExtraBytesFilesLieInTheirHeaderBounds) {
    FLOORSCAN_REQUIRE_SHARED(kLazDir);
    for (const char* name : {"autzen_trim.laz", "plane.laz", "extra.laz"}) {
        SCOPED_TRACE(name);
        const std::string path = shared_data(std::string(kLazDir) + "/" + name);
        Decoded laz = decode_laz(path);
        ASSERT_EQ(laz.records.size(), laz.header.count);
        const std::string head = read_text(path).substr(0, 227);
        double bound[6];
        std::memcpy(bound, head.data() + 179, sizeof bound);  // max x, min x, max y, ...
        std::size_t outside = 0;
        for (const auto& r : laz.records) {
            const std::int32_t v[3] = {r.x, r.y, r.z};
            for (int k = 0; k < 3; ++k) {
                const double c = v[k] * laz.header.scale[k] + laz.header.offset[k];
                const double tol = laz.header.scale[k];
                if (c > bound[2 * k] + tol || c < bound[2 * k + 1] - tol) ++outside;
            }
        }
        EXPECT_EQ(outside, 0u);
    }
}

// Layered chunks skip the layers a reader does not want; x y z come out the same.
TEST(Laz, SkippedLayersLeaveXyzUnchanged) {
    FLOORSCAN_REQUIRE_SHARED(kLazDir);
    const std::string path = shared_data(std::string(kLazDir) + "/1_4_w_evlr.laz");
    Decoded all = decode_laz(path, {true, true});
    Decoded xyz = decode_laz(path, {false, false});
    ASSERT_EQ(all.records.size(), xyz.records.size());
    std::size_t intensity_differs = 0;
    for (std::size_t i = 0; i < all.records.size(); ++i) {
        ASSERT_EQ(all.records[i].x, xyz.records[i].x) << i;
        ASSERT_EQ(all.records[i].y, xyz.records[i].y) << i;
        ASSERT_EQ(all.records[i].z, xyz.records[i].z) << i;
        intensity_differs += all.records[i].intensity != xyz.records[i].intensity;
    }
    EXPECT_GT(intensity_differs, 0u);  // the intensity layer was indeed not decoded
}

TEST(Laz, ReadScanIsTheSameOnOneAndTwoThreads) {
    FLOORSCAN_REQUIRE_SHARED(kLazDir);
    for (const char* name : {"autzen_trim.laz", "1_4_w_evlr.laz"}) {
        SCOPED_TRACE(name);
        const std::string path = shared_data(std::string(kLazDir) + "/" + name);
        ReadOptions options;
        options.chunk_points = 1000;
        set_thread_count(1);
        Scan one = read_scan(path, options);
        set_thread_count(2);
        Scan two = read_scan(path, options);
        set_thread_count(0);
        EXPECT_EQ(one.info.format, Format::kLaz);
        EXPECT_NE(one.info.compression.find("LASzip"), std::string::npos);
        ASSERT_EQ(one.cloud.size(), two.cloud.size());
        EXPECT_TRUE(one.cloud.positions == two.cloud.positions);
        EXPECT_TRUE(one.cloud.colors == two.cloud.colors);
        EXPECT_TRUE(one.cloud.intensities == two.cloud.intensities);
    }
}

// Read as LAS and as LAZ, the twins give the same cloud (floats, colours, intensities).
TEST(Laz, ReadScanMatchesTheLasReader) {
    FLOORSCAN_REQUIRE_SHARED(kLazDir);
    const std::string base = shared_data(std::string(kLazDir) + "/simple");
    Scan laz = read_scan(base + ".laz");
    Scan las = read_scan(base + ".las");
    EXPECT_EQ(laz.info.format, Format::kLaz);
    EXPECT_EQ(laz.info.encoding, las.info.encoding);
    ASSERT_EQ(laz.cloud.size(), las.cloud.size());
    EXPECT_EQ(laz.cloud.origin, las.cloud.origin);
    EXPECT_TRUE(laz.cloud.positions == las.cloud.positions);
    EXPECT_TRUE(laz.cloud.colors == las.cloud.colors);
    EXPECT_TRUE(laz.cloud.intensities == las.cloud.intensities);
}

// A copy of simple.laz with bytes patched at the LASzip VLR's payload (+ `at`).
std::string patched_simple(const std::string& dir, const std::string& name, std::size_t at,
                           const std::string& bytes) {
    std::string s = read_text(shared_data(std::string(kLazDir) + "/simple.laz"));
    const std::size_t user = s.find("laszip encoded");
    EXPECT_NE(user, std::string::npos);
    s.replace(user - 2 + 54 + at, bytes.size(), bytes);
    write_text(dir + "/" + name, s);
    return dir + "/" + name;
}

std::string u16(std::uint16_t v) { return std::string(reinterpret_cast<const char*>(&v), 2); }

TEST(Laz, UnsupportedVersionsAreRefusedNamingWhatTheFileHolds) {
    FLOORSCAN_REQUIRE_SHARED(kLazDir);
    auto dir = temp_dir("refuse");
    struct Case {
        std::size_t at;
        std::string bytes, expect;
    };
    // Payload: compressor (0), coder (2), version (4-7), options, chunk size (12), ..., item
    // count (32), items of type, size, version from 34; simple.laz holds POINT10 GPSTIME11 RGB12.
    const Case cases[] = {
        {0, u16(1), "pointwise (compressor 1) is not supported"},
        {0, u16(7), "unknown compressor 7"},
        {2, u16(1), "coder 1"},
        {34 + 4, u16(1), "POINT10 (type 6, 20 bytes, version 1): version 2 expected"},
        {40, u16(9), "WAVEPACKET13"},
        {40, u16(99) + u16(8), "unexpected item unknown (type 99"},
        {46 + 2, u16(7), "bad size of RGB12"},
    };
    for (const auto& c : cases) {
        SCOPED_TRACE(c.expect);
        std::string msg = error_of(patched_simple(dir, "v.laz", c.at, c.bytes));
        EXPECT_NE(msg.find(c.expect), std::string::npos) << msg;
        EXPECT_NE(msg.find("v.laz: byte "), std::string::npos) << msg;
        EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    }
}

// Truncated files, a bad chunk table and flipped bytes: a FormatError (or, for a file cut
// inside the header, the LAS reader's errors), never a crash, a hang or a huge allocation.
TEST(Laz, CorruptInputGivesOneErrorLine) {
    FLOORSCAN_REQUIRE_SHARED(kLazDir);
    auto dir = temp_dir("corrupt");
    for (const char* name : {"simple.laz", "1_4_w_evlr.laz"}) {
        SCOPED_TRACE(name);
        const std::string good = read_text(shared_data(std::string(kLazDir) + "/" + name));
        for (std::size_t cut : {std::size_t{230}, good.size() / 3, good.size() / 2}) {
            write_text(dir + "/cut.laz", good.substr(0, cut));
            std::string msg = error_of(dir + "/cut.laz");
            EXPECT_NE(msg.find("cut.laz"), std::string::npos) << cut << ": " << msg;
        }
        // Cut in the chunk table's final padding or in EVLRs after it: all points or an error.
        for (std::size_t cut : {good.size() - 9, good.size() - 1}) {
            write_text(dir + "/end.laz", good.substr(0, cut));
            try {
                EXPECT_EQ(read_scan(dir + "/end.laz").cloud.size(),
                          read_scan(shared_data(std::string(kLazDir) + "/" + name)).cloud.size());
            } catch (const FormatError& e) {
                EXPECT_NE(std::string(e.what()).find("end.laz: byte "), std::string::npos);
            }
        }
        std::uint32_t data_offset;
        std::memcpy(&data_offset, good.data() + 96, 4);
        for (std::int64_t table : {std::int64_t{0}, std::int64_t{data_offset},
                                   std::int64_t{1} << 40, std::int64_t{data_offset} + 20}) {
            std::string bad = good;
            std::memcpy(&bad[data_offset], &table, 8);
            write_text(dir + "/table.laz", bad);
            std::string msg = error_of(dir + "/table.laz");
            EXPECT_NE(msg.find("table.laz: byte "), std::string::npos) << table << ": " << msg;
        }
        // Flipped bytes in the chunks: decoded to wrong points or refused, never worse.
        std::uint32_t seed = 12345;
        for (int trial = 0; trial < 40; ++trial) {
            std::string bad = good;
            for (int k = 0; k < 4; ++k) {
                seed = seed * 1664525u + 1013904223u;
                bad[data_offset + 8 + seed % (good.size() - data_offset - 8)] ^=
                    static_cast<char>(1 + (seed >> 24) % 255);
            }
            write_text(dir + "/flip.laz", bad);
            (void)error_of(dir + "/flip.laz");
        }
    }
}

// The points laz-perf decoded (tests/laz_oracle/decode.js), or none when it failed on the file.
std::vector<laz::Record> lazperf_points(const std::string& file, const std::string& out) {
    const std::string cmd = "node '" + testing::source_dir() + "/tests/laz_oracle/decode.js' '" +
                            std::string(FLOORSCAN_NPM_DIR) + "/node_modules/laz-perf' '" + file +
                            "' '" + out + "' 2>/dev/null";
    if (std::system(cmd.c_str()) != 0) return {};
    const std::string bytes = read_text(out);
    std::vector<laz::Record> r(bytes.size() / sizeof(laz::Record));
    std::memcpy(r.data(), bytes.data(), r.size() * sizeof(laz::Record));
    return r;
}

// An independent decoder, npm laz-perf (WASM), against every LAZ file in ../shared/data: every
// point's integer coordinates, intensity and colour equal.
TEST(LazOracle, EveryPointMatchesLazPerf) {
    FLOORSCAN_REQUIRE_SHARED(kLazDir);
    if (!testing::npm_oracle("laz-perf@0.0.7")) {
        GTEST_SKIP() << "laz-perf (npm) could not be installed into " << FLOORSCAN_NPM_DIR
                     << ": no oracle, skipping";
    }
    std::vector<std::string> files = {shared_data("kaarta-two-storey-laz/indoor.laz")};
    for (const auto& e : std::filesystem::directory_iterator(shared_data(kLazDir))) {
        if (e.path().extension() == ".laz") files.push_back(e.path().string());
    }
    const std::string dir = temp_dir("oracle");
    std::size_t compared = 0;
    for (const auto& file : files) {
        SCOPED_TRACE(file);
        if (!std::filesystem::exists(file)) continue;
        const auto oracle = lazperf_points(file, dir + "/points.bin");
        if (oracle.empty()) {
            std::printf("laz-perf failed on %s: no oracle for this file\n", file.c_str());
            continue;
        }
        Decoded ours = decode_laz(file);
        ASSERT_EQ(ours.records.size(), oracle.size());
        const bool rgb = detail::las_rgb_offset(ours.header.format) != 0;
        std::size_t differ = 0;
        for (std::size_t i = 0; i < oracle.size(); ++i) {
            const auto& a = ours.records[i];
            const auto& b = oracle[i];
            const bool same = a.x == b.x && a.y == b.y && a.z == b.z &&
                              a.intensity == b.intensity &&
                              (!rgb || std::memcmp(a.rgb, b.rgb, 6) == 0);
            if (!same && differ++ < 3) ADD_FAILURE() << "point " << i << " differs";
        }
        EXPECT_EQ(differ, 0u);
        ++compared;
        std::printf("%s: %zu points equal to laz-perf's\n", file.c_str(), oracle.size());
    }
    EXPECT_GE(compared, 1u);
}

}  // namespace
}  // namespace floorscan::io
