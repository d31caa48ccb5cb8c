#include "cmd_sensor.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "commands.h"
#include "floorscan/core/atomic_file.h"
#include "floorscan/core/error.h"
#include "floorscan/core/log.h"
#include "floorscan/depth/readers.h"
#include "floorscan/depth/series.h"
#include "floorscan/sensor/analysis.h"
#include "floorscan/sensor/compare.h"
#include "floorscan/sensor/report.h"
#include "floorscan/sensor/simulate.h"
#include "floorscan/sim/depth_noise.h"

namespace floorscan::app {

namespace {

struct AnalyzeArgs {
    std::string input, out_dir, png_scale = "mm", pgm = "kinect", method = "default", roi_px;
    std::string scene, regions, room_json;
    bool no_scene = false;
    RoomInputs room;
    depth::InputOptions input_options;
    sensor::AnalysisOptions options;
    sensor::Thresholds thresholds;
};

sensor::Roi parse_roi(const std::string& s) {
    sensor::Roi r;
    if (s.empty()) return r;
    int v[4];
    char tail = 0;
    if (std::sscanf(s.c_str(), "%d,%d,%d,%d%c", &v[0], &v[1], &v[2], &v[3], &tail) != 4) {
        throw UsageError("sensor", "", "",
                         "--roi-px takes X0,Y0,X1,Y1 (pixels), got \"" + s + "\"");
    }
    return {v[0], v[1], v[2], v[3]};
}

// The resolution scene of a report: --scene, else scene/regions.json beside the frames.
void attach_scene(const AnalyzeArgs& a, std::vector<sensor::SensorReport>& reports) {
    namespace fs = std::filesystem;
    std::string scene = a.scene;
    std::error_code ec;
    const fs::path beside = fs::path(a.input) / "scene";
    if (scene.empty() && !a.no_scene && fs::is_directory(beside, ec) &&
        (!a.regions.empty() || fs::exists(beside / "regions.json"))) {
        scene = beside.string();
    }
    if (scene.empty()) return;
    const std::string regions =
        a.regions.empty() ? (fs::path(scene) / "regions.json").string() : a.regions;
    depth::InputOptions in = a.input_options;
    in.distance_mm = 0;
    in.manifest.clear();
    sensor::ResolutionRun run = sensor::analyze_resolution(scene, regions, in);
    for (auto& r : reports) {
        if (reports.size() == 1 || r.sensor == run.sensor) r.resolution = run;
    }
}

void attach_room(const AnalyzeArgs& a, std::vector<sensor::SensorReport>& reports) {
    if (a.room_json.empty() && !a.room.given()) return;
    if (reports.size() != 1) {
        throw UsageError(
            "sensor", a.input, "",
            "a room result applies to one sensor; the input has " + std::to_string(reports.size()));
    }
    reports[0].room =
        a.room_json.empty() ? room_result(a.room) : sensor::read_room_json(a.room_json);
}

void print_report(const sensor::SensorReport& r, const std::string& dir) {
    const sensor::Polynomial& m = r.noise_model;
    std::printf("%s: %s - %s\n", r.sensor.c_str(), r.summary.pass ? "PASS" : "FAIL",
                r.summary.explanation.c_str());
    auto sigma_at = [&](double z) {
        char buf[64];
        double ci = m.ci95(z);
        if (std::isfinite(ci)) {
            std::snprintf(buf, sizeof buf, "%.2f +- %.2f mm", m(z), ci);
        } else {
            std::snprintf(buf, sizeof buf, "%.2f mm (no CI)", m(z));
        }
        return std::string(buf);
    };
    std::printf(
        "  usable range %.0f to %.0f mm; sigma(z) = %.3f + %.3f z + %.3f z^2 mm (%s at 1 m, "
        "%s at 3 m); analysed in %.2f s -> %s\n",
        r.usable_min_mm, r.usable_range_mm, m.c[0], m.c[1], m.c[2], sigma_at(1.0).c_str(),
        sigma_at(3.0).c_str(), r.seconds, (dir + "/report.html").c_str());
    for (std::size_t i = 0; i < r.distances.size() && i < r.summary.distances.size(); ++i) {
        const auto& d = r.distances[i];
        const auto& v = r.summary.distances[i];  // noise and accuracy by the report's method
        char unit[32] = "continuous";
        if (d.depth_unit_mm > 0) std::snprintf(unit, sizeof unit, "%g mm", d.depth_unit_mm);
        std::printf(
            "  %7.0f mm: %d frames, unit %s, noisy %.1f %%, accuracy %.2f %%, fill %.1f %%, "
            "plane RMS %.2f %%, random error %.2f mm (flying %.1f %%), tilt %.1f deg: %s\n",
            d.distance_mm, d.frames, unit, v.tests[0].value, v.tests[1].value, v.tests[2].value,
            v.tests[3].value, d.random_error_mm, d.flying_pixels_pct, d.tilt_deg,
            v.pass ? "PASS" : "FAIL");
    }
    for (const auto& w : r.warnings) log::warn(r.sensor + ": " + w);
}

int run_analyze(AnalyzeArgs& a) {
    depth::InputOptions in = a.input_options;
    in.read.png = depth::parse_png_scale(a.png_scale);
    in.read.pgm = depth::parse_pgm_mode(a.pgm);
    a.options.method = sensor::parse_method(a.method);
    a.options.roi_px = parse_roi(a.roi_px);
    auto reports = sensor::analyze_input(a.input, in, a.options, a.thresholds);
    attach_scene(a, reports);
    attach_room(a, reports);
    for (auto& r : reports) {
        sensor::update_summary(r);
        std::string dir = reports.size() == 1 ? a.out_dir : a.out_dir + "/" + r.sensor;
        sensor::write_report(r, a.options, dir);
        print_report(r, dir);
    }
    return 0;
}

void define_analyze(CLI::App& sub, std::vector<std::pair<CLI::App*, Action>>& actions) {
    auto an = std::make_shared<AnalyzeArgs>();
    CLI::App* c =
        sub.add_subcommand("analyze", "Measure a sensor from frames of a wall at known distances");
    c->footer(std::string("Distances: ") + depth::distance_rule() + ".");
    c->add_option("input", an->input, "Folder of frames, manifest (JSON/CSV), frame file or .bag")
        ->required();
    c->add_option("-o,--out", an->out_dir, "Output folder")->required();
    c->add_option(
        "--manifest", an->input_options.manifest,
        "Manifest: file, distance_mm, sensor[, fx, fy, cx, cy, baseline_mm, depth_scale]");
    c->add_option("--distance", an->input_options.distance_mm,
                  "True distance (mm) for every frame of the input");
    c->add_option("--sensor", an->input_options.sensor, "Sensor name (overrides file names)");
    c->add_option("--png-scale", an->png_scale,
                  "16-bit PNG values: mm (Redwood), tum (5000/m), sun");
    c->add_option("--pgm", an->pgm, "PGM samples: kinect (LE raw disparity, fakenect/NYU) or mm");
    c->add_option("--value-scale", an->input_options.read.value_scale,
                  "Multiply CSV/NPY values to get mm (1000 for metres)");
    c->add_option("--max-frames", an->input_options.max_frames, "Frames per distance (0 = all)");
    c->add_option("--method", an->method,
                  "default, or dissertation (its definitions: zeros included, % of all pixels)");
    c->add_option("--noisy-mm", an->options.noisy_range_mm,
                  "Range above which a pixel is noisy (mm)");
    c->add_option("--roi", an->options.roi_fraction, "Centred ROI, share of each side");
    c->add_option("--roi-px", an->roi_px, "ROI in pixels X0,Y0,X1,Y1 (X1, Y1 exclusive)");
    c->add_option("--trim", an->options.trim_fraction, "Plane fit: share trimmed at each end");
    add_thresholds(c, an->thresholds);
    c->add_option("--scene", an->scene, "Resolution scene (default: scene/ beside the frames)");
    c->add_option("--regions", an->regions, "Regions of the scene (default SCENE/regions.json)");
    c->add_flag("--no-scene", an->no_scene, "Skip the resolution scene beside the frames");
    c->add_option("--room", an->room_json, "Room-modelling result of this sensor (sensor room -o)");
    c->add_option("--room-cloud", an->room.cloud, "The sensor's reconstruction of a room: plan it");
    c->add_option("--room-plan", an->room.plan,
                  "A plan.json made from the sensor's reconstruction");
    c->add_option("--room-width", an->room.tape.width_m, "Tape-measured room width (m)");
    c->add_option("--room-length", an->room.tape.length_m, "Tape-measured room length (m)");
    c->add_option("--room-height", an->room.tape.height_m, "Tape-measured room height (m)");
    actions.emplace_back(c, [an] { return run_analyze(*an); });
}

struct SimulateArgs {
    std::string out_dir, distances = "500:3000:250";
    sensor::SimulateOptions options;
    bool no_scene = false;
};

void define_simulate_recording(CLI::App& sub, std::vector<std::pair<CLI::App*, Action>>& actions) {
    auto si = std::make_shared<SimulateArgs>();
    CLI::App* c =
        sub.add_subcommand("simulate", "Render wall recordings with a published noise model");
    std::string models;
    for (const auto& n : sim::noise_model_names()) models += (models.empty() ? "" : "|") + n;
    c->add_option("--model", si->options.model, models);
    c->add_option("--distances", si->distances, "START:STOP:STEP or a comma list (mm)");
    c->add_option("--frames", si->options.frames, "Frames per distance");
    c->add_option("--width", si->options.width, "Image width (0 = the model's)");
    c->add_option("--height", si->options.height, "Image height (0 = the model's)");
    c->add_option("--tilt", si->options.tilt_deg, "Wall rotation about the vertical axis (deg)");
    c->add_option("--bias", si->options.bias_pct, "The sensor reads this much too far (%)");
    c->add_option("--flying", si->options.flying_fraction,
                  "Share of samples replaced by flying pixels (0.005 = 0.5 %)");
    c->add_option("--format", si->options.format, "csv or png");
    c->add_option("--seed", si->options.seed, "Random seed");
    c->add_option("--scene-distance", si->options.scene_distance_mm,
                  "Wall distance of the resolution scene (mm; default inside the model's range)");
    c->add_flag("--no-scene", si->no_scene, "Skip the distance-resolution scene");
    c->add_option("-o,--out", si->out_dir, "Output folder")->required();
    actions.emplace_back(c, [si] {
        si->options.distances_mm = sensor::parse_distances(si->distances);
        si->options.resolution_scene = !si->no_scene;
        auto files = sensor::simulate_recording(si->out_dir, si->options);
        std::printf("wrote %zu files to %s\n", files.size(), si->out_dir.c_str());
        return 0;
    });
}

struct CompareArgs {
    std::vector<std::string> files;
    std::string out_dir;
    sensor::Thresholds thresholds;
};

void define_compare(CLI::App& sub, std::vector<std::pair<CLI::App*, Action>>& actions) {
    auto co = std::make_shared<CompareArgs>();
    CLI::App* c = sub.add_subcommand("compare", "Rank sensors from their metrics.json files");
    c->add_option("metrics", co->files, "metrics.json of each sensor")->required();
    add_thresholds(c, co->thresholds);
    c->add_option("-o,--out", co->out_dir, "Also write compare.md and compare.json here");
    actions.emplace_back(c, [co] {
        auto rows = sensor::compare_sensors(co->files, co->thresholds);
        std::string md = sensor::compare_markdown(rows, co->thresholds);
        std::fputs(md.c_str(), stdout);
        if (!co->out_dir.empty()) {
            std::filesystem::create_directories(co->out_dir);
            write_file_atomic(co->out_dir + "/compare.md", md);
            write_file_atomic(co->out_dir + "/compare.json",
                              sensor::compare_json(rows, co->thresholds).dump(2) + "\n");
        }
        return 0;
    });
}

}  // namespace

void add_thresholds(CLI::App* c, sensor::Thresholds& t) {
    c->add_option("--max-noisy", t.max_noisy_pct, "Noise: noisy-pixel share allowed (%)");
    c->add_option("--max-accuracy,--usable-accuracy", t.max_accuracy_pct,
                  "Accuracy: |Z accuracy| (dissertation: |offset|) allowed (% of distance)");
    c->add_option("--min-fill,--usable-fill", t.min_fill_pct, "Fill rate needed (%)");
    c->add_option("--max-plane-rms", t.max_plane_rms_pct, "Plane-fit RMS allowed (% of distance)");
    c->add_option("--min-range", t.min_range_mm, "Usable range needed (mm)");
    c->add_option("--max-resolution", t.max_resolution_mm,
                  "Distance resolution: mean |offset error| allowed (mm)");
    c->add_option("--max-room-error", t.max_room_error_pct,
                  "Room modelling: |dimension error| allowed (%)");
}

void define_sensor(CLI::App& sub, Action& run) {
    sub.require_subcommand(1);
    auto actions = std::make_shared<std::vector<std::pair<CLI::App*, Action>>>();
    define_analyze(sub, *actions);
    define_simulate_recording(sub, *actions);
    define_compare(sub, *actions);
    define_sensor_extra(sub, *actions);
    run = [actions] {
        for (const auto& [app, action] : *actions) {
            if (app->parsed()) return action();
        }
        return 2;
    };
}

}  // namespace floorscan::app
