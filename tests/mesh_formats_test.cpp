#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "floorscan/io/mesh_writers.h"
#include "floorscan/io/reader.h"
#include "floorscan/model/floor_plan.h"
#include "support/test_support.h"

// The mesh formats read through Assimp plan like the clouds and meshes the own readers take.
namespace floorscan {
namespace {

using testing::run_floorscan;

struct RoomSize {
    double area = 0, width = 0, length = 0;
};

std::vector<RoomSize> plan_rooms(const std::string& scan, const std::string& out) {
    auto plan = run_floorscan("-q plan '" + scan + "' -o '" + out + "' --no-render");
    EXPECT_EQ(plan.exit_code, 0) << plan.output;
    std::vector<RoomSize> rooms;
    if (plan.exit_code != 0) return rooms;
    const model::FloorPlan p = model::load_plan(out + "/plan.json");
    for (const auto& level : p.levels) {
        for (const auto& r : level.rooms) rooms.push_back({r.area_m2, r.width_m, r.length_m});
    }
    std::sort(rooms.begin(), rooms.end(),
              [](const RoomSize& a, const RoomSize& b) { return a.area > b.area; });
    return rooms;
}

// Same rooms within `tolerance_m` in width and length (and the area that makes at most).
void expect_same_rooms(const std::vector<RoomSize>& a, const std::vector<RoomSize>& b,
                       double tolerance_m) {
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
        EXPECT_NEAR(a[i].width, b[i].width, tolerance_m) << "room " << i;
        EXPECT_NEAR(a[i].length, b[i].length, tolerance_m) << "room " << i;
        EXPECT_NEAR(a[i].area, b[i].area, tolerance_m * (a[i].width + a[i].length)) << "room " << i;
    }
}

double room_f1(const std::string& plan_json, const std::string& gt_json) {
    auto eval = run_floorscan("eval '" + plan_json + "' '" + gt_json + "' --json");
    EXPECT_EQ(eval.exit_code, 0) << eval.output;
    const auto start = eval.output.find('{');
    if (start == std::string::npos) return 0;
    return nlohmann::json::parse(eval.output.substr(start))["overall"]["rooms"]["f1"].get<double>();
}

TEST(MeshFormats, GlbAndFbxOfASimulatedRoomPlanLikeItsPly) {
    for (const char* preset : {"room-large", "l-shape"}) {
        SCOPED_TRACE(preset);
        const std::string dir = testing::temp_dir(preset);
        std::vector<RoomSize> reference;
        for (const char* format : {"ply", "glb", "fbx"}) {
            SCOPED_TRACE(format);
            const std::string sub = dir + "/" + format;
            auto sim = run_floorscan(std::string("-q simulate --preset ") + preset +
                                     " --sensor ideal --points 400000 --format " + format +
                                     " -o '" + sub + "'");
            ASSERT_EQ(sim.exit_code, 0) << sim.output;
            const auto rooms = plan_rooms(sub + "/scan." + format, sub + "/out");
            EXPECT_DOUBLE_EQ(room_f1(sub + "/out/plan.json", sub + "/gt.json"), 1.0);
            if (reference.empty()) {
                reference = rooms;
            } else {
                expect_same_rooms(reference, rooms, 0.002);
            }
        }
    }
}

// Every triangle of `read` is the one of `written` (same order, same corners).
void expect_same_mesh(const TriangleMesh& written, const TriangleMesh& read) {
    ASSERT_EQ(read.triangles.size(), written.triangles.size());
    for (std::size_t t = 0; t < written.triangles.size(); ++t) {
        for (int k = 0; k < 3; ++k) {
            ASSERT_EQ(read.vertices[read.triangles[t][k]],
                      written.vertices[written.triangles[t][k]])
                << "triangle " << t;
        }
    }
}

// The real headset meshes written as GLB (turned y up), FBX and STL read back triangle for
// triangle; the kitchen's GLB plans to the rooms of its PLY.
TEST(MeshFormats, HeadsetMeshesReadAlikeInEveryFormat) {
    int seen = 0;
    for (const char* name : {"hololens2-apartment", "hololens2-kitchen"}) {
        const std::string ply = testing::shared_data(std::string(name) + "/world_mesh_zup.ply");
        if (!std::filesystem::exists(ply)) continue;
        ++seen;
        SCOPED_TRACE(name);
        const std::string dir = testing::temp_dir(name);
        const io::Scan scan = io::read_scan(ply);
        ASSERT_TRUE(scan.mesh.has_value());
        TriangleMesh y_up = *scan.mesh;  // (x, y, z) -> (x, z, -y): glTF is y up
        for (auto& v : y_up.vertices) v = Vec3f(v.x(), v.z(), -v.y());
        io::write_mesh(dir + "/mesh.glb", y_up, "glb", {"+y", 1.0});
        io::write_mesh(dir + "/mesh.fbx", *scan.mesh, "fbx");
        io::write_mesh(dir + "/mesh.stl", *scan.mesh, "stl");
        for (const char* file : {"mesh.glb", "mesh.fbx", "mesh.stl"}) {
            SCOPED_TRACE(file);
            const io::Scan again = io::read_scan(dir + "/" + file);
            ASSERT_TRUE(again.mesh.has_value());
            expect_same_mesh(std::string(file) == "mesh.glb" ? y_up : *scan.mesh, *again.mesh);
        }
        if (std::string(name) == "hololens2-kitchen") {
            expect_same_rooms(plan_rooms(ply, dir + "/ply"),
                              plan_rooms(dir + "/mesh.glb", dir + "/glb"), 0.002);
        }
    }
    if (seen == 0) GTEST_SKIP() << "../shared/data is absent: skipping real-data test";
}

}  // namespace
}  // namespace floorscan
