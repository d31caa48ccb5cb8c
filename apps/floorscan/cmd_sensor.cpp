#include <cstdio>
#include <filesystem>
#include <memory>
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

void define_sensor_extra(CLI::App& sub, std::vector<std::pair<CLI::App*, Action>>& actions);

namespace {

struct AnalyzeArgs {
    std::string input, out_dir, png_scale = "mm", pgm = "kinect";
    depth::InputOptions input_options;
    sensor::AnalysisOptions options;
};

int run_analyze(const AnalyzeArgs& a) {
    depth::InputOptions in = a.input_options;
    in.read.png = depth::parse_png_scale(a.png_scale);
    in.read.pgm = depth::parse_pgm_mode(a.pgm);
    auto reports = sensor::analyze_input(a.input, in, a.options);
    for (const auto& r : reports) {
        std::string dir = reports.size() == 1 ? a.out_dir : a.out_dir + "/" + r.sensor;
        sensor::write_report(r, a.options, dir);
        std::printf(
            "%s: %zu distances, usable range %.0f to %.0f mm, sigma(z) = %.3f + %.3f z + "
            "%.3f z^2 mm; analysed in %.2f s -> %s\n",
            r.sensor.c_str(), r.distances.size(), r.usable_min_mm, r.usable_range_mm,
            r.noise_model.c[0], r.noise_model.c[1], r.noise_model.c[2], r.seconds,
            (dir + "/report.html").c_str());
        for (const auto& d : r.distances) {
            std::printf(
                "  %7.0f mm: %d frames, fill %.1f %%, noisy %.1f %%, offset %+.2f %% "
                "(clean %+.2f %%), random error %.2f mm, plane RMS %.2f mm, tilt %.1f deg\n",
                d.distance_mm, d.frames, d.fill_rate_pct, d.noisy_pixels_pct, d.offset_pct,
                d.offset_clean_pct, d.random_error_mm, d.plane_fit_rms_mm, d.tilt_deg);
        }
        for (const auto& w : r.warnings) log::warn(r.sensor + ": " + w);
    }
    return 0;
}

struct SimulateArgs {
    std::string out_dir, distances = "500:3000:250";
    sensor::SimulateOptions options;
    bool no_scene = false;
};

struct CompareArgs {
    std::vector<std::string> files;
    std::string out_dir;
    sensor::CompareThresholds thresholds;
};

}  // namespace

void define_sensor(CLI::App& sub, Action& run) {
    sub.require_subcommand(1);
    auto actions = std::make_shared<std::vector<std::pair<CLI::App*, Action>>>();

    auto an = std::make_shared<AnalyzeArgs>();
    CLI::App* analyze =
        sub.add_subcommand("analyze", "Measure a sensor from frames of a wall at known distances");
    analyze
        ->add_option("input", an->input,
                     "Folder of frames, manifest (JSON/CSV), frame file or .bag")
        ->required();
    analyze->add_option("-o,--out", an->out_dir, "Output folder")->required();
    analyze->add_option(
        "--manifest", an->input_options.manifest,
        "Manifest: file, distance_mm, sensor[, fx, fy, cx, cy, baseline_mm, depth_scale]");
    analyze->add_option("--distance", an->input_options.distance_mm,
                        "True distance (mm) for inputs without one in the name");
    analyze->add_option("--sensor", an->input_options.sensor, "Sensor name (overrides file names)");
    analyze->add_option("--png-scale", an->png_scale,
                        "16-bit PNG values: mm (Redwood), tum (5000/m), sun");
    analyze->add_option("--pgm", an->pgm,
                        "PGM samples: kinect (LE raw disparity, fakenect/NYU) or mm");
    analyze->add_option("--value-scale", an->input_options.read.value_scale,
                        "Multiply CSV/NPY values to get mm (1000 for metres)");
    analyze->add_option("--max-frames", an->input_options.max_frames,
                        "Frames per distance (0 = all)");
    analyze->add_option("--noisy-mm", an->options.noisy_range_mm,
                        "Range above which a pixel is noisy (mm)");
    analyze->add_option("--roi", an->options.roi_fraction, "Centred ROI, share of each side");
    analyze->add_option("--trim", an->options.trim_fraction,
                        "Plane fit: share trimmed at each end");
    analyze->add_option("--usable-fill", an->options.usable_fill_pct,
                        "Usable range: minimum fill rate (%)");
    analyze->add_option("--usable-accuracy", an->options.usable_accuracy_pct,
                        "Usable range: maximum |Z accuracy| (%)");
    actions->emplace_back(analyze, [an] { return run_analyze(*an); });

    auto si = std::make_shared<SimulateArgs>();
    CLI::App* simulate =
        sub.add_subcommand("simulate", "Render wall recordings with a published noise model");
    std::string models;
    for (const auto& n : sim::noise_model_names()) models += (models.empty() ? "" : "|") + n;
    simulate->add_option("--model", si->options.model, models);
    simulate->add_option("--distances", si->distances, "START:STOP:STEP or a comma list (mm)");
    simulate->add_option("--frames", si->options.frames, "Frames per distance");
    simulate->add_option("--width", si->options.width, "Image width (0 = the model's)");
    simulate->add_option("--height", si->options.height, "Image height (0 = the model's)");
    simulate->add_option("--tilt", si->options.tilt_deg,
                         "Wall rotation about the vertical axis (deg)");
    simulate->add_option("--format", si->options.format, "csv or png");
    simulate->add_option("--seed", si->options.seed, "Random seed");
    simulate->add_flag("--no-scene", si->no_scene, "Skip the distance-resolution scene");
    simulate->add_option("-o,--out", si->out_dir, "Output folder")->required();
    actions->emplace_back(simulate, [si] {
        si->options.distances_mm = sensor::parse_distances(si->distances);
        si->options.resolution_scene = !si->no_scene;
        auto files = sensor::simulate_recording(si->out_dir, si->options);
        std::printf("wrote %zu files to %s\n", files.size(), si->out_dir.c_str());
        return 0;
    });

    auto co = std::make_shared<CompareArgs>();
    CLI::App* compare = sub.add_subcommand("compare", "Rank sensors from their metrics.json files");
    compare->add_option("metrics", co->files, "metrics.json of each sensor")->required();
    compare->add_option("--max-accuracy", co->thresholds.max_accuracy_pct,
                        "Worst |offset| allowed (%)");
    compare->add_option("--max-noisy", co->thresholds.max_noisy_pct,
                        "Mean noisy-pixel share allowed (%)");
    compare->add_option("--min-range", co->thresholds.min_usable_range_mm,
                        "Usable range needed (mm)");
    compare->add_option("-o,--out", co->out_dir, "Also write compare.md and compare.json here");
    actions->emplace_back(compare, [co] {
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

    define_sensor_extra(sub, *actions);

    run = [actions] {
        for (const auto& [app, action] : *actions) {
            if (app->parsed()) return action();
        }
        return 2;
    };
}

}  // namespace floorscan::app
