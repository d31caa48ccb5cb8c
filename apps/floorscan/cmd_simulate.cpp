#include <cstdio>
#include <memory>
#include <string>

#include "commands.h"
#include "floorscan/core/error.h"
#include "floorscan/sim/depth_noise.h"
#include "floorscan/sim/presets.h"
#include "floorscan/sim/simulate.h"

namespace floorscan::app {

namespace {

struct SimulateArgs {
    std::string preset;
    std::string layout_path;
    bool random_apartment = false;
    int rooms = 4;
    bool no_oblique = false;
    bool list_presets = false;
    std::string out_dir;
    std::string offset_text;
    sim::SimulateOptions options;
};

Eigen::Vector3d parse_offset(const std::string& text) {
    double x = 0, y = 0, z = 0;
    char extra = 0;
    if (std::sscanf(text.c_str(), "%lf,%lf,%lf%c", &x, &y, &z, &extra) != 3) {
        throw UsageError("simulate", "", "--offset", "expected X,Y,Z in metres, e.g. 10,-5,0");
    }
    return {x, y, z};
}

int run_simulate(SimulateArgs& a, CLI::App& sub) {
    if (a.list_presets) {
        for (const auto& p : sim::preset_list())
            std::printf("%-16s %s\n", p.name.c_str(), p.description.c_str());
        return 0;
    }
    int sources = !a.preset.empty() + !a.layout_path.empty() + a.random_apartment;
    if (sources != 1) {
        throw UsageError("simulate", "", "",
                         "give exactly one of --preset NAME, --layout FILE, --random-apartment");
    }
    if (a.out_dir.empty())
        throw UsageError("simulate", "", "-o", "an output folder is required (-o DIR)");
    nlohmann::json input = nlohmann::json::object();
    sim::Layout layout;
    if (!a.preset.empty()) {
        layout = sim::preset_layout(a.preset);
        input["preset"] = a.preset;
    } else if (!a.layout_path.empty()) {
        layout = sim::load_layout(a.layout_path);
        input["layout_file"] = a.layout_path;
    } else {
        sim::RandomApartmentOptions r;
        r.rooms = a.rooms;
        r.seed = a.options.capture.seed;
        r.allow_oblique = !a.no_oblique;
        layout = sim::random_apartment(r);
        input["random_apartment"] = {{"rooms", a.rooms}, {"seed", r.seed}};
    }
    sim::CaptureOptions& c = a.options.capture;
    const sim::CaptureDefaults& d = layout.capture;
    if (!sub.count("--sensor") && d.sensor) c.sensor = *d.sensor;
    if (!sub.count("--points") && d.points) c.points = *d.points;
    if (!sub.count("--drift") && d.drift) c.drift = *d.drift;
    if (!sub.count("--outliers") && d.outliers) c.outliers = *d.outliers;
    if (!sub.count("--rotate") && d.rotate_deg) a.options.output.rotate_deg = *d.rotate_deg;
    if (!a.offset_text.empty()) a.options.output.offset = parse_offset(a.offset_text);
    a.options.validate();
    sim::SimulateResult r = sim::simulate_to_folder(layout, a.options, a.out_dir, input);
    std::printf("simulate: %zu %s, %zu rooms, %zu levels, %zu sensor stops, %.2f s -> %s\n",
                r.points, sim::is_mesh_format(a.options.output.format) ? "vertices" : "points",
                r.rooms, r.levels, r.stops, r.seconds, r.cloud_path.c_str());
    return 0;
}

}  // namespace

void define_simulate(CLI::App& sub, Action& run) {
    auto a = std::make_shared<SimulateArgs>();
    sub.add_option("--preset", a->preset, "Built-in scene (see --list-presets)");
    sub.add_option("--layout", a->layout_path, "Layout JSON file (docs/layout-schema.md)");
    sub.add_flag("--random-apartment", a->random_apartment,
                 "Generate a random apartment (with --rooms, --seed)");
    sub.add_option("--rooms", a->rooms, "Rooms of a random apartment besides the corridor")
        ->check(CLI::Range(1, 12));
    sub.add_flag("--no-oblique", a->no_oblique,
                 "Random apartments: never cut a corner with a 45 degree wall");
    sub.add_flag("--list-presets", a->list_presets, "List the built-in scenes and exit");
    sub.add_option("-o,--output", a->out_dir, "Output folder (scan.<ext>, gt.json, layout.json)");
    std::string sensors;
    for (const auto& n : sim::noise_model_names()) sensors += (sensors.empty() ? "" : ", ") + n;
    sub.add_option("--sensor", a->options.capture.sensor, "Sensor noise model: " + sensors)
        ->capture_default_str();
    sub.add_option("--points", a->options.capture.points, "Target point count")
        ->capture_default_str();
    sub.add_option("--seed", a->options.capture.seed, "Random seed (same seed, same output)")
        ->capture_default_str();
    sub.add_option("--drift", a->options.capture.drift,
                   "SLAM drift scale (1 = ~0.5 deg and 1-3 cm per walk segment)")
        ->capture_default_str();
    sub.add_option("--outliers", a->options.capture.outliers, "Share of outlier points (0 to 0.5)")
        ->capture_default_str();
    sub.add_option("--window-returns", a->options.capture.window_returns,
                   "Chance a ray leaving through a window returns a stray point")
        ->capture_default_str();
    sub.add_option("--density-variation", a->options.capture.density_variation,
                   "Frame-to-frame density variation (0 to 1)")
        ->capture_default_str();
    sub.add_option("--rotate", a->options.output.rotate_deg,
                   "Rotate the output about the vertical, degrees");
    sub.add_option("--offset", a->offset_text, "Add X,Y,Z metres to the output (after --rotate)");
    sub.add_option("--units", a->options.output.units, "Output units: m, cm, mm")
        ->capture_default_str();
    sub.add_option("--up", a->options.output.up, "Output up axis: +z or +y")->capture_default_str();
    std::string formats;
    for (const auto& f : sim::output_formats()) formats += (formats.empty() ? "" : ", ") + f;
    sub.add_option("--format", a->options.output.format, "Output format: " + formats)
        ->capture_default_str();
    CLI::App* self = &sub;
    run = [a, self] { return run_simulate(*a, *self); };
}

}  // namespace floorscan::app
