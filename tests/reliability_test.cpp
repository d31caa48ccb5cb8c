// The command against what an adversarial user does: georeferenced scans, stray far points, huge
// meshes, signals in the middle of a run, a user's files in the output folder, broken inputs.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "floorscan/model/floor_plan.h"
#include "support/child_process.h"
#include "support/test_support.h"

namespace floorscan {
namespace {

namespace fs = std::filesystem;
using testing::run_floorscan;

nlohmann::json eval_json(const std::string& plan, const std::string& gt, const char* align) {
    auto eval = run_floorscan("eval '" + plan + "' '" + gt + "' --json --align " + align);
    EXPECT_EQ(eval.exit_code, 0) << eval.output;
    auto start = eval.output.find('{');
    return nlohmann::json::parse(eval.output.substr(start == std::string::npos ? 0 : start));
}

// CPU-time bounds (s) of the checks that bad input costs neither time nor memory: ASan+UBSan
// builds (make asan sets FLOORSCAN_SANITIZED) run the same work 2-8 times slower.
double cpu_bound(double seconds) {
    return std::getenv("FLOORSCAN_SANITIZED") ? 10 * seconds : seconds;
}

bool staging_left(const std::string& dir) {
    if (!fs::exists(dir)) return false;
    for (const auto& e : fs::directory_iterator(dir)) {
        if (e.path().filename().string().rfind(".plan-staging-", 0) == 0) return true;
    }
    return false;
}

// A 12 x 9 m hall (centre lines) with a door, a window and a table under a ceiling `height` m
// high, as a layout for `floorscan simulate`.
std::string hall_layout(double height) {
    char buf[2048];
    std::snprintf(buf, sizeof buf, R"({"schema": "floorscan.layout/1", "name": "hall",
 "capture": {"sensor": "tls", "points": 250000},
 "levels": [{"name": "Hall", "floor_z": 0, "ceiling_z": %.2f,
  "walls": [{"id": "s", "start": [0, 0], "end": [12, 0], "thickness": 0.3},
            {"id": "e", "start": [12, 0], "end": [12, 9], "thickness": 0.3},
            {"id": "n", "start": [12, 9], "end": [0, 9], "thickness": 0.3},
            {"id": "w", "start": [0, 9], "end": [0, 0], "thickness": 0.3}],
  "rooms": [{"id": "r0", "name": "Hall", "outline": [[0, 0], [12, 0], [12, 9], [0, 9]]}],
  "openings": [{"id": "d0", "type": "door", "wall": "s", "at": 3.0, "width": 1.0, "top": 2.1},
               {"id": "w0", "type": "window", "wall": "n", "at": 6.0, "width": 2.0,
                "bottom": 1.0, "top": 3.0}],
  "furniture": [{"type": "table", "center": [5, 4], "size": [2.0, 1.0, 0.75]}]}]})",
                  height);
    return buf;
}

// Halls, gyms and churches: a 7 m and a 12 m ceiling are read in metres (not as a small room in
// feet) and measured; one storey, the room within 1 %, the ceiling within 5 cm.
TEST(TallSpaces, SevenAndTwelveMetreCeilingsAreMeasured) {
    for (double height : {7.0, 12.0}) {
        SCOPED_TRACE(height);
        const std::string dir = testing::temp_dir("tall");
        std::ofstream(dir + "/hall.json") << hall_layout(height);
        auto sim =
            run_floorscan("-q simulate --layout '" + dir + "/hall.json' -o '" + dir + "/scene'");
        ASSERT_EQ(sim.exit_code, 0) << sim.output;
        auto plan =
            run_floorscan("plan '" + dir + "/scene/scan.ply' -o '" + dir + "/plan' --no-render");
        ASSERT_EQ(plan.exit_code, 0) << plan.output;
        // Planned, and said to be out of the usual range of rooms.
        EXPECT_NE(plan.output.find("warning: storey 1"), std::string::npos) << plan.output;
        EXPECT_NE(plan.output.find("a hall"), std::string::npos) << plan.output;
        const model::FloorPlan p = model::load_plan(dir + "/plan/plan.json");
        ASSERT_EQ(p.levels.size(), 1u);
        ASSERT_EQ(p.levels[0].rooms.size(), 1u);
        const model::Room& room = p.levels[0].rooms[0];
        EXPECT_NEAR(room.width_m, 8.7, 0.087);  // interior: 9 m less two half walls
        EXPECT_NEAR(room.length_m, 11.7, 0.117);
        EXPECT_NEAR(room.ceiling_height_m, height, 0.05);
        fs::remove_all(dir);
    }
}

// The same room with and without a survey offset: the same scores, exactly aligned by frames,
// the true floor height in the summary, and plan.dxf in the input's coordinates.
TEST(Georeference, OffsetScenesScoreAsTheSceneWithoutOffset) {
    const std::string dir = testing::temp_dir("geo");
    struct Case {
        const char* name;
        const char* offset;
        const char* format;
        double floor;
    };
    const Case cases[] = {{"plain", "0,0,0", "ply", 0.0},
                          {"utm", "500000,5000000,200", "ply", 200.0},
                          {"far", "10000000,10000000,200", "ply", 200.0},
                          {"xyz", "500000,5000000,200", "xyz", 200.0}};
    nlohmann::json reference;
    for (const auto& c : cases) {
        const std::string d = dir + "/" + c.name;
        auto sim =
            run_floorscan(std::string("-q simulate --preset room-small --points 200000 ") +
                          "--offset " + c.offset + " --format " + c.format + " -o '" + d + "'");
        ASSERT_EQ(sim.exit_code, 0) << sim.output;
        auto plan = run_floorscan("plan '" + d + "/scan." + c.format + "' -o '" + d + "/out'");
        ASSERT_EQ(plan.exit_code, 0) << plan.output;
        char floor[64];
        std::snprintf(floor, sizeof floor, "floor %.2f m", c.floor);
        EXPECT_NE(plan.output.find(floor), std::string::npos) << c.name << ": " << plan.output;
        const nlohmann::json scores = eval_json(d + "/out/plan.json", d + "/gt.json", "frames");
        const auto& overall = scores["overall"];
        EXPECT_DOUBLE_EQ(overall["rooms"]["f1"].get<double>(), 1.0) << c.name;
        EXPECT_GT(overall["rooms"]["mean_iou"].get<double>(), 0.98) << c.name;
        EXPECT_DOUBLE_EQ(overall["corners"][1]["f1"].get<double>(), 1.0) << c.name;
        if (reference.is_null()) {
            reference = overall;
        } else {
            EXPECT_NEAR(overall["rooms"]["mean_iou"].get<double>(),
                        reference["rooms"]["mean_iou"].get<double>(), 5e-3)
                << c.name;
        }
        const model::FloorPlan result = model::load_plan(d + "/out/plan.json");
        const Eigen::Vector3d site = model::site_offset_m(result.frame);
        const std::string dxf = testing::read_text(d + "/out/plan.dxf");
        char declared[96];
        std::snprintf(declared, sizeof declared, "site offset %.6f %.6f", site.x(), site.y());
        EXPECT_NE(dxf.find(declared), std::string::npos) << c.name;
        if (std::string(c.name) == "utm") {
            EXPECT_NEAR(site.x(), 500000, 100) << site.transpose();
            EXPECT_NEAR(site.y(), 5000000, 100) << site.transpose();
            EXPECT_NE(dxf.find("\n 10\n5000"), std::string::npos);  // easting-size coordinates
        }
    }
    // --local draws around the plan's origin.
    const std::string d = dir + "/utm";
    auto local = run_floorscan("-q plan '" + d + "/scan.ply' -o '" + d + "/local' --local");
    ASSERT_EQ(local.exit_code, 0) << local.output;
    EXPECT_NE(testing::read_text(d + "/local/plan.dxf").find("site offset 0.000000 0.000000"),
              std::string::npos);
}

// A room with 4 clusters of 30 points a kilometre away: the images cover the room, not the
// square kilometre (which took 40 GB).
TEST(BoundedMemory, FarOutlierClustersCostNeitherTimeNorMemory) {
    const std::string dir = testing::temp_dir("far");
    auto sim = run_floorscan("-q simulate --preset room-small --points 300000 --format xyz -o '" +
                             dir + "'");
    ASSERT_EQ(sim.exit_code, 0) << sim.output;
    {
        std::ofstream out(dir + "/scan.xyz", std::ios::app);
        const double at[4][2] = {{1000, 0}, {-1000, 2}, {3, 1000}, {700, -700}};
        for (const auto& c : at) {
            for (int i = 0; i < 30; ++i) {
                out << c[0] + 0.003 * i << " " << c[1] + 0.002 * i << " " << 1 + 0.01 * i
                    << " 128 128 128\n";  // the simulated file's x y z r g b
            }
        }
    }
    const auto r =
        testing::run_measured({"plan", dir + "/scan.xyz", "-o", dir + "/out"}, dir + "/log.txt");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    std::printf("plan with far outliers: %.2f s (%.2f s CPU), %.0f MB peak\n", r.seconds,
                r.cpu_seconds, r.peak_mb);
    EXPECT_LE(r.peak_mb, 500.0);
    // CPU time: about 1 s, whatever else the machine runs; the wall time only guards a hang.
    EXPECT_LE(r.cpu_seconds, cpu_bound(2.0));
    EXPECT_LE(r.seconds, 20.0);
    const nlohmann::json scores = eval_json(dir + "/out/plan.json", dir + "/gt.json", "frames");
    EXPECT_DOUBLE_EQ(scores["overall"]["rooms"]["f1"].get<double>(), 1.0);
}

TEST(BoundedMemory, AHugeTriangleIsRefusedAtOnceAndInfoDescribesIt) {
    const std::string dir = testing::temp_dir("triangle");
    testing::write_text(dir + "/t.obj", "v 0 0 0\nv 1000000 0 0\nv 0 1000000 1000000\nf 1 2 3\n");
    const auto plan =
        testing::run_measured({"plan", dir + "/t.obj", "-o", dir + "/out"}, dir + "/plan.txt");
    EXPECT_EQ(plan.exit_code, 1) << plan.output;
    EXPECT_NE(plan.output.find(dir + "/t.obj"), std::string::npos) << plan.output;
    EXPECT_EQ(plan.output.find("internal error"), std::string::npos) << plan.output;
    std::printf("1e6 m triangle: plan %.2f s (%.2f s CPU), %.0f MB\n", plan.seconds,
                plan.cpu_seconds, plan.peak_mb);
    EXPECT_LE(plan.cpu_seconds,
              cpu_bound(2.0));  // CPU time: a busy machine stretches the wall time
    EXPECT_LE(plan.seconds, 20.0);
    const auto info = testing::run_measured({"info", dir + "/t.obj"}, dir + "/info.txt");
    EXPECT_EQ(info.exit_code, 0) << info.output;
    std::printf("1e6 m triangle: info %.2f s (%.2f s CPU), %.0f MB\n", info.seconds,
                info.cpu_seconds, info.peak_mb);
    EXPECT_LE(info.cpu_seconds, cpu_bound(2.0));
    EXPECT_LE(info.seconds, 20.0);
    EXPECT_LE(info.peak_mb, 300.0);
}

// Ctrl-C and kill in the middle of a plan: no staging folder, no outputs, the signal's status.
TEST(Signals, SigintAndSigtermLeaveNoStagingFolder) {
    const std::string dir = testing::temp_dir("signals");
    auto sim = run_floorscan("-q simulate --preset apartment-3 --points 2000000 -o '" + dir + "'");
    ASSERT_EQ(sim.exit_code, 0) << sim.output;
    for (int sig : {SIGINT, SIGTERM, SIGKILL}) {
        const std::string out = dir + "/out" + std::to_string(sig);
        testing::Child child({"plan", dir + "/scan.ply", "-o", out, "--debug"},
                             dir + "/log" + std::to_string(sig));
        // Wait until the run has its staging folder (and is busy reading), then interrupt it.
        for (int i = 0; i < 400 && !staging_left(out); ++i)
            std::this_thread::sleep_for(std::chrono::milliseconds(10));
        std::this_thread::sleep_for(std::chrono::milliseconds(300));
        child.send(sig);
        const auto r = child.wait();
        EXPECT_EQ(r.signal, sig) << r.output;
        EXPECT_FALSE(fs::exists(out + "/plan.json")) << sig;
        if (sig != SIGKILL) {
            EXPECT_FALSE(staging_left(out)) << "signal " << sig;
            continue;
        }
        // SIGKILL cannot be caught: the next run into the folder removes what it left.
        EXPECT_TRUE(staging_left(out));
        auto next = run_floorscan("-q plan '" + dir + "/missing.ply' -o '" + out + "'");
        EXPECT_EQ(next.exit_code, 1);
        auto again = run_floorscan("-q plan '" + dir + "/scan.ply' -o '" + out + "' --no-render");
        EXPECT_EQ(again.exit_code, 0) << again.output;
        EXPECT_FALSE(staging_left(out));
    }
}

TEST(OutputFolder, DebugKeepsTheUsersFilesAndFewerOutputsReplaceTheSet) {
    const std::string dir = testing::temp_dir("debug");
    auto sim = run_floorscan("-q simulate --preset room-small --points 150000 -o '" + dir + "'");
    ASSERT_EQ(sim.exit_code, 0) << sim.output;
    const std::string out = dir + "/out";
    fs::create_directories(out + "/debug");
    testing::write_text(out + "/debug/mine.txt", "the user's notes");
    testing::write_text(out + "/notes.md", "also the user's");
    auto full = run_floorscan("-q plan '" + dir + "/scan.ply' -o '" + out + "' --debug");
    ASSERT_EQ(full.exit_code, 0) << full.output;
    EXPECT_TRUE(fs::exists(out + "/plan.svg"));
    EXPECT_TRUE(fs::exists(out + "/debug/level1_rooms.png"));
    EXPECT_EQ(testing::read_text(out + "/debug/mine.txt"), "the user's notes");
    auto lean = run_floorscan("-q plan '" + dir + "/scan.ply' -o '" + out + "' --no-render");
    ASSERT_EQ(lean.exit_code, 0) << lean.output;
    for (const char* stale :
         {"plan.svg", "plan.png", "plan.pdf", "plan.dxf", "debug/level1_rooms.png"}) {
        EXPECT_FALSE(fs::exists(out + "/" + stale)) << stale;
    }
    EXPECT_TRUE(fs::exists(out + "/plan.json"));
    EXPECT_EQ(testing::read_text(out + "/debug/mine.txt"), "the user's notes");
    EXPECT_EQ(testing::read_text(out + "/notes.md"), "also the user's");
}

TEST(Messages, BadInputExitsOneNamingTheFileNeverInternalError) {
    const std::string dir = testing::temp_dir("messages");
    struct Case {
        std::string args;
        std::string names;
    };
    testing::write_text(dir + "/huge.json", R"({"levels": [{"floor_z": 1e400}]})");
    testing::write_text(dir + "/rooms.json", R"({"levels": [{"rooms": "x"}]})");
    testing::write_text(dir + "/levels.json", R"({"levels": ["a", "b"]})");
    testing::write_text(dir + "/good.json", R"({"levels": []})");
    testing::write_text(dir + "/a-file", "x");
    testing::write_text(dir + "/room.xyz", "0 0 0\n1 0 0\n");
    const Case cases[] = {
        {"plan '" + dir + "/missing.ply' -o '" + dir + "/o1'", dir + "/missing.ply"},
        {"plan '" + dir + "' -o '" + dir + "/o2'", "is a folder"},
        {"plan '" + dir + "/room.xyz' -o '" + dir + "/a-file'", dir + "/a-file"},
        {"plan '" + dir + "/room.xyz' -o '" + dir + "/a-file/below'", dir + "/a-file/below"},
        {"eval '" + dir + "/huge.json' '" + dir + "/good.json'", dir + "/huge.json"},
        {"eval '" + dir + "/rooms.json' '" + dir + "/good.json'", "levels[0].rooms"},
        {"eval '" + dir + "/good.json' '" + dir + "/levels.json'", "levels[0]: expected an object"},
        {"eval '" + dir + "/missing.json' '" + dir + "/good.json'", dir + "/missing.json"},
        {"info '" + dir + "/missing.ply'", dir + "/missing.ply"},
    };
    for (const auto& c : cases) {
        auto r = run_floorscan(c.args);
        EXPECT_EQ(r.exit_code, 1) << c.args << "\n" << r.output;
        EXPECT_NE(r.output.find(c.names), std::string::npos) << c.args << "\n" << r.output;
        EXPECT_EQ(r.output.find("internal error"), std::string::npos) << r.output;
        EXPECT_FALSE(fs::exists(dir + "/o1")) << "a failed run made its output folder";
    }
    EXPECT_EQ(run_floorscan("plan").exit_code, 2);  // usage: no scan given
}

// A LAS whose scale factor and offset of one axis are negated (its coordinates the mirror image
// of the room, against the integer grid) is the same room, the right way up; a scale of 1e-300
// is refused at once. (Negating only the z scale also moves the room by twice the offset, 4 cm
// here: a shift the up-axis detection does not yet survive on this scene.)
TEST(LasScales, NegativeScalesAreMirroredAxesAndAbsurdOnesAreRefused) {
    const std::string dir = testing::temp_dir("las");
    auto sim = run_floorscan("-q simulate --preset room-small --points 200000 --format las -o '" +
                             dir + "'");
    ASSERT_EQ(sim.exit_code, 0) << sim.output;
    const std::string las = testing::read_text(dir + "/scan.las");
    auto patched = [&](const std::string& name, int axis, double factor) {
        std::string copy = las;
        double scale = 0;
        std::memcpy(&scale, copy.data() + 131 + 8 * axis, 8);
        scale *= factor;
        std::memcpy(copy.data() + 131 + 8 * axis, &scale, 8);
        double offset = 0;
        std::memcpy(&offset, copy.data() + 155 + 8 * axis, 8);
        if (factor < 0) offset = -offset;
        std::memcpy(copy.data() + 155 + 8 * axis, &offset, 8);
        testing::write_text(dir + "/" + name, copy);
        return dir + "/" + name;
    };
    for (int axis = 0; axis < 3; ++axis) {
        const std::string file = patched("neg" + std::to_string(axis) + ".las", axis, -1.0);
        auto plan =
            run_floorscan("plan '" + file + "' -o '" + dir + "/out" + std::to_string(axis) + "'");
        ASSERT_EQ(plan.exit_code, 0) << plan.output;
        const model::FloorPlan result =
            model::load_plan(dir + "/out" + std::to_string(axis) + "/plan.json");
        ASSERT_EQ(result.levels.size(), 1u);
        ASSERT_EQ(result.levels[0].rooms.size(), 1u) << plan.output;
        const model::Room& room = result.levels[0].rooms[0];
        EXPECT_NEAR(room.width_m, 2.50, 0.02) << "axis " << axis;
        EXPECT_NEAR(room.length_m, 3.00, 0.02) << "axis " << axis;
        EXPECT_NEAR(room.ceiling_height_m, 2.60, 0.03) << "axis " << axis;
    }
    const std::string tiny = patched("tiny.las", 0, 1e-296);
    const auto r = testing::run_measured({"plan", tiny, "-o", dir + "/tiny"}, dir + "/tiny.txt");
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("scale factor"), std::string::npos) << r.output;
    EXPECT_LE(r.cpu_seconds, cpu_bound(2.0));
}

// The two plans that took minutes and gigabytes: one room of 200 000 vertices, and 5000 rooms
// scored against themselves (fitted: the files record no input). Timed in CPU seconds, which a
// busy machine does not inflate much.
TEST(EvalLimits, HugePlansAreScoredQuickly) {
    const std::string dir = testing::temp_dir("evalbig");
    {
        std::ofstream out(dir + "/circle.json");
        out << R"({"levels": [{"rooms": [{"polygon": [)";
        for (int k = 0; k < 200000; ++k) {
            const double a = 2 * M_PI * k / 200000;
            out << (k ? "," : "") << "[" << 5 * std::cos(a) << "," << 5 * std::sin(a) << "]";
        }
        out << "]}]}]}";
        std::ofstream rooms(dir + "/rooms.json");
        rooms << R"({"levels": [{"rooms": [)";
        for (int i = 0; i < 5000; ++i) {
            const double x = 4.1 * (i % 71), y = 4.1 * (i / 71);
            rooms << (i ? "," : "") << "{\"polygon\": [[" << x << "," << y << "],[" << x + 4 << ","
                  << y << "],[" << x + 4 << "," << y + 4 << "],[" << x << "," << y + 4 << "]]}";
        }
        rooms << "]}]}";
    }
    for (const char* name : {"circle", "rooms"}) {
        const std::string file = dir + "/" + name + ".json";
        const auto r = testing::run_measured({"eval", file, file, "--json"}, dir + "/out.txt");
        EXPECT_EQ(r.exit_code, 0) << r.output.substr(0, 500);
        std::printf("eval %s against itself: %.2f s CPU, %.2f s wall, %.0f MB\n", name,
                    r.cpu_seconds, r.seconds, r.peak_mb);
        EXPECT_LE(r.cpu_seconds, cpu_bound(10.0));
        EXPECT_LE(r.peak_mb, 1000.0);
        const auto start = r.output.find('{');
        ASSERT_NE(start, std::string::npos) << r.output;
        const auto j = nlohmann::json::parse(r.output.substr(start));
        EXPECT_DOUBLE_EQ(j["overall"]["rooms"]["f1"].get<double>(), 1.0) << name;
    }
}

TEST(Messages, AMillimetreScanReadAsMetresSaysSo) {
    const std::string dir = testing::temp_dir("units");
    auto sim = run_floorscan("-q simulate --preset room-small --points 200000 --units mm -o '" +
                             dir + "'");
    ASSERT_EQ(sim.exit_code, 0) << sim.output;
    auto plan = run_floorscan("plan '" + dir + "/scan.ply' -o '" + dir + "/out' --units m");
    EXPECT_EQ(plan.exit_code, 1) << plan.output;
    EXPECT_NE(plan.output.find("--units"), std::string::npos) << plan.output;
    EXPECT_NE(plan.output.find("mm"), std::string::npos) << plan.output;
}

}  // namespace
}  // namespace floorscan
