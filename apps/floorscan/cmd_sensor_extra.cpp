#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "cmd_sensor.h"
#include "commands.h"
#include "floorscan/core/atomic_file.h"
#include "floorscan/core/error.h"
#include "floorscan/core/log.h"
#include "floorscan/depth/capture.h"
#include "floorscan/depth/series.h"
#include "floorscan/model/floor_plan.h"
#include "floorscan/plan/pipeline.h"
#include "floorscan/sensor/analysis.h"
#include "floorscan/sensor/report.h"
#include "floorscan/sensor/resolution.h"
#include "floorscan/sensor/room.h"

namespace floorscan::app {

namespace {

std::string na(double v, const char* format) {
    if (!std::isfinite(v)) return "NA";
    char buf[64];
    std::snprintf(buf, sizeof buf, format, v);
    return buf;
}

struct ResolutionArgs {
    std::string scene, regions, out_dir, png_scale = "mm";
    depth::InputOptions input;
};

int run_resolution(ResolutionArgs& a) {
    a.input.read.png = depth::parse_png_scale(a.png_scale);
    sensor::ResolutionRun run = sensor::analyze_resolution(a.scene, a.regions, a.input);
    const sensor::ResolutionResult& r = run.result;
    std::ostringstream md;
    md << "Distance resolution of " << run.sensor << " (" << run.frames << " frames), wall at "
       << r.wall_depth_mm << " mm (" << (r.wall_from_region ? "wall region" : "tape distance")
       << ")\n\n"
       << "| region | true offset (mm) | measured offset (mm) | error (mm) | error (% of distance) "
          "| valid (%) |\n|---|---|---|---|---|---|\n";
    for (const auto& rr : r.regions) {
        md << "| " << rr.label << " | " << na(rr.true_offset_mm, "%.1f") << " | "
           << na(rr.measured_offset_mm, "%.2f") << " | " << na(rr.error_mm, "%+.2f") << " | "
           << na(rr.error_pct, "%+.3f") << " | " << na(rr.valid_pct, "%.1f") << " |\n";
    }
    md << "\nAverage |error| " << na(r.mean_abs_error_mm, "%.2f") << " mm ("
       << na(r.mean_abs_error_pct, "%.3f") << " % of distance), mean error "
       << na(r.mean_error_mm, "%+.2f") << " mm";
    if (r.missing > 0) md << "; " << r.missing << " regions without a valid pixel (NA)";
    md << "\n";
    std::fputs(md.str().c_str(), stdout);
    if (!a.out_dir.empty()) {
        std::filesystem::create_directories(a.out_dir);
        write_file_atomic(a.out_dir + "/resolution.md", md.str());
        write_file_atomic(a.out_dir + "/resolution.json",
                          sensor::resolution_json(run).dump(2) + "\n");
    }
    return 0;
}

// The plan of the room check: the sensor's reconstruction planned by the floor-plan pipeline
// (the app joins the two halves; sensor/ does not include plan/), or a plan made before.
model::FloorPlan plan_for_room_check(const RoomInputs& a) {
    if (a.cloud.empty() == a.plan.empty()) {
        throw UsageError("sensor", "", "", "give either a reconstruction (cloud) or a plan");
    }
    if (a.plan.empty()) {
        std::string dir = a.plan_dir.empty() ? a.cloud + ".plan" : a.plan_dir;
        log::info("sensor room: planning " + a.cloud + " into " + dir);
        const plan::PlanOptions defaults;
        return plan::run_plan(a.cloud, dir, defaults);
    }
    return model::load_plan(a.plan);
}

struct RoomArgs {
    RoomInputs in;
    std::string out;
};

int run_room(const RoomArgs& a) {
    sensor::RoomResult r = room_result(a.in);
    std::printf("room %s: %s\n", r.room.c_str(), r.room_name.c_str());
    for (const auto& d : r.check.dims) {
        if (!d.compared) {
            std::printf("  %-6s  not compared\n", d.name.c_str());
            continue;
        }
        std::printf("  %-6s  model %.3f m  tape %.3f m  error %+.3f m (%+.2f %%)\n", d.name.c_str(),
                    d.modelled_m, d.tape_m, d.error_m, d.error_pct);
    }
    std::printf("  max |error| %.3f m (%.2f %%), mean |error| %.2f %%\n", r.check.max_abs_error_m,
                r.check.max_abs_error_pct, r.check.mean_abs_error_pct);
    if (!a.out.empty()) write_file_atomic(a.out, sensor::room_json(r).dump(2) + "\n");
    return 0;
}

void define_resolution(CLI::App& sub, std::vector<std::pair<CLI::App*, Action>>& actions) {
    auto re = std::make_shared<ResolutionArgs>();
    CLI::App* res =
        sub.add_subcommand("resolution", "Offsets of labelled objects from the wall in a scene");
    res->add_option("scene", re->scene, "Frames of the scene (folder, file or .bag)")->required();
    res->add_option("--regions", re->regions, "JSON of labelled regions with their offset_mm")
        ->required();
    res->add_option("--distance", re->input.distance_mm, "Wall distance (mm) if the names lack it");
    res->add_option("--png-scale", re->png_scale, "16-bit PNG values: mm, tum, sun");
    res->add_option("-o,--out", re->out_dir, "Also write resolution.md and resolution.json here");
    actions.emplace_back(res, [re] { return run_resolution(*re); });
}

void define_room(CLI::App& sub, std::vector<std::pair<CLI::App*, Action>>& actions) {
    auto ro = std::make_shared<RoomArgs>();
    CLI::App* room =
        sub.add_subcommand("room", "Room dimensions of a plan against tape measurements");
    CLI::Option* plan_option =
        room->add_option("--plan", ro->in.plan, "plan.json made from the sensor's reconstruction");
    room->add_option("--cloud", ro->in.cloud,
                     "The sensor's reconstruction of the room: plan it first")
        ->excludes(plan_option);
    room->add_option("--plan-dir", ro->in.plan_dir,
                     "Where --cloud's plan goes (default CLOUD.plan)");
    room->add_option("--width", ro->in.tape.width_m, "Tape-measured width (m)")->required();
    room->add_option("--length", ro->in.tape.length_m, "Tape-measured length (m)")->required();
    room->add_option("--height", ro->in.tape.height_m, "Tape-measured height (m)");
    room->add_option("--room", ro->in.room, "Room id or name (default: the largest)");
    room->add_option("-o,--out", ro->out,
                     "Write the errors as JSON here (for sensor analyze --room)");
    actions.emplace_back(room, [ro] { return run_room(*ro); });
}

void define_capture(CLI::App& sub, std::vector<std::pair<CLI::App*, Action>>& actions) {
    auto ca = std::make_shared<depth::CaptureOptions>();
    CLI::App* cap = sub.add_subcommand("capture", "Record Kinect v1 frames through libfreenect");
    cap->add_option("--distance", ca->distance_mm, "Tape-measured distance to the wall (mm)")
        ->required();
    cap->add_option("--frames", ca->frames, "Frames to record");
    cap->add_option("--rate", ca->rate_hz, "Frames kept per second");
    cap->add_option("--sensor", ca->sensor, "Sensor token for the file names");
    cap->add_option("--device", ca->device_index, "Device index");
    cap->add_option("--timeout", ca->timeout_s, "Give up after this many seconds (0 = auto)");
    cap->add_option("-o,--out", ca->out_dir, "Output folder")->required();
    actions.emplace_back(cap, [ca] {
        auto files = depth::capture_kinect(*ca);
        std::printf("wrote %zu frames to %s\n", files.size(), ca->out_dir.c_str());
        return 0;
    });
}

}  // namespace

sensor::RoomResult room_result(const RoomInputs& in) {
    model::FloorPlan plan = plan_for_room_check(in);
    const std::string& source = in.plan.empty() ? in.cloud : in.plan;
    const model::Room* chosen = nullptr;
    for (const auto& level : plan.levels) {
        for (const auto& room : level.rooms) {
            bool named = !in.room.empty() && (room.id == in.room || room.name == in.room);
            if (named || (in.room.empty() && (!chosen || room.area_m2 > chosen->area_m2)))
                chosen = &room;
        }
    }
    if (!chosen) {
        throw InputError(
            "sensor", source, "",
            in.room.empty() ? "the plan has no rooms" : "no room \"" + in.room + "\" in the plan");
    }
    sensor::RoomDimensions modelled{chosen->width_m, chosen->length_m, chosen->ceiling_height_m};
    sensor::RoomResult r;
    r.plan = in.plan;
    r.cloud = in.cloud;
    r.room = chosen->id;
    r.room_name = chosen->name;
    r.check = sensor::check_room(modelled, in.tape);
    return r;
}

void define_sensor_extra(CLI::App& sub, std::vector<std::pair<CLI::App*, Action>>& actions) {
    define_resolution(sub, actions);
    define_room(sub, actions);
    define_capture(sub, actions);
}

}  // namespace floorscan::app
