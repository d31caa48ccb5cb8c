#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "floorscan/core/error.h"
#include "floorscan/io/reader.h"
#include "support/test_support.h"

// E57 end to end: every file of ../shared/data/e57-test-files against the npm package web-e57
// (an independent reader, installed under the build folder on first use), `floorscan info` on
// multi-scan files, corrupt files, and `simulate --format e57` through both readers and `plan`.
namespace floorscan::testing {
namespace {

namespace fs = std::filesystem;

const std::string kNpm = FLOORSCAN_NPM_DIR;

std::string quoted(const std::string& s) {
    std::string out = "'";
    for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return out + "'";
}

// Installs web-e57 once; false (and a message) when npm is unreachable.
bool have_web_e57() {
    static const bool ok = npm_oracle("web-e57@1.2.0");
    return ok;
}

struct OraclePoint {
    double v[3];
    int rgb[3];
    bool has_rgb;
};

// web-e57's points of each file (one node process for all); false where it cannot read one.
std::vector<bool> web_e57_points(const std::vector<std::string>& files, const std::string& dir,
                                 std::vector<std::vector<OraclePoint>>& out) {
    std::string cmd = "node --no-warnings --experimental-wasm-modules " +
                      quoted(source_dir() + "/tests/support/web_e57_xyz.mjs") + " " + quoted(kNpm) +
                      " " + quoted(dir);
    for (const auto& f : files) cmd += " " + quoted(f);
    EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
    std::vector<bool> ok(files.size(), false);
    out.assign(files.size(), {});
    for (std::size_t i = 0; i < files.size(); ++i) {
        std::ifstream in(dir + "/" + std::to_string(i) + ".xyz");
        if (!in) continue;
        ok[i] = true;
        std::string line;
        while (std::getline(in, line)) {
            std::istringstream s(line);
            OraclePoint p{};
            if (!(s >> p.v[0] >> p.v[1] >> p.v[2])) continue;
            p.has_rgb = static_cast<bool>(s >> p.rgb[0] >> p.rgb[1] >> p.rgb[2]);
            out[i].push_back(p);
        }
    }
    return ok;
}

std::vector<std::string> shared_e57_files() {
    std::vector<std::string> files;
    for (const auto& e : fs::recursive_directory_iterator(shared_data("e57-test-files"))) {
        if (e.is_regular_file() && e.path().extension() == ".e57") files.push_back(e.path());
    }
    std::sort(files.begin(), files.end());
    return files;
}

std::string info_json_value(const std::string& json, const std::string& key) {
    auto at = json.find("\"" + key + "\":");
    if (at == std::string::npos) return "";
    at += key.size() + 3;
    return json.substr(at, json.find_first_of(",}", at) - at);
}

// Our points against web-e57's, in file order: coordinates within the float precision the
// cloud keeps (2 ulp of the value), colours within one step.
void expect_same_points(const std::string& file, const std::vector<OraclePoint>& oracle) {
    io::Scan scan = io::read_scan(file);
    ASSERT_EQ(scan.cloud.size(), oracle.size());
    for (std::size_t i = 0; i < oracle.size(); ++i) {
        const Vec3d p = scan.cloud.origin + scan.cloud.positions[i].cast<double>();
        for (int k = 0; k < 3; ++k) {
            const double tol = 1e-7 + 2.4e-7 * std::abs(oracle[i].v[k]);
            ASSERT_NEAR(p[k], oracle[i].v[k], tol) << "point " << i << " axis " << k;
        }
        if (oracle[i].has_rgb && scan.cloud.has_colors()) {
            for (int k = 0; k < 3; ++k)
                ASSERT_NEAR(scan.cloud.colors[i][k], oracle[i].rgb[k], 1) << "point " << i;
        }
    }
}

TEST(E57, EveryFileWebE57ReadsGivesItsPointsThroughInfo) {
    FLOORSCAN_REQUIRE_SHARED("e57-test-files");
    if (!have_web_e57()) GTEST_SKIP() << "npm package web-e57 unavailable (npm unreachable)";
    auto dir = temp_dir("oracle");
    std::size_t compared = 0, refused_by_oracle = 0;
    const std::vector<std::string> files = shared_e57_files();
    std::vector<std::vector<OraclePoint>> points;
    const std::vector<bool> read = web_e57_points(files, dir, points);
    for (std::size_t i = 0; i < files.size(); ++i) {
        const std::string& file = files[i];
        const std::vector<OraclePoint>& oracle = points[i];
        SCOPED_TRACE(file);
        CommandResult r = run_floorscan("info --json " + quoted(file));
        if (!read[i]) {
            // Checked one by one in src/floorscan/io/e57_test.cpp; here: a clean outcome.
            ++refused_by_oracle;
            EXPECT_TRUE(r.exit_code == 0 || r.exit_code == 1) << r.output;
            continue;
        }
        if (oracle.empty()) {
            EXPECT_EQ(r.exit_code, 1) << r.output;
            EXPECT_NE(r.output.find("no valid points"), std::string::npos) << r.output;
            continue;
        }
        ASSERT_EQ(r.exit_code, 0) << r.output;
        EXPECT_EQ(info_json_value(r.output, "points"), std::to_string(oracle.size()));
        expect_same_points(file, oracle);
        ++compared;
    }
    // Of the 44 files: 28 with points, 7 without, 9 web-e57 cannot read (4 of them corrupt; the
    // others are listed in SOURCE.md).
    EXPECT_GE(compared, 28u);
    EXPECT_GE(refused_by_oracle, 9u);
}

TEST(E57, InfoListsTheScansWithTheirPoses) {
    FLOORSCAN_REQUIRE_SHARED("e57-test-files");
    const std::string file = shared_data("e57-test-files/pdal/A_moved_B.e57");
    CommandResult text = run_floorscan("info " + quoted(file));
    ASSERT_EQ(text.exit_code, 0) << text.output;
    EXPECT_NE(text.output.find("scans      2"), std::string::npos) << text.output;
    EXPECT_NE(text.output.find("\"B2 - Cloud\": 2 points"), std::string::npos) << text.output;
    EXPECT_NE(text.output.find("E57 stores coordinates in metres"), std::string::npos);
    CommandResult json =
        run_floorscan("info --json " + quoted(shared_data("e57-test-files/pye57/"
                                                          "translationWithoutRotation.e57")));
    ASSERT_EQ(json.exit_code, 0) << json.output;
    EXPECT_NE(json.output.find("\"translation\":[4,5,6]"), std::string::npos) << json.output;
    EXPECT_NE(json.output.find("\"rotation_wxyz\":[1,0,0,0]"), std::string::npos);
}

TEST(E57, CorruptFilesExitOneWithOneLine) {
    FLOORSCAN_REQUIRE_SHARED("e57-test-files");
    for (const char* f : {"self/bad-crc.e57", "cry-inc/corrupt_crc.e57", "self/InvalidCVHeader.e57",
                          "self/ZeroPointsInvalid.e57"}) {
        SCOPED_TRACE(f);
        CommandResult r = run_floorscan("info " + quoted(shared_data("e57-test-files/") + f));
        EXPECT_EQ(r.exit_code, 1);
        EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
        EXPECT_NE(r.output.find(": byte "), std::string::npos) << r.output;
    }
}

TEST(E57, SimulatedScanRoundTripsThroughWebE57) {
    auto dir = temp_dir("sim");
    for (const char* format : {"e57", "e57-scaled"}) {
        SCOPED_TRACE(format);
        const std::string out = dir + "/" + format;
        CommandResult sim =
            run_floorscan("--quiet simulate --preset room-small --sensor ideal --points 30000 -o " +
                          quoted(out) + " --format " + format);
        ASSERT_EQ(sim.exit_code, 0) << sim.output;
        const std::string file = out + "/scan.e57";
        CommandResult info = run_floorscan("info --json " + quoted(file));
        ASSERT_EQ(info.exit_code, 0) << info.output;
        if (!have_web_e57()) GTEST_SKIP() << "npm package web-e57 unavailable (npm unreachable)";
        std::vector<std::vector<OraclePoint>> points;
        ASSERT_TRUE(web_e57_points({file}, dir, points)[0]) << "web-e57 cannot read our file";
        const std::vector<OraclePoint>& oracle = points[0];
        EXPECT_EQ(info_json_value(info.output, "points"), std::to_string(oracle.size()));
        expect_same_points(file, oracle);
    }
}

// The same simulated room as PLY and as E57 plans to the same rooms.
TEST(E57, PlanOfAnE57ScanMatchesItsPly) {
    auto dir = temp_dir("plan");
    std::string json[2];
    const char* formats[2] = {"ply", "e57"};
    for (int k = 0; k < 2; ++k) {
        const std::string out = dir + "/" + formats[k];
        CommandResult sim = run_floorscan(
            "--quiet simulate --preset room-small --sensor kinect_v1 --points 300000 -o " +
            quoted(out) + " --format " + formats[k]);
        ASSERT_EQ(sim.exit_code, 0) << sim.output;
        CommandResult plan = run_floorscan("--quiet plan " + quoted(out + "/scan." + formats[k]) +
                                           " -o " + quoted(out + "/plan"));
        ASSERT_EQ(plan.exit_code, 0) << plan.output;
        json[k] = read_text(out + "/plan/plan.json");
    }
    // The same levels, walls and rooms (the timings and the input's name differ).
    const auto a = nlohmann::json::parse(json[0]), b = nlohmann::json::parse(json[1]);
    ASSERT_TRUE(a.contains("levels"));
    EXPECT_EQ(a["levels"], b["levels"]);
}

}  // namespace
}  // namespace floorscan::testing
