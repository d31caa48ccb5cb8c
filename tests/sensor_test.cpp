#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "floorscan/model/floor_plan.h"
#include "support/test_support.h"

namespace floorscan::testing {
namespace {

nlohmann::json read_json(const std::string& path) { return nlohmann::json::parse(read_text(path)); }

bool is_png(const std::string& path) { return read_text(path).rfind("\x89PNG\r\n\x1a\n", 0) == 0; }

TEST(SensorCli, SimulateAnalyzeWritesEveryOutputWithTheSchemaKeys) {
    std::string dir = temp_dir("sim");
    auto sim = run_floorscan(
        "sensor simulate --model realsense_d435 --distances 500:2000:500 "
        "--frames 12 --width 80 --height 60 -o '" +
        dir + "/rec'");
    ASSERT_EQ(sim.exit_code, 0) << sim.output;
    auto an = run_floorscan("sensor analyze '" + dir + "/rec' -o '" + dir + "/out'");
    ASSERT_EQ(an.exit_code, 0) << an.output;
    EXPECT_NE(an.output.find("no intrinsics"), std::string::npos) << an.output;
    nlohmann::json m = read_json(dir + "/out/metrics.json");
    EXPECT_EQ(m["schema"], "floorscan.sensor/1");
    EXPECT_EQ(m["sensor"], "realsensed435");
    ASSERT_EQ(m["distances"].size(), 4u);
    for (const char* key :
         {"distance_mm", "frames", "width", "height", "zero_pixels_pct", "noisy_pixels_pct",
          "mean_depth_mm", "mean_depth_clean_mm", "offset_pct", "offset_clean_pct", "avg_range_mm",
          "avg_range_clean_mm", "range_bins_pct", "temporal_std_mm", "fill_rate_pct",
          "plane_fit_rms_mm", "z_accuracy_pct", "tilt_deg"}) {
        EXPECT_TRUE(m["distances"][0].contains(key)) << key;
    }
    for (const auto& d : m["distances"]) {
        double sum = 0;
        for (const char* bin : {"0", "1", "2", "3", "4", "5", "6-10", "11-15", "16-25", "26+"}) {
            sum += d["range_bins_pct"][bin].get<double>();
        }
        EXPECT_NEAR(sum, 100.0, 1e-6);
        EXPECT_EQ(d["frames"], 12);
        // D435 model: sigma = z^2 * 0.08 / (424 * 0.05) m.
        double z = d["distance_mm"].get<double>() / 1000;
        double sigma = z * z * 0.08 / (424 * 0.05) * 1000;
        EXPECT_NEAR(d["temporal_std_mm"].get<double>(), sigma, 0.12 * sigma);
    }
    for (const char* key : {"a", "b", "c"}) EXPECT_TRUE(m["noise_model"][key].is_number());
    EXPECT_TRUE(m.contains("bias_model"));
    // D435 at 12 frames: sigma 3.8 mm at 1 m keeps ranges within 25 mm; at 1.5 m (8.5 mm) most
    // pixels are noisy, so the usable range (noise test included) ends at 1 m.
    EXPECT_EQ(m["usable_range_mm"], 1000.0);
    EXPECT_EQ(m["distances"][1]["verdict"]["pass"], true);
    EXPECT_EQ(m["distances"][2]["verdict"]["noise"]["pass"], false);
    EXPECT_EQ(m["summary"]["pass"], false);
    for (const char* key : {"dqt", "dissertation", "depth_unit_mm", "flying_pixels_pct",
                            "temporal_std_all_mm", "verdict"}) {
        EXPECT_TRUE(m["distances"][0].contains(key)) << key;
    }
    EXPECT_EQ(m["distances"][0]["depth_unit_mm"], 1.0);
    EXPECT_TRUE(m["noise_model"]["ci95_at_1m_mm"].is_number());
    for (const char* f : {"report.md", "report.html", "accuracy.csv", "noise.csv", "bins.csv"}) {
        EXPECT_TRUE(std::filesystem::exists(dir + "/out/" + f)) << f;
    }
    std::string html = read_text(dir + "/out/report.html");
    EXPECT_NE(html.find("<svg"), std::string::npos);
    EXPECT_EQ(html.find("src=\"plots/"), std::string::npos);  // self-contained
    for (const char* p : {"range_vs_distance", "accuracy_vs_distance", "range_bins", "noise_model",
                          "heatmap_mean_1000", "heatmap_range_1000", "heatmap_valid_1000"}) {
        EXPECT_TRUE(is_png(dir + "/out/plots/" + p + ".png")) << p;
        EXPECT_NE(read_text(dir + "/out/plots/" + p + ".svg").find("<svg"), std::string::npos) << p;
    }
    std::string bins = read_text(dir + "/out/bins.csv");
    EXPECT_EQ(bins.rfind("distance_mm,0,1,2,3,4,5,6-10,11-15,16-25,26+\n", 0), 0u);
}

TEST(SensorCli, CompareRanksAndSaysWhy) {
    std::string dir = temp_dir("cmp");
    for (const char* model : {"tls", "kinect_v1"}) {
        auto sim =
            run_floorscan(std::string("sensor simulate --no-scene --model ") + model +
                          " --distances 1000:4000:1000 --frames 8 --width 48 --height 36 -o '" +
                          dir + "/" + model + "'");
        ASSERT_EQ(sim.exit_code, 0) << sim.output;
        auto an = run_floorscan("-q sensor analyze '" + dir + "/" + model + "' -o '" + dir + "/m_" +
                                model + "'");
        ASSERT_EQ(an.exit_code, 0) << an.output;
    }
    auto cmp = run_floorscan("sensor compare '" + dir + "/m_kinect_v1/metrics.json' '" + dir +
                             "/m_tls/metrics.json' -o '" + dir + "/cmp'");
    ASSERT_EQ(cmp.exit_code, 0) << cmp.output;
    // The terrestrial laser scanner (2 mm, no dropout) ranks first and passes; the Kinect's
    // per-pixel ranges exceed 25 mm at long range, so it fails on noisy pixels.
    auto first = cmp.output.find("| 1 | tls |");
    EXPECT_NE(first, std::string::npos) << cmp.output;
    EXPECT_NE(cmp.output.find("1. tls: PASS"), std::string::npos) << cmp.output;
    EXPECT_NE(cmp.output.find("2. kinectv1: FAIL"), std::string::npos) << cmp.output;
    EXPECT_NE(cmp.output.find("noise (noisy pixels)"), std::string::npos) << cmp.output;
    nlohmann::json j = read_json(dir + "/cmp/compare.json");
    EXPECT_EQ(j["sensors"][0]["sensor"], "tls");
    EXPECT_EQ(j["sensors"][0]["pass"], true);
    auto bad = run_floorscan("sensor compare '" + dir + "/cmp/compare.md'");
    EXPECT_EQ(bad.exit_code, 1) << bad.output;
}

TEST(SensorCli, BadFramesFailWithTheFileName) {
    std::string dir = temp_dir("bad");
    write_text(dir + "/k_1000_0.csv", "1000,1000\n1000,1000\n");
    write_text(dir + "/k_1000_1.csv", "1000,1000,1000\n1000,1000,1000\n");
    auto r = run_floorscan("sensor analyze '" + dir + "' -o '" + dir + "/out'");
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.output.find("k_1000_1.csv"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("mixed resolutions"), std::string::npos) << r.output;
    std::string empty = temp_dir("empty");
    write_text(empty + "/k_1000_0.csv", "0,0\n0,0\n");
    r = run_floorscan("sensor analyze '" + empty + "' -o '" + empty + "/out'");
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.output.find("k_1000_0.csv"), std::string::npos) << r.output;
    std::string broken = temp_dir("broken");
    write_text(broken + "/k_1000_0.png", "\x89PNG\r\n\x1a\ntruncated");
    r = run_floorscan("sensor analyze '" + broken + "' -o '" + broken + "/out'");
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.output.find("k_1000_0.png"), std::string::npos) << r.output;
    r = run_floorscan("sensor simulate --model nokia -o '" + dir + "/x'");
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find("kinect_v1"), std::string::npos) << r.output;
}

TEST(SensorCli, RealsenseBagIsReadAndReported) {
    const std::string rel = "sensor-realsense-d435-bag/single_depth_color_640x480.bag";
    FLOORSCAN_REQUIRE_SHARED(rel);
    std::string dir = temp_dir("bag");
    auto r =
        run_floorscan("sensor analyze '" + shared_data(rel) + "' --distance 1500 -o '" + dir + "'");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    nlohmann::json m = read_json(dir + "/metrics.json");
    EXPECT_EQ(m["sensor"], "Intel RealSense D435");
    EXPECT_EQ(m["intrinsics"]["source"], "bag");
    EXPECT_NEAR(m["intrinsics"]["fx"].get<double>(), 390.431, 1e-3);
    EXPECT_NEAR(m["intrinsics"]["baseline_mm"].get<double>(), 50.17, 1e-3);
    const auto& d = m["distances"][0];
    EXPECT_EQ(d["frames"], 2);
    EXPECT_EQ(d["width"], 640);
    // SOURCE.md: frame 1 has 286,520 valid pixels of 307,200 (6.7 % zero).
    EXPECT_GT(d["zero_pixels_pct"].get<double>(), 3.0);
    EXPECT_LT(d["zero_pixels_pct"].get<double>(), 12.0);
    EXPECT_TRUE(d["subpixel_rms_px"].is_number());
    EXPECT_GT(d["fill_rate_pct"].get<double>(), 50.0);
}

TEST(SensorCli, TumAndRedwoodFramesAreReported) {
    FLOORSCAN_REQUIRE_SHARED("sensor-open3d-rgbd-formats/redwood-5frames/depth/00000.png");
    std::string dir = temp_dir("redwood");
    auto r = run_floorscan("sensor analyze '" +
                           shared_data("sensor-open3d-rgbd-formats/redwood-5frames/depth") +
                           "' --distance 2000 --sensor redwood -o '" + dir + "'");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    nlohmann::json m = read_json(dir + "/metrics.json");
    EXPECT_EQ(m["distances"][0]["frames"], 5);
    // About 38,000 to 40,000 of 307,200 pixels are 0 in each frame (SOURCE.md).
    EXPECT_NEAR(m["distances"][0]["zero_pixels_pct"].get<double>(), 12.7, 0.7);
    // PrimeSense disparity steps of 13 to 17 mm near 2 m.
    double step = m["distances"][0]["quantization_step_mm"].get<double>();
    EXPECT_GT(step, 5.0);
    EXPECT_LT(step, 25.0);
    // One TUM frame is too few for temporal metrics: an error naming the file. Listed twice in a
    // manifest it is read and reported (its facts: 58,950 invalid pixels).
    std::string tum = temp_dir("tum");
    const std::string tum_png = shared_data("sensor-open3d-rgbd-formats/TUM_depth.png");
    r = run_floorscan("sensor analyze '" + tum_png + "' --png-scale tum --distance 2400 -o '" +
                      tum + "/one'");
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("TUM_depth.png"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("at least 2 frames"), std::string::npos) << r.output;
    write_text(tum + "/manifest.json", "[{\"file\": \"" + tum_png +
                                           "\", \"distance_mm\": 2400, \"sensor\": \"tum\"}, "
                                           "{\"file\": \"" +
                                           tum_png +
                                           "\", \"distance_mm\": 2400, \"sensor\": \"tum\"}]");
    r = run_floorscan("sensor analyze '" + tum + "/manifest.json' --png-scale tum -o '" + tum +
                      "/out'");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    nlohmann::json t = read_json(tum + "/out/metrics.json");
    EXPECT_NEAR(t["distances"][0]["zero_pixels_pct"].get<double>(), 100.0 * 58950 / 307200, 1e-6);
    EXPECT_EQ(t["distances"][0]["depth_unit_mm"], 0.2);  // 1/5000 m
    EXPECT_NEAR(t["distances"][0]["mean_depth_mm"].get<double>(), 2700, 900);
}

TEST(SensorCli, ResolutionSceneFromSimulation) {
    std::string dir = temp_dir("res");
    auto sim = run_floorscan(
        "sensor simulate --model kinect_v2 --distances 1200 --frames 8 "
        "--width 96 --height 72 -o '" +
        dir + "/rec'");
    ASSERT_EQ(sim.exit_code, 0) << sim.output;
    auto r = run_floorscan("sensor resolution '" + dir + "/rec/scene' --regions '" + dir +
                           "/rec/scene/regions.json' -o '" + dir + "/res'");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    nlohmann::json j = read_json(dir + "/res/resolution.json");
    ASSERT_EQ(j["regions"].size(), 5u);
    for (const auto& region : j["regions"]) {
        EXPECT_NEAR(region["error_mm"].get<double>(), 0.0, 1.5) << region["label"];
    }
    EXPECT_LT(j["mean_abs_error_mm"].get<double>(), 1.0);
}

TEST(SensorCli, RoomCheckReportsDimensionErrors) {
    std::string dir = temp_dir("room");
    model::FloorPlan plan;
    model::Level level;
    model::Room room;
    room.id = "r1";
    room.name = "living";
    room.polygon = {{0, 0}, {4.05, 0}, {4.05, 3.02}, {0, 3.02}};
    model::finish_room_geometry(room);
    room.ceiling_height_m = 2.46;
    level.rooms.push_back(room);
    plan.levels.push_back(level);
    model::save_plan(plan, dir + "/plan.json");
    auto r = run_floorscan("sensor room --plan '" + dir +
                           "/plan.json' --width 3.00 --length 4.00 "
                           "--height 2.50 -o '" +
                           dir + "/room.json'");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    nlohmann::json j = read_json(dir + "/room.json");
    EXPECT_NEAR(j["width"]["error_m"].get<double>(), 0.02, 1e-9);
    EXPECT_NEAR(j["length"]["error_m"].get<double>(), 0.05, 1e-9);
    EXPECT_NEAR(j["height"]["error_pct"].get<double>(), -1.6, 1e-9);
    EXPECT_NEAR(j["max_abs_error_m"].get<double>(), 0.05, 1e-9);
    auto bad = run_floorscan("sensor room --plan '" + dir + "/plan.json' --width 0 --length 4");
    EXPECT_EQ(bad.exit_code, 2) << bad.output;
}

// The room-modelling check with a reconstruction: the app plans the cloud, then compares the
// largest room with the tape (here the simulator's exact 4.2 x 3.6 x 2.6 m room).
TEST(SensorCli, RoomCheckPlansACloud) {
    std::string dir = temp_dir("room_cloud");
    auto sim =
        run_floorscan("-q simulate --preset room-medium --points 150000 --sensor kinect_v1 -o '" +
                      dir + "/scan'");
    ASSERT_EQ(sim.exit_code, 0) << sim.output;
    auto r =
        run_floorscan("sensor room --cloud '" + dir + "/scan/scan.ply' --plan-dir '" + dir +
                      "/plan' --width 3.6 --length 4.2 --height 2.6 -o '" + dir + "/room.json'");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_TRUE(std::filesystem::exists(dir + "/plan/plan.json"));
    nlohmann::json j = read_json(dir + "/room.json");
    EXPECT_LT(std::abs(j["width"]["error_pct"].get<double>()), 1.0);
    EXPECT_LT(std::abs(j["length"]["error_pct"].get<double>()), 1.0);
    EXPECT_LT(std::abs(j["height"]["error_pct"].get<double>()), 1.0);
    auto both = run_floorscan("sensor room --cloud a.ply --plan b.json --width 3 --length 4");
    EXPECT_EQ(both.exit_code, 2) << both.output;
}

// Kinect capture without hardware: libfreenect's fakenect replays a dump of raw 11-bit
// disparity PGMs (the layout its recorder writes) through the same API.
TEST(SensorCli, CaptureReplaysAFakenectDump) {
    const std::string fakenect_lib = "/usr/lib/x86_64-linux-gnu/fakenect";
    if (!std::filesystem::exists(fakenect_lib + "/libfreenect.so")) {
        GTEST_SKIP() << "fakenect (libfreenect-bin) is not installed";
    }
    std::string dump = temp_dir("dump");
    std::string raw(640 * 480 * 2, '\0');
    for (std::size_t i = 0; i < raw.size(); i += 2) {
        std::uint16_t v = (i / 2) % 640 < 8 ? 2047 : 900;  // a stripe of no-return pixels
        raw[i] = static_cast<char>(v & 0xFF);
        raw[i + 1] = static_cast<char>(v >> 8);
    }
    std::string index;
    for (int i = 0; i < 6; ++i) {
        // fakenect sleeps for the gaps between these timestamps: keep them at 30 frames a second.
        char name_buf[64];
        std::snprintf(name_buf, sizeof name_buf, "d-%.6f-%06d.pgm", 1.0 + i / 30.0, i);
        std::string name = name_buf;
        write_text(dump + "/" + name, "P5 640 480 65535\n" + raw);
        index += name + "\n";
    }
    write_text(dump + "/INDEX.txt", index);
    std::string out = temp_dir("captured");
    setenv("FAKENECT_PATH", dump.c_str(), 1);
    const char* old_ld = std::getenv("LD_LIBRARY_PATH");
    std::string saved = old_ld ? old_ld : "";
    setenv("LD_LIBRARY_PATH", fakenect_lib.c_str(), 1);
    auto r = run_floorscan("sensor capture --distance 1825 --frames 4 --rate 30 -o '" + out + "'");
    if (old_ld) {
        setenv("LD_LIBRARY_PATH", saved.c_str(), 1);
    } else {
        unsetenv("LD_LIBRARY_PATH");
    }
    unsetenv("FAKENECT_PATH");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    for (int i = 0; i < 4; ++i) {
        EXPECT_TRUE(std::filesystem::exists(out + "/kinect_1825_0" + std::to_string(i) + ".csv"));
    }
    auto an = run_floorscan("sensor analyze '" + out + "' -o '" + out + "/report'");
    ASSERT_EQ(an.exit_code, 0) << an.output;
    nlohmann::json m = read_json(out + "/report/metrics.json");
    const auto& d = m["distances"][0];
    EXPECT_EQ(d["frames"], 4);
    // raw 900 -> 351.3 / (1092.5 - 900) m = 1824.9 mm (NYU model); 8 of 640 columns invalid.
    EXPECT_NEAR(d["mean_depth_mm"].get<double>(), 351.3 / 192.5 * 1000, 0.1);
    EXPECT_NEAR(d["zero_pixels_pct"].get<double>(), 100.0 * 8 / 640, 1e-6);
}

}  // namespace
}  // namespace floorscan::testing
