#include <gtest/gtest.h>

#include <string>

#include "floorscan/io/text_writers.h"
#include "support/test_support.h"

namespace floorscan::testing {
namespace {

// A 4 x 3 x 2.5 m box room as points every 5 cm, z up, in the given unit scale.
PointCloud box_room(float per_metre) {
    PointCloud c;
    auto add = [&](double x, double y, double z) {
        c.positions.emplace_back(static_cast<float>(x) * per_metre,
                                 static_cast<float>(y) * per_metre,
                                 static_cast<float>(z) * per_metre);
    };
    for (double a = 0; a <= 4.0; a += 0.05) {
        for (double b = 0; b <= 3.0; b += 0.05) {
            add(a, b, 0.01);
            add(a, b, 2.49);
            if (a > 1 && a < 2 && b > 1 && b < 2) add(a, b, 0.7);
        }
        for (double z = 0; z <= 2.5; z += 0.05) {
            add(a, 0.01, z);
            add(a, 2.99, z);
        }
    }
    for (double b = 0; b <= 3.0; b += 0.05) {
        for (double z = 0; z <= 2.5; z += 0.05) {
            add(0.01, b, z);
            add(3.99, b, z);
        }
    }
    return c;
}

// The value after "key": in a flat JSON object (enough for these checks).
std::string json_value(const std::string& json, const std::string& key) {
    auto at = json.find("\"" + key + "\":");
    if (at == std::string::npos) return "";
    at += key.size() + 3;
    auto end = json.find_first_of(",}", json[at] == '"' ? json.find('"', at + 1) : at);
    return json.substr(at, end - at);
}

TEST(Info, TextReportForACsvInCentimetres) {
    auto dir = temp_dir("info");
    io::write_xyz(dir + "/room.csv", box_room(100.0f), ',', true);
    CommandResult r = run_floorscan("info '" + dir + "/room.csv'");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("XYZ"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("comma-separated"), std::string::npos);
    EXPECT_NE(r.output.find("units      cm"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("up axis    +z"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("spacing"), std::string::npos);
    EXPECT_NE(r.output.find("read time"), std::string::npos);
}

TEST(Info, JsonHasTheDocumentedKeys) {
    auto dir = temp_dir("json");
    io::write_las(dir + "/room.las", box_room(1.0f));
    CommandResult r = run_floorscan("info --json '" + dir + "/room.las'");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    for (const char* key : {"path", "format", "encoding", "points", "faces", "fields", "bounds",
                            "units", "up_axis", "spacing_m", "seconds"}) {
        EXPECT_NE(r.output.find("\"" + std::string(key) + "\":"), std::string::npos) << key;
    }
    EXPECT_EQ(r.output.front(), '{');
    EXPECT_EQ(json_value(r.output, "format"), "\"LAS\"");
    EXPECT_EQ(json_value(r.output, "units"), "\"m\"");
    EXPECT_EQ(json_value(r.output, "up_axis"), "\"+z\"");
    EXPECT_EQ(json_value(r.output, "faces"), "0");
    EXPECT_NE(r.output.find("\"bounds\":{\"min\":[0,0,0],\"max\":[4,3,2.5]}"), std::string::npos)
        << r.output;
    double spacing = std::stod(json_value(r.output, "spacing_m"));
    EXPECT_NEAR(spacing, 0.05, 0.01);
}

TEST(Info, SeveralFilesMakeAListAndOverridesApply) {
    auto dir = temp_dir("list");
    io::write_xyz(dir + "/a.xyz", box_room(1.0f));
    TriangleMesh m;
    m.vertices = {Vec3f(0, 0, 0), Vec3f(4, 0, 0), Vec3f(4, 3, 0), Vec3f(0, 3, 0)};
    m.triangles = {{0, 1, 2}, {0, 2, 3}};
    io::write_obj(dir + "/b.obj", m);
    CommandResult r =
        run_floorscan("info --json --units mm --up -y '" + dir + "/a.xyz' '" + dir + "/b.obj'");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    // At 1 cm spacing a 4 x 3 mm mesh is below one sample: a warning, then its vertices.
    EXPECT_NE(r.output.find("using its vertices"), std::string::npos) << r.output;
    auto list = r.output.find("[\n{");
    ASSERT_NE(list, std::string::npos) << r.output;
    std::string json = r.output.substr(list);
    auto second = json.find("b.obj");
    ASSERT_NE(second, std::string::npos);
    EXPECT_EQ(json_value(json, "units"), "\"mm\"");
    EXPECT_EQ(json_value(json, "up_axis"), "\"-y\"");
    std::string obj = json.substr(second);
    EXPECT_EQ(json_value(obj, "format"), "\"OBJ\"");
    EXPECT_EQ(json_value(obj, "points"), "4");
    EXPECT_EQ(json_value(obj, "faces"), "2");
}

TEST(Info, BadInputIsOneClearLineAndExitOne) {
    auto dir = temp_dir("bad");
    write_text(dir + "/bad.xyz", "1 2 3\n4 5\n");
    CommandResult r = run_floorscan("info '" + dir + "/bad.xyz'");
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.output.find("bad.xyz"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("line 2"), std::string::npos) << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;

    CommandResult missing = run_floorscan("info '" + dir + "/missing.ply'");
    EXPECT_EQ(missing.exit_code, 1);
    EXPECT_NE(missing.output.find("missing.ply"), std::string::npos);

    write_text(dir + "/e.e57", "ASTM-E57" + std::string(64, '\0'));
    CommandResult e57 = run_floorscan("info '" + dir + "/e.e57'");
    EXPECT_EQ(e57.exit_code, 1);
    EXPECT_NE(e57.output.find("E57"), std::string::npos);

    CommandResult usage = run_floorscan("info --units parsec '" + dir + "/bad.xyz'");
    EXPECT_EQ(usage.exit_code, 2);
    CommandResult none = run_floorscan("info");
    EXPECT_EQ(none.exit_code, 2);
}

TEST(Info, RealFiles) {
    struct Case {
        const char* path;
        const char* format;
        const char* units;
        const char* up;
    };
    const Case cases[] = {
        {"pcl-room-scans/room_scan1.pcd", "\"PCD\"", "\"m\"", "\"+z\""},
        {"3dtk-corridor-scans/scan000.3d", "\"XYZ\"", "\"cm\"", "\"+y\""},
        {"aria-mps-semidense/global_points.csv.gz", "\"XYZ\"", "\"m\"", "\"+z\""},
    };
    int seen = 0;
    for (const auto& c : cases) {
        if (!have_shared_data(c.path)) continue;
        ++seen;
        SCOPED_TRACE(c.path);
        CommandResult r = run_floorscan("info --json '" + shared_data(c.path) + "'");
        ASSERT_EQ(r.exit_code, 0) << r.output;
        EXPECT_EQ(json_value(r.output, "format"), c.format);
        EXPECT_EQ(json_value(r.output, "units"), c.units);
        EXPECT_EQ(json_value(r.output, "up_axis"), c.up);
    }
    if (seen == 0) GTEST_SKIP() << "../shared/data is absent: skipping real-data test";
}

TEST(Info, LazReportsTheLaszipVersionAndCompressor) {
    const char* path = "laz-las-test-files/1_4_w_evlr.laz";
    if (!have_shared_data(path)) GTEST_SKIP() << "../shared/data is absent: skipping";
    CommandResult r = run_floorscan("info '" + shared_data(path) + "'");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("LAZ, LAS 1.4 point format 6"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("compressed LASzip "), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("layered chunked (compressor 3)"), std::string::npos) << r.output;
    r = run_floorscan("info --json '" + shared_data(path) + "'");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(json_value(r.output, "compression").find("LASzip"), std::string::npos) << r.output;
    EXPECT_EQ(json_value(r.output, "points"), "1000");
}

}  // namespace
}  // namespace floorscan::testing
