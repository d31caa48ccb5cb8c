#include "floorscan/sim/simulate.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>

#include "floorscan/core/atomic_file.h"
#include "floorscan/core/error.h"
#include "floorscan/core/geometry.h"
#include "floorscan/core/log.h"
#include "floorscan/core/timing.h"
#include "floorscan/io/e57_writer.h"
#include "floorscan/io/mesh_writers.h"
#include "floorscan/io/text_writers.h"
#include "floorscan/io/writers.h"
#include "floorscan/sim/coarse.h"
#include "floorscan/sim/scene.h"

namespace floorscan::sim {

namespace {
constexpr double kPi = 3.14159265358979323846;

double unit_scale(const std::string& units) {
    if (units == "mm") return 0.001;
    if (units == "cm") return 0.01;
    return 1.0;
}

Eigen::Matrix3d rotation_z(double deg) {
    return Eigen::AngleAxisd(deg * kPi / 180.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

// The file's up as a unit vector: an axis name or "X,Y,Z". False when it is neither.
bool parse_up(const std::string& up, Eigen::Vector3d* v) {
    static const std::pair<const char*, Eigen::Vector3d> axes[] = {
        {"+x", Eigen::Vector3d::UnitX()}, {"-x", -Eigen::Vector3d::UnitX()},
        {"+y", Eigen::Vector3d::UnitY()}, {"-y", -Eigen::Vector3d::UnitY()},
        {"+z", Eigen::Vector3d::UnitZ()}, {"-z", -Eigen::Vector3d::UnitZ()}};
    for (const auto& [name, axis] : axes) {
        if (up == name) {
            *v = axis;
            return true;
        }
    }
    double x = 0, y = 0, z = 0;
    char extra = 0;
    if (std::sscanf(up.c_str(), "%lf,%lf,%lf%c", &x, &y, &z, &extra) != 3) return false;
    *v = Eigen::Vector3d(x, y, z);
    if (!v->allFinite() || v->norm() < 1e-9) return false;
    v->normalize();
    return true;
}

bool is_axis_name(const std::string& up) { return up.size() == 2; }
}  // namespace

std::vector<std::string> output_formats() {
    std::vector<std::string> formats = {
        "ply", "ply-ascii",  "pcd",    "pcd-ascii",   "pcd-compressed",  "xyz",     "csv", "las",
        "e57", "e57-scaled", "voxels", "coarse-mesh", "coarse-mesh-obj", "obj-mesh"};
    for (const auto& f : io::mesh_file_formats()) formats.push_back(f);
    return formats;
}

bool is_mesh_format(const std::string& format) {
    const auto meshes = io::mesh_file_formats();
    return format == "obj-mesh" || format == "coarse-mesh" || format == "coarse-mesh-obj" ||
           std::find(meshes.begin(), meshes.end(), format) != meshes.end();
}

std::string effective_up(const OutputOptions& output) {
    const std::string& f = output.format;
    return f == "glb" || f == "gltf" || f == "dae" ? "+y" : output.up;
}

std::string format_extension(const std::string& format) {
    if (format.rfind("ply", 0) == 0 || format == "voxels" || format == "coarse-mesh") return "ply";
    if (format.rfind("pcd", 0) == 0) return "pcd";
    if (format == "obj-mesh" || format == "coarse-mesh-obj") return "obj";
    if (format.rfind("e57", 0) == 0) return "e57";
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
    if (format.rfind("e57", 0) == 0 && units != "m")
        throw UsageError("sim", "", "--units", "E57 stores metres (ASTM E2807): use --units m");
    Eigen::Vector3d v;
    if (!parse_up(up, &v))
        throw UsageError("sim", "", "--up",
                         "expected +z, -z, +x, -x, +y, -y or a non-zero vector X,Y,Z");
    if (up_spin_deg && !std::isfinite(*up_spin_deg))
        throw UsageError("sim", "", "--up-spin", "expected a finite angle");
    if (!std::isfinite(rotate_deg))
        throw UsageError("sim", "", "--rotate", "expected a finite angle");
    if (!offset.allFinite() || offset.cwiseAbs().maxCoeff() > 1e7) {
        throw UsageError("sim", "", "--offset", "expected finite offsets within 1e7 m");
    }
    if (!(voxel_m >= 0.01 && voxel_m <= 1.0))
        throw UsageError("sim", "", "--voxel-size", "expected 0.01 to 1 m");
    if ((format == "glb" || format == "gltf") && units != "m")
        throw UsageError("sim", "", "--units", "glTF is in metres by its specification");
    // FBX records its up axis in GlobalSettings as +y or +z only.
    if (format == "fbx" && up != "+y" && up != "+z")
        throw UsageError("sim", "", "--up", "FBX is written +y or +z up");
}

void SimulateOptions::validate() const {
    capture.validate();
    output.validate();
}

double default_up_spin_deg(std::uint64_t seed) {
    std::uint64_t x = seed * 0x9e3779b97f4a7c15ULL + 0x632be59bd9b4e019ULL;
    x = (x ^ (x >> 31)) * 0xbf58476d1ce4e5b9ULL;
    return static_cast<double>(x >> 11) / static_cast<double>(1ULL << 53) * 360.0;
}

Eigen::Matrix3d up_matrix(const OutputOptions& output) {
    const std::string name = effective_up(output);
    Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
    parse_up(name, &up);
    Eigen::Matrix3d u = Eigen::Matrix3d::Identity();
    if (name == "+y") {
        u << 1, 0, 0, 0, 0, 1, 0, -1, 0;  // (x, y, z) -> (x, z, -y)
    } else if (name == "-y") {
        u << 1, 0, 0, 0, 0, -1, 0, 1, 0;  // (x, y, z) -> (x, -z, y)
    } else if (name == "+x") {
        u << 0, 0, 1, 1, 0, 0, 0, 1, 0;  // (x, y, z) -> (z, x, y)
    } else if (name == "-x") {
        u << 0, 0, -1, 0, 1, 0, 1, 0, 0;  // (x, y, z) -> (-z, y, x)
    } else if (name == "-z") {
        u << 1, 0, 0, 0, -1, 0, 0, 0, -1;  // half a turn about x
    } else if (!is_axis_name(name)) {
        u = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), up).toRotationMatrix();
    }
    double spin = output.up_spin_deg.value_or(0.0);
    return u * rotation_z(spin);
}

model::Frame file_to_world(const OutputOptions& output) {
    // file = U (Rz w + o) / s  =>  w = Rz^T U^T (s file) - Rz^T o.
    Eigen::Matrix3d rz = rotation_z(output.rotate_deg);
    model::Frame frame;
    frame.scale_to_m = unit_scale(output.units);
    frame.rotation = rz.transpose() * up_matrix(output).transpose();
    frame.translation =
        -rz.transpose() * output.offset + Eigen::Vector3d::Zero();  // no -0 in gt.json
    return frame;
}

namespace {

// Maps world points into the file frame; large offsets go into the cloud's double-precision
// origin so that float positions stay exact.
struct FileTransform {
    explicit FileTransform(const OutputOptions& out)
        : scale(unit_scale(out.units)),
          rz(rotation_z(out.rotate_deg)),
          u(up_matrix(out)),
          offset(out.offset) {
        if (out.offset.cwiseAbs().maxCoeff() > 1e4)
            origin = (u * out.offset / scale).array().round().matrix();
    }
    // Metres, axes of the file, before the origin is taken off.
    Eigen::Vector3d metric(const Eigen::Vector3d& w) const { return u * (rz * w + offset); }
    Eigen::Vector3d file(const Eigen::Vector3d& w) const { return metric(w) / scale - origin; }
    double scale;
    Eigen::Matrix3d rz, u;
    Eigen::Vector3d offset;
    Eigen::Vector3d origin = Eigen::Vector3d::Zero();
};

void add_floor_polygon(const std::vector<Vec2>& polygon, double z, std::vector<Triangle>& out) {
    for (const auto& t : geometry::triangulate_polygon(polygon)) {
        Triangle tri;
        tri.a = Vec3(polygon[t[0]].x(), polygon[t[0]].y(), z);
        tri.b = Vec3(polygon[t[1]].x(), polygon[t[1]].y(), z);
        tri.c = Vec3(polygon[t[2]].x(), polygon[t[2]].y(), z);
        tri.kind = SurfaceKind::kFloor;
        out.push_back(tri);
    }
}

// The triangles some ray hit, but the floor only where a sensor walking the rooms sees it, as a
// phone or headset mesh has it: each seen room's interior polygon and the doorways between
// rooms. The scene's floor is one slab under the whole level, walls included, and whole
// triangles of it would put floor under and beyond every wall.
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

// The visible surfaces (visible_triangles) as one mesh in the file's frame.
TriangleMesh seen_triangles(const Scene& scene, const CaptureResult& capture,
                            const FileTransform& tf) {
    TriangleMesh mesh;
    std::map<std::tuple<double, double, double>, std::uint32_t> index;
    auto vertex = [&](const Vec3& w) {
        auto key = std::make_tuple(w.x(), w.y(), w.z());
        auto it = index.find(key);
        if (it != index.end()) return it->second;
        auto id = static_cast<std::uint32_t>(mesh.vertices.size());
        mesh.vertices.push_back((tf.file(w) + tf.origin).cast<float>());
        index.emplace(key, id);
        return id;
    };
    for (const Triangle& tri : visible_triangles(scene, capture))
        mesh.triangles.push_back({vertex(tri.a), vertex(tri.b), vertex(tri.c)});
    return mesh;
}

// The capture fused into a surface in the file's axes (metres), then scaled to its units.
TriangleMesh coarse_mesh(CaptureResult& capture, const FileTransform& tf, double voxel_m) {
    PointCloud metric;
    metric.positions.reserve(capture.cloud.size());
    for (const auto& p : capture.cloud.positions)
        metric.positions.push_back(tf.metric(p.cast<double>()).cast<float>());
    std::vector<Vec3> origins;
    for (const auto& o : capture.origins) origins.push_back(tf.metric(o));
    FusionOptions fusion;
    fusion.voxel_m = voxel_m;
    fusion.front_m = 3 * voxel_m;
    fusion.behind_m = voxel_m;
    TriangleMesh mesh = fused_mesh(metric, capture.point_origin, origins, fusion);
    for (auto& v : mesh.vertices) v /= static_cast<float>(tf.scale);
    return mesh;
}

void write_points(const std::string& path, const std::string& f, const PointCloud& cloud) {
    if (f == "ply" || f == "voxels")
        io::write_ply(path, cloud, io::PlyEncoding::kBinaryLittleEndian);
    if (f == "ply-ascii") io::write_ply(path, cloud, io::PlyEncoding::kAscii);
    if (f == "pcd") io::write_pcd(path, cloud, io::PcdEncoding::kBinary);
    if (f == "pcd-ascii") io::write_pcd(path, cloud, io::PcdEncoding::kAscii);
    if (f == "pcd-compressed") io::write_pcd(path, cloud, io::PcdEncoding::kBinaryCompressed);
    if (f == "xyz") io::write_xyz(path, cloud, ' ', false);
    if (f == "csv") io::write_xyz(path, cloud, ',', true);
    if (f == "las") io::write_las(path, cloud);
    if (f == "e57") io::write_e57(path, cloud);
    if (f == "e57-scaled") {
        io::E57WriteOptions e57;
        e57.coordinates = io::E57Coordinates::kScaledInteger;
        io::write_e57(path, cloud, e57);
    }
}

// Writes the scan in the requested format; fills the point (or vertex) and triangle counts.
void write_scan(const Scene& scene, CaptureResult& capture, const OutputOptions& out,
                SimulateResult& result) {
    FileTransform tf(out);
    const std::string& f = out.format;
    if (is_mesh_format(f)) {
        TriangleMesh mesh = f.rfind("coarse-mesh", 0) == 0 ? coarse_mesh(capture, tf, out.voxel_m)
                                                           : seen_triangles(scene, capture, tf);
        if (f == "coarse-mesh") {
            io::write_ply_mesh(result.cloud_path, mesh);
        } else if (f == "obj-mesh" || f == "coarse-mesh-obj") {
            io::write_obj(result.cloud_path, mesh);
        } else {
            // The up axis is recorded where the format has a place for it (FBX, COLLADA); the
            // others (STL, 3DS, PLY) record none.
            const std::string up = out.up == "+y" ? "+y" : "+z";
            io::write_mesh(result.cloud_path, mesh, f, {up, tf.scale});
        }
        result.triangles = mesh.triangles.size();
        result.points = mesh.vertices.size();
        return;
    }
    PointCloud& cloud = capture.cloud;
    for (auto& p : cloud.positions) p = tf.file(p.cast<double>()).cast<float>();
    cloud.origin = tf.origin;
    if (f == "voxels") {
        // Voxels of the file's axes in metres: the grid is made before the units are applied.
        PointCloud centres = occupancy_voxels(cloud, out.voxel_m / tf.scale);
        write_points(result.cloud_path, f, centres);
        result.points = centres.size();
        return;
    }
    write_points(result.cloud_path, f, cloud);
    result.points = cloud.size();
}

nlohmann::json gt_input(nlohmann::json input, const Layout& layout, const SimulateOptions& o,
                        const SimulateResult& result) {
    const OutputOptions& out = o.output;
    input["generator"] = "floorscan simulate";
    input["layout"] = layout.name;
    input["file"] = std::filesystem::path(result.cloud_path).filename().string();
    input["format"] = out.format;
    input["units"] = out.units;
    input["up"] = out.up;
    if (out.up_spin_deg) input["up_spin_deg"] = *out.up_spin_deg;
    if (out.format == "voxels" || out.format.rfind("coarse-mesh", 0) == 0)
        input["voxel_m"] = out.voxel_m;
    input["rotate_deg"] = out.rotate_deg;
    input["offset"] = {out.offset.x(), out.offset.y(), out.offset.z()};
    input["sensor"] = o.capture.sensor;
    input["seed"] = o.capture.seed;
    input["drift"] = o.capture.drift;
    input["outliers"] = o.capture.outliers;
    input["window_returns"] = o.capture.window_returns;
    input["density_variation"] = o.capture.density_variation;
    return input;
}

}  // namespace

SimulateResult simulate_to_folder(const Layout& layout, const SimulateOptions& options_in,
                                  const std::string& dir, nlohmann::json input) {
    options_in.validate();
    SimulateOptions options = options_in;
    OutputOptions& out = options.output;
    // glTF and COLLADA are written y up, their convention, whatever --up says.
    if (effective_up(out) != out.up) {
        log::info(log::str("simulate: ", out.format, " is written y up (its convention)"));
        out.up = effective_up(out);
    }
    if (!out.up_spin_deg && !is_axis_name(out.up))
        out.up_spin_deg = default_up_spin_deg(options.capture.seed);
    options.capture.record_origins = out.format.rfind("coarse-mesh", 0) == 0;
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

    SimulateResult result;
    result.cloud_path =
        (std::filesystem::path(dir) / ("scan." + format_extension(out.format))).string();
    write_scan(scene, capture, out, result);

    model::FloorPlan gt = ground_truth(layout, scene);
    gt.frame = file_to_world(out);
    gt.input = gt_input(std::move(input), layout, options, result);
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
