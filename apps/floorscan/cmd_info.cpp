#include <Eigen/LU>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "commands.h"
#include "floorscan/cloud/load.h"
#include "floorscan/core/error.h"

namespace floorscan::app {

namespace {

struct InfoOptions {
    std::vector<std::string> files;
    bool json = false;
    std::string units = "auto";
    std::string up = "auto";
    double mesh_spacing = 0.01;
};

std::string json_string(const std::string& s) {
    std::string out = "\"";
    for (char ch : s) {
        auto c = static_cast<unsigned char>(ch);
        if (c == '"' || c == '\\') {
            out += '\\';
            out += ch;
        } else if (c < 0x20) {
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\u%04x", c);
            out += buf;
        } else {
            out += ch;
        }
    }
    return out + "\"";
}

std::string number(double v, const char* fmt = "%.6g") {
    if (!std::isfinite(v)) return "null";
    char buf[40];
    std::snprintf(buf, sizeof buf, fmt, v);
    return buf;
}

// Bounds in the file's own units and axes: the loaded cloud mapped back through plan_from_input.
Bounds3 input_bounds(const cloud::LoadedScan& scan) {
    Bounds3 b;
    Eigen::Matrix3d back = scan.plan_from_input.inverse();
    Eigen::Vector3d origin = back * scan.cloud.origin;
    for (const auto& p : scan.cloud.positions) b.extend(origin + back * p.cast<double>());
    return b;
}

std::string encoding_of(const io::FileInfo& info) {
    std::string e = info.encoding.empty() ? "-" : info.encoding;
    if (info.gzip) e += " (gzip)";
    return e;
}

std::string json_strings(const std::vector<std::string>& items) {
    std::string out = "[";
    for (std::size_t i = 0; i < items.size(); ++i) out += (i ? "," : "") + json_string(items[i]);
    return out + "]";
}

// The scans of a multi-scan file (E57): name, points, pose, fields.
std::string json_scans(const io::FileInfo& info) {
    std::string out = "[";
    for (std::size_t i = 0; i < info.scans.size(); ++i) {
        const io::ScanPart& p = info.scans[i];
        const auto& q = p.rotation_wxyz;
        const auto& t = p.translation;
        out += i ? "," : "";
        out += "{\"name\":" + json_string(p.name) + ",\"guid\":" + json_string(p.guid);
        out += ",\"records\":" + std::to_string(p.records);
        out += ",\"points\":" + std::to_string(p.points);
        out += ",\"rotation_wxyz\":[" + number(q[0], "%.17g") + "," + number(q[1], "%.17g") + "," +
               number(q[2], "%.17g") + "," + number(q[3], "%.17g") + "]";
        out += ",\"translation\":[" + number(t[0], "%.17g") + "," + number(t[1], "%.17g") + "," +
               number(t[2], "%.17g") + "]";
        out += ",\"fields\":" + json_strings(p.fields) + "}";
    }
    return out + "]";
}

void print_scans(const io::FileInfo& info) {
    if (info.scans.empty()) return;
    std::printf("  scans      %zu\n", info.scans.size());
    for (std::size_t i = 0; i < info.scans.size(); ++i) {
        const io::ScanPart& p = info.scans[i];
        const auto& q = p.rotation_wxyz;
        const auto& t = p.translation;
        std::printf(
            "    %zu \"%s\": %llu points (%llu records), pose q(w,x,y,z) = (%.6g, %.6g, "
            "%.6g, %.6g), t = (%.6g, %.6g, %.6g)%s\n      fields",
            i, p.name.c_str(), static_cast<unsigned long long>(p.points),
            static_cast<unsigned long long>(p.records), q[0], q[1], q[2], q[3], t[0], t[1], t[2],
            p.has_pose ? "" : " (no pose: identity)");
        for (const auto& f : p.fields) std::printf(" %s", f.c_str());
        std::printf("\n");
    }
}

std::string json_object(const cloud::LoadedScan& s) {
    const auto& info = s.info;
    Bounds3 b = input_bounds(s);
    auto vec = [&](const Vec3d& v) {
        return "[" + number(v.x(), "%.9g") + "," + number(v.y(), "%.9g") + "," +
               number(v.z(), "%.9g") + "]";
    };
    std::string fields = "[";
    for (std::size_t i = 0; i < info.fields.size(); ++i) {
        if (i) fields += ",";
        fields += json_string(info.fields[i]);
    }
    fields += "]";
    std::string o = "{";
    o += "\"path\":" + json_string(info.path);
    o += ",\"format\":" + json_string(io::format_name(info.format));
    o += ",\"encoding\":" + json_string(info.encoding);
    o += ",\"compression\":" + json_string(info.compression);
    o += ",\"gzip\":" + std::string(info.gzip ? "true" : "false");
    o += ",\"points\":" + std::to_string(info.points);
    o += ",\"faces\":" + std::to_string(info.faces);
    o += ",\"fields\":" + fields;
    o += ",\"bounds\":{\"min\":" + vec(b.min) + ",\"max\":" + vec(b.max) + "}";
    o += ",\"units\":" + json_string(s.units);
    o += ",\"scale_to_m\":" + number(s.scale_to_m, "%.9g");
    o += ",\"units_evidence\":" + json_string(s.units_evidence);
    o += ",\"up_axis\":" + json_string(s.up_axis);
    o += ",\"up_evidence\":" + json_string(s.up_evidence);
    o += ",\"left_handed\":" + std::string(info.left_handed ? "true" : "false");
    o += ",\"spacing_m\":" + number(s.spacing_m);
    o += ",\"dropped_invalid\":" + std::to_string(info.dropped_invalid);
    o += ",\"sampled_points\":" + std::to_string(s.from_mesh ? s.cloud.size() : 0);
    if (!info.scans.empty()) o += ",\"scans\":" + json_scans(info);
    o += ",\"seconds\":" + number(s.read_seconds, "%.4f");
    return o + "}";
}

void print_text(const cloud::LoadedScan& s) {
    const auto& info = s.info;
    Bounds3 b = input_bounds(s);
    std::printf("%s\n", info.path.c_str());
    std::printf("  format     %s, %s\n", io::format_name(info.format), encoding_of(info).c_str());
    if (!info.compression.empty()) std::printf("  compressed %s\n", info.compression.c_str());
    std::printf("  points     %llu", static_cast<unsigned long long>(info.points));
    if (info.faces > 0 || s.from_mesh) {
        std::printf(", faces %llu (sampled to %zu points)",
                    static_cast<unsigned long long>(info.faces), s.cloud.size());
    }
    std::printf("\n  fields    ");
    for (const auto& f : info.fields) std::printf(" %s", f.c_str());
    std::printf("\n  bounds     min (%.4g, %.4g, %.4g)  max (%.4g, %.4g, %.4g)  [file units]\n",
                b.min.x(), b.min.y(), b.min.z(), b.max.x(), b.max.y(), b.max.z());
    std::printf("  spacing    %.4g m (median nearest-neighbour distance)\n", s.spacing_m);
    std::printf("  units      %s: %s\n", s.units.c_str(), s.units_evidence.c_str());
    std::printf("  up axis    %s: %s\n", s.up_axis.c_str(), s.up_evidence.c_str());
    std::printf("  dropped    %llu invalid points (NaN/Inf)\n",
                static_cast<unsigned long long>(info.dropped_invalid));
    print_scans(info);
    std::printf("  read time  %.3f s\n", s.read_seconds);
}

}  // namespace

void define_info(CLI::App& sub, Action& run) {
    auto opts = std::make_shared<InfoOptions>();
    sub.add_option("files", opts->files,
                   "Scan files (PLY, PCD, OBJ, LAS, LAZ, E57, XYZ/TXT/CSV/PTS, glTF/GLB, FBX, STL, "
                   "DAE, 3DS, .gz)")
        ->required();
    sub.add_flag("--json", opts->json, "Print JSON: one object per file, a list when several");
    sub.add_option("--units", opts->units, "Input units: m|cm|mm|in|ft|auto")
        ->check(CLI::IsMember({"m", "cm", "mm", "in", "ft", "auto"}));
    sub.add_option("--up", opts->up, "Up axis of the input: auto|+x|-x|+y|-y|+z|-z")
        ->check(CLI::IsMember({"auto", "+x", "-x", "+y", "-y", "+z", "-z"}));
    sub.add_option("--mesh-spacing", opts->mesh_spacing, "Mesh sampling spacing in metres")
        ->check(CLI::PositiveNumber);
    run = [opts] {
        cloud::LoadOptions load;
        load.units = opts->units;
        load.up = opts->up;
        load.mesh_spacing_m = opts->mesh_spacing;
        // A description needs a sample of the surface for units and up, never a dense one:
        // a huge mesh is sampled sparser rather than refused or held whole.
        load.mesh_max_samples = 200'000;
        load.mesh_max_widening = std::numeric_limits<double>::infinity();
        load.validate();
        std::vector<std::string> objects;
        for (const auto& file : opts->files) {
            cloud::LoadedScan scan = cloud::load_scan(file, load);
            if (opts->json) {
                objects.push_back(json_object(scan));
            } else {
                print_text(scan);
            }
        }
        if (opts->json) {
            if (objects.size() == 1) {
                std::printf("%s\n", objects[0].c_str());
            } else {
                std::printf("[\n");
                for (std::size_t i = 0; i < objects.size(); ++i) {
                    std::printf("%s%s\n", objects[i].c_str(), i + 1 < objects.size() ? "," : "");
                }
                std::printf("]\n");
            }
        }
        return 0;
    };
}

}  // namespace floorscan::app
