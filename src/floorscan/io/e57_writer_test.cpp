#include "floorscan/io/e57_writer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "floorscan/core/error.h"
#include "floorscan/io/e57_pages.h"
#include "floorscan/io/reader.h"
#include "support/test_support.h"

namespace floorscan::io {
namespace {

using floorscan::testing::read_text;
using floorscan::testing::temp_dir;
using floorscan::testing::write_text;

PointCloud random_cloud(std::size_t n, unsigned seed, bool attributes) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(-5.0f, 5.0f);
    PointCloud c;
    for (std::size_t i = 0; i < n; ++i) {
        c.positions.emplace_back(u(rng), u(rng), u(rng) * 0.3f);
        if (!attributes) continue;
        c.intensities.push_back(std::abs(u(rng)) * 100.0f);
        c.colors.push_back({static_cast<std::uint8_t>(rng() & 255),
                            static_cast<std::uint8_t>(rng() & 255),
                            static_cast<std::uint8_t>(rng() & 255)});
        c.normals.push_back(Vec3f(u(rng), u(rng), u(rng)).normalized());
    }
    return c;
}

Vec3d at(const PointCloud& c, std::size_t i) { return c.origin + c.positions[i].cast<double>(); }

TEST(E57Writer, FloatRoundTripKeepsEveryAttribute) {
    auto dir = temp_dir("e57");
    // 20,000 points span several data packets (5,376 records each at 16 fields).
    PointCloud c = random_cloud(20000, 7, true);
    c.origin = Vec3d(512000.0, 5400000.0, 300.0);  // georeferenced: the origin goes in the pose
    write_e57(dir + "/f.e57", c);
    Scan s = read_scan(dir + "/f.e57");
    ASSERT_EQ(s.cloud.size(), c.size());
    ASSERT_TRUE(s.cloud.has_colors() && s.cloud.has_intensities() && s.cloud.has_normals());
    EXPECT_EQ(s.info.scans.size(), 1u);
    EXPECT_EQ(s.info.dropped_invalid, 0u);
    for (std::size_t i = 0; i < c.size(); ++i) {
        // Float positions about the reader's origin (the first point to the metre on axes
        // beyond 10 km, else 0): within 1 ulp of the float the cloud keeps.
        const Vec3d want = at(c, i), got = at(s.cloud, i);
        for (int k = 0; k < 3; ++k) {
            const double local = std::abs(want[k] - s.cloud.origin[k]);
            ASSERT_NEAR(got[k], want[k], 1e-6 + local * 1.2e-7) << i;
        }
        ASSERT_EQ(s.cloud.colors[i], c.colors[i]) << i;
        ASSERT_EQ(s.cloud.intensities[i], c.intensities[i]) << i;
        ASSERT_LT((s.cloud.normals[i] - c.normals[i]).norm(), 1e-6f) << i;
    }
    // Far from zero, positions stay small floats around the reader's origin.
    EXPECT_GT(s.cloud.origin.norm(), 1e5);
}

TEST(E57Writer, ScaledIntegersRoundToTheirResolution) {
    auto dir = temp_dir("e57");
    for (double scale : {1e-4, 1e-3, 3.7e-5}) {
        SCOPED_TRACE(scale);
        PointCloud c = random_cloud(12345, 11, false);
        E57WriteOptions o;
        o.coordinates = E57Coordinates::kScaledInteger;
        o.scale_m = scale;
        write_e57(dir + "/s.e57", c, o);
        Scan s = read_scan(dir + "/s.e57");
        ASSERT_EQ(s.cloud.size(), c.size());
        for (std::size_t i = 0; i < c.size(); ++i) {
            const Vec3d d = at(s.cloud, i) - at(c, i);
            ASSERT_LE(d.cwiseAbs().maxCoeff(), scale / 2 + 1e-6) << i;
        }
    }
}

TEST(E57Writer, SeveralScansWithPosesMergeInOneFrame) {
    auto dir = temp_dir("e57");
    std::mt19937 rng(3);
    std::vector<PointCloud> clouds;
    std::vector<E57ScanToWrite> scans;
    for (int k = 0; k < 3; ++k) clouds.push_back(random_cloud(3000 + 500 * k, 20 + k, k != 1));
    for (int k = 0; k < 3; ++k) {
        E57ScanToWrite w;
        w.cloud = &clouds[k];
        w.name = "station " + std::to_string(k);
        w.rotation = Eigen::Quaterniond(
            Eigen::AngleAxisd(0.7 * k + 0.1, Eigen::Vector3d(0.1, 0.2, 1.0).normalized()));
        w.translation = Eigen::Vector3d(10.0 * k, -3.0 * k, 0.5);
        scans.push_back(w);
    }
    write_e57(dir + "/m.e57", scans);
    Scan s = read_scan(dir + "/m.e57");
    ASSERT_EQ(s.info.scans.size(), 3u);
    EXPECT_FALSE(s.info.scans[0].guid.empty());
    EXPECT_NE(s.info.scans[0].guid, s.info.scans[1].guid);
    EXPECT_NE(s.info.scans[1].guid, s.info.scans[2].guid);
    // The middle scan has no attributes, so the merged cloud carries none.
    EXPECT_FALSE(s.cloud.has_colors());
    std::size_t i = 0;
    for (int k = 0; k < 3; ++k) {
        EXPECT_EQ(s.info.scans[k].name, "station " + std::to_string(k));
        EXPECT_EQ(s.info.scans[k].points, clouds[k].size());
        for (std::size_t j = 0; j < clouds[k].size(); ++j, ++i) {
            Vec3d want = scans[k].rotation * at(clouds[k], j) + scans[k].translation;
            ASSERT_LT((at(s.cloud, i) - want).norm(), 2e-6) << k << " " << j;
        }
    }
}

// A file as bytes, with one logical byte changed and the page's CRC made right again, so the
// change reaches the parser instead of the checksum test.
std::string patched(std::string bytes, std::uint64_t logical, const std::string& with) {
    for (std::size_t k = 0; k < with.size(); ++k) {
        bytes[e57::logical_to_physical(logical + k)] = with[k];
        const std::uint64_t page = (logical + k) / e57::kPagePayload;
        const std::uint32_t crc =
            __builtin_bswap32(e57::crc32c(bytes.data() + page * e57::kPageSize, 1020));
        std::memcpy(&bytes[page * e57::kPageSize + 1020], &crc, 4);
    }
    return bytes;
}

// The logical bytes of a file (the CRC words dropped).
std::string logical_of(const std::string& file) {
    std::string out;
    for (std::size_t p = 0; p + e57::kPageSize <= file.size(); p += e57::kPageSize)
        out.append(file, p, e57::kPagePayload);
    return out;
}

std::uint64_t header_field(const std::string& file, std::size_t offset) {
    std::uint64_t v;
    std::memcpy(&v, file.data() + offset, 8);
    return v;
}

std::string xml_of(const std::string& file) {
    return logical_of(file).substr(e57::physical_to_logical(header_field(file, 24)),
                                   header_field(file, 32));
}

// The file with its XML section replaced (the XML comes last in files of write_e57).
std::string with_xml(const std::string& file, const std::string& xml) {
    const std::string logical = logical_of(file);
    const std::uint64_t xml_logical = e57::physical_to_logical(header_field(file, 24));
    std::ostringstream out;
    e57::PageWriter w(out);
    w.write(logical.data(), xml_logical);
    w.write(xml.data(), xml.size());
    char header[e57::kFileHeaderSize];
    std::memcpy(header, logical.data(), sizeof header);
    const std::uint64_t length = w.final_physical_length(), xml_length = xml.size();
    std::memcpy(header + 16, &length, 8);
    std::memcpy(header + 32, &xml_length, 8);
    w.finish(header);
    return out.str();
}

std::string what_of(const std::string& path) {
    try {
        read_scan(path);
    } catch (const FormatError& e) {
        EXPECT_EQ(e.position().rfind("byte ", 0), 0u) << e.what();
        return e.what();
    } catch (const Error& e) {
        ADD_FAILURE() << "not a FormatError: " << e.what();
        return e.what();
    }
    ADD_FAILURE() << "read without error";
    return "";
}

TEST(E57Reader, BrokenFilesNameTheByteAndTheStage) {
    auto dir = temp_dir("e57");
    PointCloud c = random_cloud(5000, 5, true);
    write_e57(dir + "/good.e57", c);
    const std::string good = read_text(dir + "/good.e57");
    const std::string bad = dir + "/bad.e57";
    // A bare signature: the 48-byte header without its page.
    write_text(bad, std::string("ASTM-E57") + std::string(40, '\0'));
    EXPECT_EQ(detect_format(bad), Format::kE57);
    EXPECT_NE(what_of(bad).find("E57 file header: truncated"), std::string::npos);
    // A flipped bit in a data page.
    std::string flipped = good;
    flipped[5000] ^= 0x10;
    write_text(bad, flipped);
    EXPECT_NE(what_of(bad).find("bad CRC-32C checksum of page 4"), std::string::npos);
    // Truncated at every page boundary and inside pages.
    for (std::size_t size : {std::size_t{10}, std::size_t{1024}, good.size() / 2,
                             good.size() - 1024, good.size() - 1}) {
        write_text(bad, good.substr(0, size));
        EXPECT_NE(what_of(bad).find("truncated"), std::string::npos) << size;
    }
    // Malformed XML: the text is found through the header's XML offset.
    std::uint64_t xml_physical;
    std::memcpy(&xml_physical, good.data() + 24, 8);
    write_text(bad, patched(good, e57::physical_to_logical(xml_physical) + 40, "<<"));
    EXPECT_NE(what_of(bad).find("XML section"), std::string::npos);
    // The XML offset outside the file.
    write_text(bad, patched(good, 24, std::string("\xff\xff\xff\x7f", 4)));
    EXPECT_NE(what_of(bad).find("outside the file"), std::string::npos);
    // A compressed vector whose fileOffset points past the end; absurd and short recordCounts.
    auto edit_xml = [&](const std::string& from, const std::string& to) {
        std::string text = xml_of(good);
        const auto found = text.find(from);
        ASSERT_NE(found, std::string::npos) << from;
        write_text(bad, with_xml(good, text.replace(found, from.size(), to)));
    };
    edit_xml("fileOffset=\"48\"", "fileOffset=\"99999999\"");
    EXPECT_NE(what_of(bad).find("outside the file"), std::string::npos);
    edit_xml("recordCount=\"5000\"", "recordCount=\"9000000000000\"");
    EXPECT_NE(what_of(bad).find("add up to"), std::string::npos);
    edit_xml("recordCount=\"5000\"", "recordCount=\"5001\"");
    EXPECT_NE(what_of(bad).find("the section ends after"), std::string::npos);
    // A thousand scans sharing one section: each fits, together they cannot.
    std::string text = xml_of(good);
    const auto from = text.find("<vectorChild"), to = text.find("</vectorChild>") + 14;
    std::string many;
    for (int k = 0; k < 1000; ++k) many += text.substr(from, to - from);
    write_text(bad, with_xml(good, text.replace(from, to - from, many)));
    EXPECT_NE(what_of(bad).find("add up to"), std::string::npos);
    edit_xml("<e57Root", "<e57Rot");
    EXPECT_NE(what_of(bad).find("XML section"), std::string::npos);
    edit_xml("type=\"Float\" precision=\"single\"", "type=\"String\"");
    EXPECT_NE(what_of(bad).find("not supported"), std::string::npos);
}

// Two scans: the first declares more records than its section holds, the second fewer, so the
// total fits the file and only the section's own bound catches it.
TEST(E57Reader, ARecordCountBeyondItsSectionIsRefused) {
    auto dir = temp_dir("e57");
    PointCloud a = random_cloud(5000, 1, false), b = random_cloud(5000, 2, false);
    E57ScanToWrite sa, sb;
    sa.cloud = &a;
    sb.cloud = &b;
    write_e57(dir + "/two.e57", {sa, sb});
    const std::string good = read_text(dir + "/two.e57");
    std::string text = xml_of(good);
    const auto first = text.find("recordCount=\"5000\"");
    text.replace(first, 18, "recordCount=\"9000\"");
    text.replace(text.find("recordCount=\"5000\"", first + 1), 18, "recordCount=\"10\"");
    write_text(dir + "/bad.e57", with_xml(good, text));
    const std::string what = what_of(dir + "/bad.e57");
    EXPECT_NE(what.find("cannot fit"), std::string::npos) << what;
    EXPECT_NE(what.find("scan 0"), std::string::npos) << what;
}

TEST(E57Reader, AGzippedFileReadsLikeThePlainOne) {
    auto dir = temp_dir("e57");
    PointCloud c = random_cloud(3000, 9, false);
    write_e57(dir + "/g.e57", c);
    ASSERT_EQ(std::system(("gzip -k '" + dir + "/g.e57'").c_str()), 0);
    Scan s = read_scan(dir + "/g.e57.gz");
    EXPECT_TRUE(s.info.gzip);
    EXPECT_EQ(s.cloud.size(), c.size());
}

}  // namespace
}  // namespace floorscan::io
