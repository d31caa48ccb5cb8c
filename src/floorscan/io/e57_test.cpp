#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "floorscan/core/error.h"
#include "floorscan/io/reader.h"
#include "support/test_support.h"

// The E57 reader on the files of ../shared/data/e57-test-files (four independent writers: see
// its SOURCE.md). Counts of the files web-e57 reads are its counts; the others are the
// recordCount of the XML less the records marked invalid. Coordinates against web-e57 for every
// point: tests/e57_oracle_test.cpp.
namespace floorscan::io {
namespace {

using floorscan::testing::shared_data;

constexpr const char* kDir = "e57-test-files";

struct Expected {
    const char* file;
    std::size_t points;
    bool colors;
};

const Expected kReadable[] = {
    {"reference/bunnyDouble.e57", 30571, false},
    {"reference/bunnyInt32.e57", 30571, false},
    {"cry-inc/bunnyDouble.e57", 30571, false},
    {"cry-inc/bunnyFloat.e57", 30571, false},
    {"cry-inc/bunnyInt19.e57", 30571, false},
    {"cry-inc/bunnyInt21.e57", 30571, false},
    {"cry-inc/bunnyInt24.e57", 30571, false},
    {"cry-inc/bunnyInt32.e57", 30571, false},
    {"cry-inc/tinyCartesianFloatRgb.e57", 2090, true},
    {"cry-inc/tiny_spherical.e57", 180, false},  // 360 records, 180 marked invalid
    {"cry-inc/tiny_pc_and_images.e57", 2, false},
    {"cry-inc/tiny_pc_with_extension.e57", 1, false},
    {"cry-inc/integer_intensity.e57", 2, false},
    {"cry-inc/scaled_integer_intensity.e57", 2, false},
    {"cry-inc/float_intensity_without_min_max.e57", 1, false},
    {"cry-inc/original_guids.e57", 1, false},
    // web-e57 fails on these four (see SOURCE.md).
    {"cry-inc/las2e57_no_images_tag.e57", 153, true},
    {"cry-inc/read_error.e57", 2651, true},  // an index packet after the data packets
    {"cry-inc/no_ext_namespace.e57", 1, false},
    {"cry-inc/cartesian_invalid_state_single.e57", 1, false},  // states 0, 1, 2 (float)
    {"3rdParty/las2e57/ColourRepresentation.e57", 153, true},
    {"self/ColouredCubeDouble.e57", 7680, true},
    {"self/ColouredCubeFloat.e57", 7680, true},
    {"pdal/A4.e57", 4, true},
    {"pdal/A4_moved.e57", 4, true},
    {"pdal/A_B.e57", 6, true},
    {"pdal/A_B_different_dims.e57", 2, false},  // one scan has no colour
    {"pdal/A_merged_B.e57", 6, true},
    {"pdal/A_moved_B.e57", 6, true},
    {"pdal/B2.e57", 2, true},
    {"pye57/pumpAVisualReferenceImage.e57", 155201, true},
    {"pye57/testWithNormals.e57", 2, false},
    {"pye57/translationWithoutRotation.e57", 4, false},
};

TEST(E57Files, EveryReadableFileGivesItsPoints) {
    FLOORSCAN_REQUIRE_SHARED(kDir);
    for (const auto& e : kReadable) {
        SCOPED_TRACE(e.file);
        Scan scan = read_scan(shared_data(std::string(kDir) + "/" + e.file));
        EXPECT_EQ(scan.info.format, Format::kE57);
        EXPECT_EQ(scan.cloud.size(), e.points);
        EXPECT_EQ(scan.info.points, e.points);
        EXPECT_EQ(scan.cloud.has_colors(), e.colors);
        ASSERT_TRUE(scan.info.unit_to_m.has_value());
        EXPECT_EQ(*scan.info.unit_to_m, 1.0);
        EXPECT_FALSE(scan.info.scans.empty());
        for (const auto& p : scan.cloud.positions) ASSERT_TRUE(p.allFinite());
    }
}

// Files with no points at all, and corrupt ones: refused with one line naming the file.
TEST(E57Files, EmptyAndCorruptFilesAreRefused) {
    FLOORSCAN_REQUIRE_SHARED(kDir);
    const char* empty[] = {"self/empty.e57",
                           "self/ZeroPoints.e57",
                           "self/PinholeImageWithDistortionParameters.e57",
                           "self/test filename äöü.e57",
                           "self/测试点云.e57",
                           "cry-inc/empty.e57",
                           "cry-inc/empty_pc.e57"};
    for (const char* f : empty) {
        SCOPED_TRACE(f);
        try {
            read_scan(shared_data(std::string(kDir) + "/" + f));
            ADD_FAILURE() << "read without error";
        } catch (const FormatError& e) {
            ADD_FAILURE() << "an empty file is not corrupt: " << e.what();
        } catch (const InputError& e) {
            EXPECT_NE(std::string(e.what()).find("no valid points"), std::string::npos);
        }
    }
    struct Corrupt {
        const char* file;
        const char* says;
    };
    const Corrupt corrupt[] = {
        {"self/bad-crc.e57", "bad CRC-32C checksum of page 0"},
        {"cry-inc/corrupt_crc.e57", "bad CRC-32C checksum of page 33"},
        {"self/InvalidCVHeader.e57", "section id"},
        {"self/ZeroPointsInvalid.e57", "section id"},
    };
    for (const auto& c : corrupt) {
        SCOPED_TRACE(c.file);
        const std::string path = shared_data(std::string(kDir) + "/" + c.file);
        try {
            read_scan(path);
            ADD_FAILURE() << "read without error";
        } catch (const FormatError& e) {
            const std::string what = e.what();
            EXPECT_NE(what.find(c.says), std::string::npos) << what;
            EXPECT_NE(what.find(path), std::string::npos) << what;
            EXPECT_EQ(e.position().rfind("byte ", 0), 0u) << what;
            EXPECT_EQ(what.find('\n'), std::string::npos) << what;
        }
    }
}

TEST(E57Files, PosesPlaceScansInTheFileFrame) {
    FLOORSCAN_REQUIRE_SHARED(kDir);
    // A pose with a translation (4, 5, 6) and no rotation; the points lie in 0..1.
    Scan t = read_scan(shared_data(std::string(kDir) + "/pye57/translationWithoutRotation.e57"));
    ASSERT_EQ(t.info.scans.size(), 1u);
    EXPECT_TRUE(t.info.scans[0].has_pose);
    EXPECT_EQ(t.info.scans[0].translation[0], 4.0);
    Bounds3 b = bounds_of(t.cloud);
    EXPECT_NEAR(b.min.x(), 4.0, 1e-6);
    EXPECT_NEAR(b.max.y(), 6.0, 1e-6);
    EXPECT_NEAR(b.min.z(), 6.0, 1e-6);
    // A_moved_B holds B2 and a moved copy of A4: the merged cloud has both, in the file frame.
    Scan ab = read_scan(shared_data(std::string(kDir) + "/pdal/A_moved_B.e57"));
    Scan a4m = read_scan(shared_data(std::string(kDir) + "/pdal/A4_moved.e57"));
    ASSERT_EQ(ab.info.scans.size(), 2u);
    EXPECT_EQ(ab.info.scans[0].name, "B2 - Cloud");
    EXPECT_EQ(ab.info.scans[0].points, 2u);
    EXPECT_EQ(ab.info.scans[1].points, 4u);
    for (std::size_t i = 0; i < 4; ++i) {
        Vec3d p = ab.cloud.origin + ab.cloud.positions[2 + i].cast<double>();
        Vec3d q = a4m.cloud.origin + a4m.cloud.positions[i].cast<double>();
        EXPECT_LT((p - q).norm(), 1e-5);
    }
}

TEST(E57Files, SphericalInvalidStatesAndNormals) {
    FLOORSCAN_REQUIRE_SHARED(kDir);
    // Points on the unit sphere; the records marked invalid are dropped and counted.
    Scan s = read_scan(shared_data(std::string(kDir) + "/cry-inc/tiny_spherical.e57"));
    EXPECT_EQ(s.info.dropped_invalid, 180u);
    for (const auto& p : s.cloud.positions) EXPECT_NEAR(p.norm(), 1.0, 1e-6);
    Scan c =
        read_scan(shared_data(std::string(kDir) + "/cry-inc/cartesian_invalid_state_single.e57"));
    EXPECT_EQ(c.info.dropped_invalid, 2u);
    Scan n = read_scan(shared_data(std::string(kDir) + "/pye57/testWithNormals.e57"));
    ASSERT_TRUE(n.cloud.has_normals());
    for (const auto& v : n.cloud.normals) EXPECT_NEAR(v.norm(), 1.0, 1e-6);
}

TEST(E57Files, ThePumpScanHasItsFieldsAndBounds) {
    FLOORSCAN_REQUIRE_SHARED(kDir);
    Scan s = read_scan(shared_data(std::string(kDir) + "/pye57/pumpAVisualReferenceImage.e57"));
    ASSERT_EQ(s.info.scans.size(), 1u);
    const ScanPart& part = s.info.scans[0];
    EXPECT_EQ(part.name, "pumpA");
    EXPECT_EQ(part.records, 155201u);
    const std::vector<std::string> fields = {
        "cartesianX", "cartesianY", "cartesianZ", "intensity",   "colorRed",
        "colorGreen", "colorBlue",  "rowIndex",   "columnIndex", "cartesianInvalidState"};
    EXPECT_EQ(part.fields, fields);
    EXPECT_TRUE(s.cloud.has_intensities());
    // cartesianBounds of the XML: x -2.903764..1.721604, y -5.301103..-0.792647, to the 1 µm
    // step of its scaled integers (the writer rounded the bounds).
    Bounds3 b = bounds_of(s.cloud);
    EXPECT_NEAR(b.min.x(), -2.903764, 2e-6);
    EXPECT_NEAR(b.max.x(), 1.721604, 2e-6);
    EXPECT_NEAR(b.min.y(), -5.301103, 2e-6);
    EXPECT_NEAR(b.max.y(), -0.792647, 2e-6);
    for (float i : s.cloud.intensities) {
        ASSERT_GE(i, 0.0f);
        ASSERT_LE(i, 1.0f + 1e-6f);
    }
}

}  // namespace
}  // namespace floorscan::io
