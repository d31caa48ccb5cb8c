#include <cmath>
#include <cstdio>
#include <memory>
#include <utility>
#include <vector>

#include "commands.h"
#include "floorscan/core/log.h"
#include "floorscan/plan/pipeline.h"

namespace floorscan::app {

namespace {

struct PlanArgs {
    std::string input;
    std::string out_dir;
    std::string options_file;
    plan::PlanOptions options;
    // The options given on the command line, each with how it copies its value onto a base:
    // with --options FILE they override what the file says.
    std::vector<std::pair<CLI::Option*, void (*)(const plan::PlanOptions&, plan::PlanOptions&)>>
        given;
};

// The options of a run: those of --options FILE (else the defaults), then the command line's.
plan::PlanOptions options_of(const PlanArgs& args) {
    if (args.options_file.empty()) return args.options;
    plan::PlanOptions options = plan::load_options(args.options_file);
    for (const auto& [option, copy] : args.given) {
        if (option->count() > 0) copy(args.options, options);
    }
    return options;
}

void print_summary(const model::FloorPlan& plan, const std::string& out_dir) {
    // Heights as the input has them: a georeferenced scan's floor at its true elevation.
    const double site_z = model::site_offset_m(plan.frame).z();
    for (const auto& level : plan.levels) {
        int doors = 0, windows = 0;
        for (const auto& o : level.openings) {
            doors += o.type == model::OpeningType::kDoor;
            windows += o.type == model::OpeningType::kWindow;
        }
        double floor = level.floor_z + site_z;
        if (std::abs(floor) < 0.005) floor = 0;  // no "-0.00"
        std::printf("%s: floor %.2f m, %zu rooms, %zu walls, %d doors, %d windows\n",
                    level.name.c_str(), floor, level.rooms.size(), level.walls.size(), doors,
                    windows);
        for (const auto& room : level.rooms) {
            std::printf("  %-10s %6.2f m2  %5.2f x %5.2f m  ceiling %.2f m\n", room.name.c_str(),
                        room.area_m2, room.width_m, room.length_m, room.ceiling_height_m);
        }
    }
    double total = 0;
    for (const auto& [name, seconds] : plan.seconds) {
        if (name == "total") total = seconds;
    }
    std::printf("wrote %s/plan.json (%.2f s)\n", out_dir.c_str(), total);
}

}  // namespace

void define_plan(CLI::App& sub, Action& run) {
    auto args = std::make_shared<PlanArgs>();
    auto& o = args->options;
    // A missing or unreadable scan is bad input (exit 1, from the reader), not a usage error.
    sub.add_option("scan", args->input,
                   "Scan file (PLY, PCD, OBJ, XYZ/CSV/PTS, LAS, LAZ, E57, glTF/GLB, FBX, STL, "
                   "DAE, 3DS, .gz)")
        ->required();
    sub.add_option("-o,--output", args->out_dir, "Output folder")->required();
    sub.add_option("--options", args->options_file,
                   "Options of an earlier run (its options.json) to rerun it; the options given "
                   "here override the file's")
        ->check(CLI::ExistingFile);
    using P = plan::PlanOptions;
    auto& given = args->given;
    given.emplace_back(
        sub.add_option("--units", o.load.units, "Input units: auto, m, cm, mm, in, ft")
            ->capture_default_str(),
        [](const P& a, P& b) { b.load.units = a.load.units; });
    given.emplace_back(
        sub.add_option("--up", o.load.up, "Input up axis: auto, +x, -x, +y, -y, +z, -z")
            ->capture_default_str(),
        [](const P& a, P& b) { b.load.up = a.load.up; });
    given.emplace_back(
        sub.add_option("--display-units", o.display_units, "Lengths in the drawings: m or cm")
            ->check(CLI::IsMember({"m", "cm"}))
            ->capture_default_str(),
        [](const P& a, P& b) { b.display_units = a.display_units; });
    given.emplace_back(
        sub.add_option("--orientation", o.orientation,
                       "Drawings turned square to the walls (building) or in the scan's frame "
                       "(scan)")
            ->check(CLI::IsMember({"building", "scan"}))
            ->capture_default_str(),
        [](const P& a, P& b) { b.orientation = a.orientation; });
    given.emplace_back(
        sub.add_flag("--debug", o.debug, "Write intermediate clouds and images to OUTDIR/debug"),
        [](const P& a, P& b) { b.debug = a.debug; });
    given.emplace_back(
        sub.add_flag("!--no-render", o.render, "Skip plan.svg/png/pdf, plan.dxf and plan.ifc"),
        [](const P& a, P& b) { b.render = a.render; });
    given.emplace_back(sub.add_flag("--local", o.local,
                                    "plan.dxf around the plan's origin instead of the input's "
                                    "(georeferenced) coordinates"),
                       [](const P& a, P& b) { b.local = a.local; });
    given.emplace_back(
        sub.add_option("--voxel", o.voxel, "Downsampling voxel (m)")->capture_default_str(),
        [](const P& a, P& b) { b.voxel = a.voxel; });
    given.emplace_back(sub.add_option("--wall-band", o.walls.band_height,
                                      "Height of the wall band below the ceiling (m)")
                           ->capture_default_str(),
                       [](const P& a, P& b) { b.walls.band_height = a.walls.band_height; });
    given.emplace_back(
        sub.add_option("--cell", o.rooms.cell, "Raster cell of the room segmentation (m)")
            ->capture_default_str(),
        [](const P& a, P& b) { b.rooms.cell = a.rooms.cell; });
    given.emplace_back(
        sub.add_option("--min-room-area", o.rooms.min_area, "Smaller spaces are dropped (m2)")
            ->capture_default_str(),
        [](const P& a, P& b) { b.rooms.min_area = a.rooms.min_area; });
    given.emplace_back(
        sub.add_option("--min-wall-length", o.walls.min_length, "Shorter walls are dropped (m)")
            ->capture_default_str(),
        [](const P& a, P& b) { b.walls.min_length = a.walls.min_length; });
    run = [args] {
        auto plan = plan::run_plan(args->input, args->out_dir, options_of(*args));
        print_summary(plan, args->out_dir);
        return 0;
    };
}

}  // namespace floorscan::app
