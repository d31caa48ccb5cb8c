#include "floorscan/sim/simulate.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include "floorscan/core/atomic_file.h"
#include "floorscan/core/error.h"
#include "floorscan/core/log.h"
#include "floorscan/core/timing.h"
#include "floorscan/io/mesh_writers.h"
#include "floorscan/io/text_writers.h"
#include "floorscan/io/writers.h"
#include "floorscan/sim/scene.h"

namespace floorscan::sim {

namespace {
constexpr double kPi = 3.14159265358979323846;

double unit_scale(const std::string& units) {
    if (units == "mm") return 0.001;
    if (units == "cm") return 0.01;
    return 1.0;
}

Eigen::Matrix3d up_matrix(const std::string& up) {
    Eigen::Matrix3d u = Eigen::Matrix3d::Identity();
    if (up == "+y") u << 1, 0, 0, 0, 0, 1, 0, -1, 0;  // (x, y, z) -> (x, z, -y)
    return u;
}

Eigen::Matrix3d rotation_z(double deg) {
    return Eigen::AngleAxisd(deg * kPi / 180.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

void add_floor_polygon(const std::vector<Vec2>& polygon, double z, std::vector<Triangle>& out) {
    for (const auto& t : triangulate_polygon(polygon)) {
        Triangle tri;
        tri.a = Vec3(polygon[t[0]].x(), polygon[t[0]].y(), z);
        tri.b = Vec3(polygon[t[1]].x(), polygon[t[1]].y(), z);
        tri.c = Vec3(polygon[t[2]].x(), polygon[t[2]].y(), z);
        tri.kind = SurfaceKind::kFloor;
        out.push_back(tri);
    }
}

// The mesh outputs: the triangles some ray hit, but the floor only where a sensor walking the
// rooms sees it, as a phone or headset mesh has it: each seen room's interior polygon and the
// doorways between rooms. The scene's floor is one slab under the whole level, walls included,
// and whole triangles of it would put floor under and beyond every wall.
std::vector<Triangle> visible_triangles(const Scene& scene, const CaptureResult& capture) {
    std::vector<Triangle> out;
    std::vector<bool> room_seen(scene.rooms.size(), false);
    auto on_floor = [&](const Vec3& p) {
        return std::any_of(scene.level_floor_z.begin(), scene.level_floor_z.end(),
                           [&](double z) { return std::abs(p.z() - z) < 1e-9; });
    };
    for (std::size_t t = 0; t < scene.triangles.size(); ++t) {
        if (!capture.seen[t]) continue;
        const Triangle& tri = scene.triangles[t];
        if (tri.kind == SurfaceKind::kCeiling && tri.object < room_seen.size())
            room_seen[tri.object] = true;
        const bool slab_top =
            tri.kind == SurfaceKind::kSlab && on_floor(tri.a) && on_floor(tri.b) && on_floor(tri.c);
        if (tri.kind != SurfaceKind::kFloor && !slab_top) out.push_back(tri);
    }
    for (std::size_t r = 0; r < scene.rooms.size(); ++r) {
        const SceneRoom& room = scene.rooms[r];
        if (room_seen[r]) add_floor_polygon(room.polygon, scene.level_floor_z[room.level], out);
    }
    for (const SceneDoor& d : scene.doors) {
        const Vec2 along(-d.normal.y(), d.normal.x());
        const Vec2 w = along * (d.width / 2), t = d.normal * (d.thickness / 2);
        add_floor_polygon({d.center - w - t, d.center + w - t, d.center + w + t, d.center - w + t},
                          scene.level_floor_z[d.level], out);
    }
    return out;
}
}  // namespace

std::vector<std::string> output_formats() {
    std::vector<std::string> formats = {"ply", "ply-ascii", "pcd", "pcd-ascii", "pcd-compressed",
                                        "xyz", "csv",       "las", "obj-mesh"};
    for (const auto& f : io::mesh_file_formats()) formats.push_back(f);
    return formats;
}

bool is_mesh_format(const std::string& format) {
    const auto meshes = io::mesh_file_formats();
    return format == "obj-mesh" || std::find(meshes.begin(), meshes.end(), format) != meshes.end();
}

std::string effective_up(const OutputOptions& output) {
    const std::string& f = output.format;
    return f == "glb" || f == "gltf" || f == "dae" ? "+y" : output.up;
}

std::string format_extension(const std::string& format) {
    if (format.rfind("ply", 0) == 0) return "ply";
    if (format.rfind("pcd", 0) == 0) return "pcd";
    if (format == "obj-mesh") return "obj";
    if (format == "ply-mesh") return "ply";
    return format;
}

void OutputOptions::validate() const {
    auto formats = output_formats();
    if (std::find(formats.begin(), formats.end(), format) == formats.end()) {
        std::string known;
        for (const auto& f : formats) known += (known.empty() ? "" : ", ") + f;
        throw UsageError("sim", "", "--format",
                         "unknown format \"" + format + "\" (known: " + known + ")");
    }
    if (units != "m" && units != "cm" && units != "mm")
        throw UsageError("sim", "", "--units", "expected m, cm or mm");
    if (up != "+z" && up != "+y") throw UsageError("sim", "", "--up", "expected +z or +y");
    if (!std::isfinite(rotate_deg))
        throw UsageError("sim", "", "--rotate", "expected a finite angle");
    if (!offset.allFinite() || offset.cwiseAbs().maxCoeff() > 1e7) {
        throw UsageError("sim", "", "--offset", "expected finite offsets within 1e7 m");
    }
    if ((format == "glb" || format == "gltf") && units != "m")
        throw UsageError("sim", "", "--units", "glTF is in metres by its specification");
}

void SimulateOptions::validate() const {
    capture.validate();
    output.validate();
}

model::Frame file_to_world(const OutputOptions& output) {
    // file = U (Rz w + o) / s  =>  w = Rz^T U^T (s file) - Rz^T o.
    Eigen::Matrix3d rz = rotation_z(output.rotate_deg);
    model::Frame frame;
    frame.scale_to_m = unit_scale(output.units);
    frame.rotation = rz.transpose() * up_matrix(effective_up(output)).transpose();
    frame.translation =
        -rz.transpose() * output.offset + Eigen::Vector3d::Zero();  // no -0 in gt.json
    return frame;
}

SimulateResult simulate_to_folder(const Layout& layout, const SimulateOptions& options,
                                  const std::string& dir, nlohmann::json input) {
    options.validate();
    Stopwatch clock;
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec || !std::filesystem::is_directory(dir))
        throw OutputError("sim", dir, "", "cannot create the output folder");

    Scene scene = build_scene(layout);
    log::verbose(log::str("simulate: scene of ", scene.triangles.size(), " triangles, ",
                          scene.rooms.size(), " rooms"));
    CaptureResult capture = capture_scene(scene, options.capture);
    log::verbose(log::str("simulate: ", capture.stops.size(), " sensor stops in ", capture.segments,
                          " segments, ", capture.rays, " rays, ", clock.seconds(), " s"));

    // glTF and COLLADA are written y up, their convention, whatever --up says.
    OutputOptions out = options.output;
    if (effective_up(out) != out.up) {
        log::info(log::str("simulate: ", out.format, " is written y up (its convention)"));
        out.up = effective_up(out);
    }
    double scale = unit_scale(out.units);
    Eigen::Matrix3d rz = rotation_z(out.rotate_deg);
    Eigen::Matrix3d u = up_matrix(out.up);
    // Large offsets go into the cloud's double-precision origin so float positions stay exact.
    Eigen::Vector3d file_origin = Eigen::Vector3d::Zero();
    if (out.offset.cwiseAbs().maxCoeff() > 1e4)
        file_origin = (u * out.offset / scale).array().round().matrix();
    auto to_file = [&](const Eigen::Vector3d& w) -> Eigen::Vector3d {
        return u * (rz * w + out.offset) / scale - file_origin;
    };

    SimulateResult result;
    result.cloud_path =
        (std::filesystem::path(dir) / ("scan." + format_extension(out.format))).string();
    if (is_mesh_format(out.format)) {
        TriangleMesh mesh;
        std::map<std::tuple<double, double, double>, std::uint32_t> index;
        auto vertex = [&](const Vec3& w) {
            auto key = std::make_tuple(w.x(), w.y(), w.z());
            auto it = index.find(key);
            if (it != index.end()) return it->second;
            auto id = static_cast<std::uint32_t>(mesh.vertices.size());
            mesh.vertices.push_back((to_file(w) + file_origin).cast<float>());
            index.emplace(key, id);
            return id;
        };
        for (const Triangle& tri : visible_triangles(scene, capture)) {
            mesh.triangles.push_back({vertex(tri.a), vertex(tri.b), vertex(tri.c)});
        }
        if (out.format == "obj-mesh") {
            io::write_obj(result.cloud_path, mesh);
        } else {
            io::write_mesh(result.cloud_path, mesh, out.format, {out.up, scale});
        }
        result.triangles = mesh.triangles.size();
        result.points = mesh.vertices.size();
    } else {
        PointCloud& cloud = capture.cloud;
        for (auto& p : cloud.positions) p = to_file(p.cast<double>()).cast<float>();
        cloud.origin = file_origin;
        const std::string& f = out.format;
        if (f == "ply")
            io::write_ply(result.cloud_path, cloud, io::PlyEncoding::kBinaryLittleEndian);
        if (f == "ply-ascii") io::write_ply(result.cloud_path, cloud, io::PlyEncoding::kAscii);
        if (f == "pcd") io::write_pcd(result.cloud_path, cloud, io::PcdEncoding::kBinary);
        if (f == "pcd-ascii") io::write_pcd(result.cloud_path, cloud, io::PcdEncoding::kAscii);
        if (f == "pcd-compressed")
            io::write_pcd(result.cloud_path, cloud, io::PcdEncoding::kBinaryCompressed);
        if (f == "xyz") io::write_xyz(result.cloud_path, cloud, ' ', false);
        if (f == "csv") io::write_xyz(result.cloud_path, cloud, ',', true);
        if (f == "las") io::write_las(result.cloud_path, cloud);
        result.points = cloud.size();
    }

    model::FloorPlan gt = ground_truth(layout, scene);
    gt.frame = file_to_world(out);
    input["generator"] = "floorscan simulate";
    input["layout"] = layout.name;
    input["file"] = std::filesystem::path(result.cloud_path).filename().string();
    input["format"] = out.format;
    input["units"] = out.units;
    input["up"] = out.up;
    input["rotate_deg"] = out.rotate_deg;
    input["offset"] = {out.offset.x(), out.offset.y(), out.offset.z()};
    input["sensor"] = options.capture.sensor;
    input["seed"] = options.capture.seed;
    input["drift"] = options.capture.drift;
    input["outliers"] = options.capture.outliers;
    input["window_returns"] = options.capture.window_returns;
    input["density_variation"] = options.capture.density_variation;
    gt.input = input;
    gt.points_in = result.points;
    gt.points_used = result.points;
    nlohmann::json stops = nlohmann::json::array();
    for (const auto& s : capture.stops)
        stops.push_back({s.position.x(), s.position.y(), s.position.z()});
    gt.extra["sensor_stops"] = stops;
    gt.extra["walk_segments"] = capture.segments;
    result.seconds = clock.seconds();
    gt.seconds = {{"simulate", result.seconds}};
    model::save_plan(gt, (std::filesystem::path(dir) / "gt.json").string());
    write_file_atomic((std::filesystem::path(dir) / "layout.json").string(),
                      to_json(layout).dump(2) + "\n");

    result.rooms = scene.rooms.size();
    result.levels = layout.levels.size();
    result.stops = capture.stops.size();
    result.rays = capture.rays;
    result.seconds = clock.seconds();
    return result;
}

}  // namespace floorscan::sim
