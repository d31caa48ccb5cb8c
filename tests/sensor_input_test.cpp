// `floorscan sensor` on bad or doubtful input: each error exits 1 with one line naming the file
// (and the position where there is one); doubtful input is read and warned about.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "support/test_support.h"

namespace floorscan::testing {
namespace {

const char* kFrame = "1000,1001\n1000,1000\n";

void frames(const std::string& dir, const std::string& stem, int n, const char* content = kFrame) {
    std::filesystem::create_directories(dir);
    for (int i = 0; i < n; ++i) {
        write_text(dir + "/" + stem + "_" + std::to_string(i) + ".csv", content);
    }
}

// Exit 1, one line, naming every needle.
void expect_input_error(const CommandResult& r, const std::vector<std::string>& needles) {
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
    for (const auto& n : needles)
        EXPECT_NE(r.output.find(n), std::string::npos) << n << "\n" << r.output;
}

CommandResult analyze(const std::string& dir, const std::string& extra = "") {
    return run_floorscan("sensor analyze '" + dir + "' " + extra + " -o '" + dir + "/out'");
}

TEST(SensorInput, AFrameNumberIsNotADistance) {
    std::string dir = temp_dir("token");
    frames(dir, "depth_00", 3);  // depth_00_0.csv ... : "00" has a leading zero
    write_text(dir + "/depth_005.csv", kFrame);
    expect_input_error(analyze(dir), {"depth_00", "no distance in the file name", "leading zero"});
    // The rule is in the help, with examples.
    auto help = run_floorscan("sensor analyze --help");
    EXPECT_NE(help.output.find("kinect_1500_07.csv"), std::string::npos) << help.output;
    EXPECT_NE(help.output.find("depth_005.csv"), std::string::npos) << help.output;
    // --distance or distances.csv give the distance instead.
    EXPECT_EQ(analyze(dir, "--distance 1500").exit_code, 0);
    write_text(dir + "/distances.csv", "file,distance_mm\ndepth_*.csv,1500\n");
    auto r = analyze(dir);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    auto m = nlohmann::json::parse(read_text(dir + "/out/metrics.json"));
    EXPECT_EQ(m["distances"][0]["distance_mm"], 1500.0);
    EXPECT_EQ(m["distances"][0]["frames"], 4);
}

TEST(SensorInput, OneFrameIsAnError) {
    std::string dir = temp_dir("one");
    frames(dir, "k_1000", 1);
    expect_input_error(analyze(dir), {"k_1000_0.csv", "1 frame at 1000 mm", "at least 2 frames"});
}

TEST(SensorInput, FewFramesAndUnequalCountsAreWarned) {
    std::string dir = temp_dir("few");
    frames(dir, "k_1000", 2);
    frames(dir, "k_2000", 7);
    auto r = analyze(dir);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("only 2 frames at 1000 mm"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("only 7 frames at 2000 mm"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("the distances have 2 to 7 frames"), std::string::npos) << r.output;
    auto m = nlohmann::json::parse(read_text(dir + "/out/metrics.json"));
    EXPECT_GE(m["warnings"].size(), 3u);
}

TEST(SensorInput, AnAllZeroFrameCountsAsZeroFill) {
    std::string dir = temp_dir("zero");
    frames(dir, "k_1000", 3);
    write_text(dir + "/k_1000_9.csv", "0,0\n0,0\n");
    auto r = analyze(dir);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("1 of 4 frames at 1000 mm have no valid pixel"), std::string::npos)
        << r.output;
    auto m = nlohmann::json::parse(read_text(dir + "/out/metrics.json"));
    EXPECT_NEAR(m["distances"][0]["fill_rate_pct"].get<double>(), 75.0, 1e-9);
    EXPECT_EQ(m["distances"][0]["empty_frames"], 1);
    // A distance that never returns anything is reported too: 0 % fill, FAIL.
    std::string none = temp_dir("none");
    frames(none, "k_1000", 3);
    frames(none, "k_6000", 3, "0,0\n0,0\n");
    r = analyze(none);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    m = nlohmann::json::parse(read_text(none + "/out/metrics.json"));
    EXPECT_EQ(m["distances"][1]["fill_rate_pct"], 0.0);
    EXPECT_EQ(m["distances"][1]["verdict"]["pass"], false);
    EXPECT_TRUE(m["distances"][1]["noisy_pixels_pct"].is_null());
}

TEST(SensorInput, MetresWithoutValueScaleAreWarned) {
    std::string dir = temp_dir("metres");
    frames(dir, "k_1500", 3, "1.500 1.501\n1.499 1.500\n");
    auto r = analyze(dir);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("implausible units at 1500 mm"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("--value-scale 1000"), std::string::npos) << r.output;
    r = analyze(dir, "--value-scale 1000");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_EQ(r.output.find("implausible"), std::string::npos) << r.output;
}

TEST(SensorInput, BlankSeparatedCsvIsRead) {
    std::string dir = temp_dir("blank");
    frames(dir, "k_1000", 3, "1000 1001  1002\n 999 1000 1001\n");
    auto r = analyze(dir);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    auto m = nlohmann::json::parse(read_text(dir + "/out/metrics.json"));
    EXPECT_EQ(m["distances"][0]["width"], 3);
    EXPECT_NEAR(m["distances"][0]["mean_depth_mm"].get<double>(), 1000.5, 1e-9);
}

TEST(SensorInput, MixedResolutionsNameBothFiles) {
    std::string dir = temp_dir("mixed");
    frames(dir, "k_1000", 2);
    write_text(dir + "/k_1000_5.csv", "1,2,3\n4,5,6\n");
    expect_input_error(analyze(dir), {"k_1000_5.csv", "mixed resolutions", "k_1000_0.csv"});
}

TEST(SensorInput, UnreadableFramesNameTheFileAndPosition) {
    std::string png = temp_dir("png");
    frames(png, "k_1000", 2);
    write_text(png + "/k_1000_7.png", "\x89PNG\r\n\x1a\ntruncated");
    expect_input_error(analyze(png), {"k_1000_7.png", "PNG"});
    std::string ragged = temp_dir("ragged");
    frames(ragged, "k_1000", 2);
    write_text(ragged + "/k_1000_3.csv", "1,2\n3\n");
    expect_input_error(analyze(ragged), {"k_1000_3.csv", "line 2", "row has 1 values"});
    std::string neg = temp_dir("negative");
    frames(neg, "k_1000", 2);
    write_text(neg + "/k_1000_4.csv", "1,2\n3,-4\n");
    expect_input_error(analyze(neg), {"k_1000_4.csv", "line 2", "out of range"});
    std::string text = temp_dir("text");
    frames(text, "k_1000", 2);
    write_text(text + "/k_1000_4.csv", "1,2\n3,abc\n");
    expect_input_error(analyze(text), {"k_1000_4.csv", "line 2", "not a number"});
}

TEST(SensorInput, BadManifestsNameTheLine) {
    std::string dir = temp_dir("manifest");
    write_text(dir + "/a.csv", kFrame);
    write_text(dir + "/manifest.csv", "file,distance_mm\na.csv,1000\na.csv,far\n");
    expect_input_error(analyze(dir), {"manifest.csv", "line 3", "far"});
    write_text(dir + "/manifest.csv", "file\na.csv\n");
    expect_input_error(analyze(dir), {"manifest.csv", "line 1", "distance_mm"});
    std::string json = temp_dir("manifestjson");
    write_text(json + "/manifest.json", R"([{"file": "a.csv"}])");
    expect_input_error(analyze(json), {"manifest.json", "entry 0"});
}

TEST(SensorInput, MissingAndEmptyInputs) {
    std::string dir = temp_dir("missing");
    expect_input_error(run_floorscan("sensor analyze '" + dir + "/nothing' -o '" + dir + "/o'"),
                       {"nothing", "no such file"});
    expect_input_error(analyze(dir), {dir, "no depth frames"});
}

TEST(SensorInput, BadSceneRoomAndMetricsFiles) {
    std::string dir = temp_dir("extras");
    frames(dir, "k_1000", 2);
    write_text(
        dir + "/regions.json",
        R"({"regions": [{"x0": 1, "y0": 1, "x1": 0, "y1": 2, "offset_mm": 5}], "wall_distance_mm": 1000})");
    frames(dir + "/scene", "k_1000", 2);
    expect_input_error(analyze(dir, "--regions '" + dir + "/regions.json'"),
                       {"regions.json", "region 0", "bounds"});
    frames(dir + "/scene2", "k_1000", 2);
    frames(dir + "/scene2", "k_2000", 2);
    write_text(dir + "/scene2/regions.json",
               R"({"regions": [{"x": 1, "y": 1, "offset_mm": 5}], "wall_distance_mm": 1000})");
    expect_input_error(analyze(dir, "--scene '" + dir + "/scene2'"),
                       {"scene2", "one sensor at one distance"});
    write_text(
        dir + "/outside.json",
        R"({"regions": [{"label": "far", "x": 9, "y": 9, "offset_mm": 5}], "wall_distance_mm": 1000})");
    expect_input_error(analyze(dir, "--regions '" + dir + "/outside.json'"),
                       {"outside.json", "far", "outside the 2x2 image"});
    write_text(dir + "/room.json", R"({"schema": "floorscan.sensor-room/1", "width": {}})");
    expect_input_error(analyze(dir, "--no-scene --room '" + dir + "/room.json'"),
                       {"room.json", "width"});
    expect_input_error(run_floorscan("sensor compare '" + dir + "/room.json'"),
                       {"room.json", "not a floorscan.sensor/1 metrics.json"});
    write_text(dir + "/bad.json", "{");
    expect_input_error(run_floorscan("sensor compare '" + dir + "/bad.json'"),
                       {"bad.json", "JSON"});
}

TEST(SensorInput, UsageErrorsExit2) {
    std::string dir = temp_dir("usage");
    frames(dir, "k_1000", 2);
    EXPECT_EQ(analyze(dir, "--method nonsense").exit_code, 2);
    EXPECT_EQ(analyze(dir, "--roi-px 1,2,3").exit_code, 2);
    EXPECT_EQ(analyze(dir, "--max-noisy 150").exit_code, 2);
    auto r = analyze(dir, "--roi-px 0,0,5,5");  // outside the 2 x 2 frames
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find("outside the 2x2 image"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace floorscan::testing
