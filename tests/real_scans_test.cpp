// Every real scan of ../shared/data that `floorscan plan` reads, with the checks a person makes by
// looking at it: the floor down (and not mirrored), the units, the storeys, how many rooms each
// storey has, no room over another, and how much of the floor the scan saw lies in a room.
//
// The seen floor is defined from the scan alone: along the file's up (from the data's SOURCE.md),
// a storey's floor is the densest 2 cm layer within 0.3 m of the height a person reads off the
// scan; its seen floor is every 10 cm cell (across the up) holding at least 3 points within 4 cm
// of that layer (mesh surfaces sampled every 2 cm), with at least 4 of its 8 neighbours such cells
// too (scattered stray points are no floor). Coverage is the share of those cells whose
// centre, taken into the plan by plan.json's frame, lies in a room of the plan level at that
// height.
//
// Checks the pipeline fails today are listed in bench/accuracy/known_failures.txt ("real:NAME
// CHECK"): they are reported, not failed, and a listed check that passes is reported so that its
// line can go.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "floorscan/eval/floor_cover.h"
#include "floorscan/io/mesh_sampling.h"
#include "floorscan/io/reader.h"
#include "floorscan/model/floor_plan.h"
#include "support/test_support.h"

namespace floorscan {
namespace {

constexpr double kPi = 3.14159265358979323846;

template <typename... T>
std::string str(const T&... parts) {
    std::ostringstream out;
    (out << ... << parts);
    return out.str();
}

struct RoomRange {
    int min, max;
};

struct RealScan {
    const char* name;  // "real:NAME" in known_failures.txt
    const char* path;  // under ../shared/data
    Eigen::Vector3d up;
    double scale_to_m;
    bool left_handed;
    std::vector<double> floors_m;  // along `up`, as read off the scan (SOURCE.md, side views)
    RoomRange storeys;
    std::vector<RoomRange> rooms;      // per storey
    std::vector<double> coverage_min;  // per storey
};

// What a person sees (SOURCE.md of each folder and its pictures). Where the pipeline is right
// today the limits are the measured figures less the stated margin; where it is wrong they are
// what a person expects, and the check is in known_failures.txt.
// clang-format off
const std::vector<RealScan> kRealScans = {
    // One furnished room, one storey, seen from one position. Coverage measured 1.00 and 0.93
    // (some floor seen across the long wall near the scanner is outside the room); limits 0.05
    // below.
    {"pcl-room-scan1", "pcl-room-scans/room_scan1.pcd", {0, 0, 1}, 1.0, false, {-1.27},
     {1, 1}, {{1, 1}}, {0.95}},
    {"pcl-room-scan2", "pcl-room-scans/room_scan2.pcd", {0, 0, 1}, 1.0, false, {-1.27},
     {1, 1}, {{1, 1}}, {0.88}},
    // A corridor with side openings onto a hall, which the plan leaves out (the hall's floor seen
    // through the openings is outside the corridor). Coverage measured 0.83, 0.91 and 0.99;
    // limits 0.05 below.
    {"3dtk-scan000", "3dtk-corridor-scans/scan000.3d", {0, 1, 0}, 0.01, true, {-0.45},
     {1, 1}, {{1, 2}}, {0.78}},
    {"3dtk-scan001", "3dtk-corridor-scans/scan001.3d", {0, 1, 0}, 0.01, true, {-0.45},
     {1, 1}, {{1, 2}}, {0.86}},
    {"3dtk-scan002", "3dtk-corridor-scans/scan002.3d", {0, 1, 0}, 0.01, true, {-0.45},
     {1, 1}, {{1, 2}}, {0.94}},
    // Two storeys; the lower one has about five rooms, the ~6 x 6 m room among them, and every
    // seen floor region lies in a room. Upper storey coverage measured 0.81; limit 0.75.
    {"hololens2-apartment", "hololens2-apartment/world_mesh_zup.ply", {0, 0, 1}, 1.0, false,
     {0.0, 2.76}, {2, 2}, {{3, 7}, {1, 4}}, {0.9, 0.75}},
    // One storey: a kitchen with an island, an adjacent area and a long partly scanned space,
    // each a room, the seen floor in them.
    {"hololens2-kitchen", "hololens2-kitchen/world_mesh_zup.ply", {0, 0, 1}, 1.0, false,
     {0.0}, {1, 1}, {{2, 5}}, {0.9}},
    // Two storeys joined by stairs, a lobby, angled walls; rooms over 80 % of the seen floor.
    {"kaarta-indoor-zup", "kaarta-two-storey-laz/indoor_zup.ply", {0, 0, 1}, 1.0, false,
     {-1.3, 4.4}, {2, 2}, {{1, 12}, {1, 12}}, {0.8, 0.8}},
    {"kaarta-indoor-laz", "kaarta-two-storey-laz/indoor.laz", {0, 1, 0}, 1.0, false,
     {-1.3, 4.4}, {2, 2}, {{1, 12}, {1, 12}}, {0.8, 0.8}},
    // Sparse semi-dense SLAM points of one or more rooms (floor at -1.55 m): at least a room.
    {"aria-semidense", "aria-mps-semidense/global_points.csv.gz", {0, 0, 1}, 1.0, false,
     {-1.55}, {1, 1}, {{1, 6}}, {0.5}},
};
// clang-format on

std::set<std::pair<std::string, std::string>> known_failures() {
    std::set<std::pair<std::string, std::string>> out;
    std::ifstream in(testing::source_dir() + "/bench/accuracy/known_failures.txt");
    std::string line;
    while (std::getline(in, line)) {
        line = line.substr(0, line.find('#'));
        std::istringstream words(line);
        std::string scene, check;
        if (words >> scene >> check) out.emplace(scene, check);
    }
    return out;
}

// The scan's points in its file's units (a mesh sampled every 2 cm of its surface).
std::vector<Eigen::Vector3d> scan_points(const std::string& path, double scale_to_m) {
    io::Scan scan = io::read_scan(path);
    PointCloud cloud = scan.cloud;
    if (scan.mesh) {
        io::MeshSamplingOptions o;
        o.spacing = 0.02 / scale_to_m;
        cloud = io::sample_mesh(*scan.mesh, o);
    }
    std::vector<Eigen::Vector3d> points;
    points.reserve(cloud.size());
    for (const auto& p : cloud.positions) points.push_back(cloud.origin + p.cast<double>());
    return points;
}

struct SeenFloor {
    double height_m = 0;                        // along the up
    std::vector<Eigen::Vector3d> cell_centres;  // in file units
};

SeenFloor seen_floor(const std::vector<Eigen::Vector3d>& points, const RealScan& s, double near) {
    const Eigen::Vector3d up = s.up.normalized();
    const Eigen::Vector3d a = up.unitOrthogonal(), b = up.cross(a);
    std::map<long, int> layers;
    for (const auto& p : points) {
        double h = s.scale_to_m * p.dot(up);
        if (std::abs(h - near) < 0.3) ++layers[std::lround(std::floor(h / 0.02))];
    }
    SeenFloor f;
    int best = 0;
    for (const auto& [k, n] : layers) {
        if (n > best) best = n, f.height_m = (k + 0.5) * 0.02;
    }
    std::map<std::pair<long, long>, int> cells;
    for (const auto& p : points) {
        Eigen::Vector3d m = s.scale_to_m * p;
        if (std::abs(m.dot(up) - f.height_m) > 0.04) continue;
        ++cells[{std::lround(std::floor(m.dot(a) / 0.1)), std::lround(std::floor(m.dot(b) / 0.1))}];
    }
    auto solid = [&](const std::pair<long, long>& key) {
        auto it = cells.find(key);
        return it != cells.end() && it->second >= 3;
    };
    for (const auto& [key, n] : cells) {
        if (n < 3) continue;
        int around = 0;
        for (long dx = -1; dx <= 1; ++dx) {
            for (long dy = -1; dy <= 1; ++dy)
                around += (dx || dy) && solid({key.first + dx, key.second + dy});
        }
        if (around < 4) continue;  // scattered strays are no floor
        Eigen::Vector3d c =
            (key.first + 0.5) * 0.1 * a + (key.second + 0.5) * 0.1 * b + f.height_m * up;
        f.cell_centres.push_back(c / s.scale_to_m);
    }
    return f;
}

// The plan level whose floor is within 0.6 m of `z`, or -1.
int level_at(const model::FloorPlan& plan, double z) {
    int best = -1;
    for (std::size_t i = 0; i < plan.levels.size(); ++i) {
        double d = std::abs(plan.levels[i].floor_z - z);
        if (d < 0.6 && (best < 0 || d < std::abs(plan.levels[best].floor_z - z)))
            best = static_cast<int>(i);
    }
    return best;
}

void PrintTo(const RealScan& s, std::ostream* out) { *out << s.name; }

class RealScans : public ::testing::TestWithParam<RealScan> {
protected:
    // Records one check: a failure unless listed as known; a listed pass is reported.
    void check(const std::string& what, bool ok, const std::string& measured) {
        const RealScan& s = GetParam();
        bool listed = known_.count({std::string("real:") + s.name, what}) > 0;
        std::printf("real:%s %-12s %-4s %s\n", s.name, what.c_str(), ok ? "ok" : "FAIL",
                    measured.c_str());
        if (ok && listed) {
            std::printf("  UNEXPECTED PASS: remove \"real:%s %s\" from known_failures.txt\n",
                        s.name, what.c_str());
        } else if (!ok && listed) {
            std::printf("  known failure\n");
        } else {
            EXPECT_TRUE(ok) << s.name << " " << what << ": " << measured;
        }
    }
    std::set<std::pair<std::string, std::string>> known_ = known_failures();
};

TEST_P(RealScans, LookRightToAPerson) {
    const RealScan& s = GetParam();
    FLOORSCAN_REQUIRE_SHARED(s.path);
    std::string dir = testing::temp_dir(s.name);
    auto run = testing::run_floorscan("-q plan '" + testing::shared_data(s.path) + "' -o '" + dir +
                                      "/plan' --no-render");
    if (run.exit_code != 0 && run.output.find("not supported") != std::string::npos)
        GTEST_SKIP() << s.path << ": the plan cannot read it: " << run.output;
    model::FloorPlan plan;
    if (run.exit_code == 0) plan = model::load_plan(dir + "/plan/plan.json");
    check("plan", run.exit_code == 0, run.exit_code == 0 ? "planned" : run.output);
    if (run.exit_code != 0) return;  // nothing else to look at
    // The floor down: the plan's up, seen in the file, is the file's up; no mirror image.
    Eigen::Vector3d plan_up_in_file = plan.frame.rotation.transpose() * Eigen::Vector3d::UnitZ();
    double angle = std::acos(std::clamp(plan_up_in_file.dot(s.up.normalized()), -1.0, 1.0));
    double det = plan.frame.rotation.determinant();
    bool mirror_ok = s.left_handed ? det < 0 : det > 0;
    check("up", run.exit_code == 0 && angle < 5 * kPi / 180 && mirror_ok,
          str("plan up ", angle * 180 / kPi, " deg from the file's, det ", det));
    check("units", std::abs(plan.frame.scale_to_m / s.scale_to_m - 1) < 0.01,
          str("scale_to_m ", plan.frame.scale_to_m));
    int storeys = 0;
    for (const auto& level : plan.levels) storeys += !level.rooms.empty();
    check("storeys", storeys >= s.storeys.min && storeys <= s.storeys.max,
          str(storeys, " storeys with rooms"));
    double overlap = 0;
    for (const auto& level : plan.levels) {
        std::vector<eval::Polygon> rooms;
        for (const auto& r : level.rooms) rooms.push_back(r.polygon);
        overlap += eval::floor_areas({}, {}, rooms).overlap_m2;
    }
    check("overlap", overlap <= 0.01, str(overlap, " m2 in two or more rooms"));
    const auto points = scan_points(testing::shared_data(s.path), s.scale_to_m);
    for (std::size_t k = 0; k < s.floors_m.size(); ++k) {
        SeenFloor floor = seen_floor(points, s, s.floors_m[k]);
        std::size_t covered = 0;
        int level = -1;
        std::ostringstream outside;  // FLOORSCAN_REAL_SCANS_DEBUG: the seen floor, 1 in a room
        for (const auto& c : floor.cell_centres) {
            Eigen::Vector3d p = plan.frame.plan_from_input(c);
            int l = level_at(plan, p.z());
            bool in_room = false;
            if (l >= 0) {
                level = l;
                for (const auto& room : plan.levels[l].rooms)
                    in_room |= model::point_in_polygon(p.head<2>(), room.polygon);
            }
            covered += in_room;
            outside << p.x() << " " << p.y() << " " << p.z() << " " << in_room << "\n";
        }
        if (std::getenv("FLOORSCAN_REAL_SCANS_DEBUG")) {
            testing::write_text(dir + "/seen_floor_storey" + std::to_string(k + 1) + ".xyz",
                                outside.str());
            std::printf("  kept %s\n", dir.c_str());
        }
        int rooms = level >= 0 ? static_cast<int>(plan.levels[level].rooms.size()) : 0;
        std::string tag = "storey" + std::to_string(k + 1);
        check("rooms_" + tag, rooms >= s.rooms[k].min && rooms <= s.rooms[k].max,
              str(rooms, " rooms on the plan level at the floor ", floor.height_m, " m"));
        double share = floor.cell_centres.empty()
                           ? 0.0
                           : static_cast<double>(covered) / floor.cell_centres.size();
        check("coverage_" + tag, share >= s.coverage_min[k],
              str(share, " of ", floor.cell_centres.size() * 0.01, " m2 seen floor"));
    }
    if (!std::getenv("FLOORSCAN_REAL_SCANS_DEBUG")) std::filesystem::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(SharedData, RealScans, ::testing::ValuesIn(kRealScans),
                         [](const ::testing::TestParamInfo<RealScan>& info) {
                             std::string n = info.param.name;
                             for (auto& c : n)
                                 c = std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
                             return n;
                         });

}  // namespace
}  // namespace floorscan
