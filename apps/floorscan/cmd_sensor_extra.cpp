#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "commands.h"
#include "floorscan/core/atomic_file.h"
#include "floorscan/core/error.h"
#include "floorscan/core/log.h"
#include "floorscan/depth/capture.h"
#include "floorscan/depth/series.h"
#include "floorscan/model/floor_plan.h"
#include "floorscan/plan/pipeline.h"
#include "floorscan/sensor/analysis.h"
#include "floorscan/sensor/resolution.h"
#include "floorscan/sensor/room.h"

namespace floorscan::app {

namespace {

struct ResolutionArgs {
    std::string scene, regions, out_dir, png_scale = "mm";
    depth::InputOptions input;
};

int run_resolution(ResolutionArgs& a) {
    auto spec = sensor::read_resolution_spec(a.regions);
    a.input.read.png = depth::parse_png_scale(a.png_scale);
    if (a.input.distance_mm <= 0 && spec.wall_distance_mm > 0)
        a.input.distance_mm = spec.wall_distance_mm;
    auto reports = sensor::analyze_input(a.scene, a.input, sensor::AnalysisOptions{}, true);
    if (reports.size() != 1 || reports[0].distances.size() != 1) {
        throw UsageError("sensor", a.scene, "", "a resolution scene is one sensor at one distance");
    }
    const auto& d = reports[0].distances[0];
    auto r = sensor::measure_resolution(d.mean_image, d.width, d.height, spec);
    std::ostringstream md;
    md << "Distance resolution of " << reports[0].sensor << " (" << d.frames << " frames), wall at "
       << r.wall_depth_mm << " mm (" << (r.wall_from_region ? "wall region" : "tape distance")
       << ")\n\n"
       << "| region | true offset (mm) | measured offset (mm) | error (mm) | valid (%) |\n"
       << "|---|---|---|---|---|\n";
    nlohmann::json j;
    j["schema"] = "floorscan.sensor-resolution/1";
    j["sensor"] = reports[0].sensor;
    j["wall_depth_mm"] = r.wall_depth_mm;
    j["regions"] = nlohmann::json::array();
    char buf[256];
    for (const auto& rr : r.regions) {
        std::snprintf(buf, sizeof buf, "| %s | %.1f | %.2f | %+.2f | %.1f |\n", rr.label.c_str(),
                      rr.true_offset_mm, rr.measured_offset_mm, rr.error_mm, rr.valid_pct);
        md << buf;
        j["regions"].push_back(
            {{"label", rr.label},
             {"true_offset_mm", rr.true_offset_mm},
             {"measured_offset_mm", std::isfinite(rr.measured_offset_mm)
                                        ? nlohmann::json(rr.measured_offset_mm)
                                        : nlohmann::json()},
             {"error_mm",
              std::isfinite(rr.error_mm) ? nlohmann::json(rr.error_mm) : nlohmann::json()},
             {"valid_pct", rr.valid_pct}});
    }
    std::snprintf(buf, sizeof buf, "\nAverage |error| %.2f mm, mean error %+.2f mm\n",
                  r.mean_abs_error_mm, r.mean_error_mm);
    md << buf;
    j["mean_abs_error_mm"] = r.mean_abs_error_mm;
    j["mean_error_mm"] = r.mean_error_mm;
    std::fputs(md.str().c_str(), stdout);
    if (!a.out_dir.empty()) {
        std::filesystem::create_directories(a.out_dir);
        write_file_atomic(a.out_dir + "/resolution.md", md.str());
        write_file_atomic(a.out_dir + "/resolution.json", j.dump(2) + "\n");
    }
    return 0;
}

struct RoomArgs {
    std::string plan, cloud, plan_dir, room, out;
    sensor::RoomDimensions tape;
};

// The room-modelling check of a sensor: its reconstruction of a room, planned by the floor-plan
// pipeline (the app joins the two halves; sensor/ does not include plan/), or a plan made before.
model::FloorPlan plan_for_room_check(const RoomArgs& a) {
    if (a.cloud.empty() == a.plan.empty()) {
        throw UsageError("sensor", "", "", "give either --cloud (a reconstruction) or --plan");
    }
    if (a.plan.empty()) {
        std::string dir = a.plan_dir.empty() ? a.cloud + ".plan" : a.plan_dir;
        log::info("sensor room: planning " + a.cloud + " into " + dir);
        const plan::PlanOptions defaults;
        return plan::run_plan(a.cloud, dir, defaults);
    }
    return model::load_plan(a.plan);
}

int run_room(const RoomArgs& a) {
    model::FloorPlan plan = plan_for_room_check(a);
    const std::string& source = a.plan.empty() ? a.cloud : a.plan;
    const model::Room* chosen = nullptr;
    for (const auto& level : plan.levels) {
        for (const auto& room : level.rooms) {
            bool named = !a.room.empty() && (room.id == a.room || room.name == a.room);
            if (named || (a.room.empty() && (!chosen || room.area_m2 > chosen->area_m2)))
                chosen = &room;
        }
    }
    if (!chosen) {
        throw InputError(
            "sensor", source, "",
            a.room.empty() ? "the plan has no rooms" : "no room \"" + a.room + "\" in the plan");
    }
    sensor::RoomDimensions modelled{chosen->width_m, chosen->length_m, chosen->ceiling_height_m};
    auto c = sensor::check_room(modelled, a.tape);
    std::printf("room %s: %s\n", chosen->id.c_str(), chosen->name.c_str());
    nlohmann::json j;
    j["schema"] = "floorscan.sensor-room/1";
    j["plan"] = a.plan;
    j["cloud"] = a.cloud;
    j["room"] = chosen->id;
    for (const auto& d : c.dims) {
        if (!d.compared) {
            std::printf("  %-6s  not compared\n", d.name.c_str());
            continue;
        }
        std::printf("  %-6s  model %.3f m  tape %.3f m  error %+.3f m (%+.2f %%)\n", d.name.c_str(),
                    d.modelled_m, d.tape_m, d.error_m, d.error_pct);
        j[d.name] = {{"modelled_m", d.modelled_m},
                     {"tape_m", d.tape_m},
                     {"error_m", d.error_m},
                     {"error_pct", d.error_pct}};
    }
    std::printf("  max |error| %.3f m, mean |error| %.2f %%\n", c.max_abs_error_m,
                c.mean_abs_error_pct);
    j["max_abs_error_m"] = c.max_abs_error_m;
    j["mean_abs_error_pct"] = c.mean_abs_error_pct;
    if (!a.out.empty()) write_file_atomic(a.out, j.dump(2) + "\n");
    return 0;
}

}  // namespace

void define_sensor_extra(CLI::App& sub, std::vector<std::pair<CLI::App*, Action>>& actions) {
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

    auto ro = std::make_shared<RoomArgs>();
    CLI::App* room =
        sub.add_subcommand("room", "Room dimensions of a plan against tape measurements");
    CLI::Option* plan_option =
        room->add_option("--plan", ro->plan, "plan.json made from the sensor's reconstruction");
    room->add_option("--cloud", ro->cloud, "The sensor's reconstruction of the room: plan it first")
        ->excludes(plan_option);
    room->add_option("--plan-dir", ro->plan_dir, "Where --cloud's plan goes (default CLOUD.plan)");
    room->add_option("--width", ro->tape.width_m, "Tape-measured width (m)")->required();
    room->add_option("--length", ro->tape.length_m, "Tape-measured length (m)")->required();
    room->add_option("--height", ro->tape.height_m, "Tape-measured height (m)");
    room->add_option("--room", ro->room, "Room id or name (default: the largest)");
    room->add_option("-o,--out", ro->out, "Write the errors as JSON here");
    actions.emplace_back(room, [ro] { return run_room(*ro); });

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

}  // namespace floorscan::app
