#include "floorscan/plan/pipeline.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "floorscan/cloud/extent.h"
#include "floorscan/cloud/level.h"
#include "floorscan/cloud/load.h"
#include "floorscan/cloud/normals.h"
#include "floorscan/cloud/outliers.h"
#include "floorscan/cloud/units.h"
#include "floorscan/cloud/voxel.h"
#include "floorscan/core/atomic_file.h"
#include "floorscan/core/error.h"
#include "floorscan/core/log.h"
#include "floorscan/core/timing.h"
#include "floorscan/export/dxf.h"
#include "floorscan/export/ifc.h"
#include "floorscan/io/reader.h"
#include "floorscan/io/writers.h"
#include "floorscan/model/drawing_frame.h"
#include "floorscan/plan/debug.h"
#include "floorscan/plan/outputs.h"
#include "floorscan/render/layout.h"
#include "floorscan/render/render.h"
#include "floorscan/render/underlay.h"
#include "floorscan/rooms/openings.h"
#include "floorscan/rooms/storey_rooms.h"
#include "floorscan/walls/storey_walls.h"

namespace floorscan::plan {

namespace {

// The numbered steps of docs/plan-algorithm.md, in order; `-v` logs them as "[i/n] name".
enum Step { kRead, kOutliers, kNormals, kLevel, kWalls, kRooms, kOpenings, kOutputs, kStepCount };
constexpr const char* kStepNames[kStepCount] = {
    "read and downsample", "outliers", "normals", "level", "walls", "rooms", "openings",
    "write outputs"};

template <typename F>
auto run_step(StepRunner& steps, Step step, F&& f) {
    return steps.run(kStepNames[step], std::forward<F>(f));
}

// What the steps after levelling find on one storey.
struct StoreyResult {
    cloud::Storey storey;
    walls::StoreyWalls walls;
    rooms::RoomSegmentation rooms;
    std::vector<model::Opening> openings;
};

void require_points(const PointCloud& cloud, const PlanOptions& options) {
    log::verbose(log::str(cloud.size(), " points after downsampling and outlier removal"));
    if (cloud.size() < options.min_points) {
        throw ProcessingError(
            "plan", "", "",
            log::str("only ", cloud.size(), " points after filtering: nothing to plan"));
    }
}

void report_levels(const cloud::LevelResult& levelled, const cloud::LevelOptions& options) {
    log::verbose(log::str("levelled by ", levelled.tilt_deg, " deg; ", levelled.storeys.size(),
                          " storey(s)"));
    for (std::size_t k = 0; k < levelled.storeys.size(); ++k) {
        const auto& s = levelled.storeys[k];
        log::verbose(log::str("  floor ", s.floor_z, " m, ceiling ", s.ceiling_z, " m (",
                              s.ceiling_low_z, " to ", s.ceiling_high_z, ")"));
        if (auto why = cloud::unusual_ceiling(s, options); !why.empty()) {
            log::warn(log::str("storey ", k + 1, " (floor at ", s.floor_z, " m): ", why));
        }
    }
}

void log_walls(std::size_t k, const walls::StoreyWalls& w) {
    log::verbose(log::str(
        "storey ", k + 1, ": ", 100 * w.rays.blocked_share,
        " % of the rays from the origin blocked: ",
        w.rays.single_viewpoint ? "a single-position scan" : "not a single-position scan"));
    if (w.spacing.band_m > 0) {
        log::verbose(log::str("storey ", k + 1, ": wall band points ", 100 * w.spacing.band_m,
                              " cm apart (pitch ", 100 * w.spacing.pitch_m,
                              " cm), floor and ceiling points ", 100 * w.spacing.horizontal_m,
                              " cm apart"));
    }
    if (w.band_moved) {
        log::verbose(log::str("storey ", k + 1, ": wall band extended down: ", w.band_low_z, " to ",
                              w.band_high_z, " m, where the walls were seen"));
    }
    std::string angles;
    for (const auto& d : w.directions) angles += log::str(" ", d.angle * 180 / M_PI);
    log::verbose(log::str("storey ", k + 1, ": directions (deg)", angles, "; ", w.faces.size(),
                          " faces, ", w.walls.size(), " walls"));
}

// What the plan's rasters cover: the scan's dense core (far strays left out), capped in size.
walls::PlanExtent extent_of(const PointCloud& levelled, const PlanOptions& options) {
    const cloud::Extent2 extent = cloud::raster_extent(
        levelled, options.extent, std::min({options.walls.side_cell, options.rooms.cell, 0.05}));
    return {extent.min, extent.max};
}

// The levels of the plan: storeys with walls or rooms, numbered from the lowest.
model::FloorPlan assemble_plan(std::vector<StoreyResult>& storeys) {
    model::FloorPlan plan;
    int number = 0;
    for (auto& s : storeys) {
        if (s.walls.walls.empty() && s.rooms.rooms.empty()) continue;
        model::Level level;
        level.name = "Level " + std::to_string(++number);
        level.floor_z = s.storey.floor_z;
        level.ceiling_z = s.storey.ceiling_z;
        level.rooms = s.rooms.rooms;
        for (auto& wf : s.walls.walls) level.walls.push_back(wf.wall);
        level.openings = s.openings;
        plan.levels.push_back(level);
    }
    return plan;
}

void require_rooms(const model::FloorPlan& plan) {
    std::size_t walls = 0, rooms = 0;
    for (const auto& level : plan.levels) {
        walls += level.walls.size();
        rooms += level.rooms.size();
    }
    if (walls == 0) {
        throw ProcessingError("plan", "", "",
                              "no walls found: not an indoor scan, or walls too sparse");
    }
    if (rooms == 0) {
        throw ProcessingError(
            "plan", "", "",
            log::str(walls,
                     " wall(s) but no closed room: the walls do not enclose a space (a single "
                     "wall, or an open or partial scan)"));
    }
}

// Steps 3 to 7 on a cloud that is downsampled and free of outliers.
model::FloorPlan plan_levelled(PointCloud& cloud, const PlanOptions& options, StepRunner& steps,
                               const DebugSink& debug) {
    require_points(cloud, options);
    run_step(steps, kNormals, [&] { cloud::estimate_normals(cloud, options.normals); });
    const auto levelled =
        run_step(steps, kLevel, [&] { return cloud::level_cloud(cloud, options.level); });
    debug.cloud("cloud_levelled.ply", cloud);
    report_levels(levelled, options.level);

    const walls::PlanExtent extent = extent_of(cloud, options);
    // The input's origin in the levelled frame: where a single-position scanner stood.
    const Vec3d viewpoint = levelled.levelled_from_input * (-cloud.origin);
    std::vector<StoreyResult> storeys(levelled.storeys.size());
    for (std::size_t k = 0; k < storeys.size(); ++k) storeys[k].storey = levelled.storeys[k];

    run_step(steps, kWalls, [&] {
        for (std::size_t k = 0; k < storeys.size(); ++k) {
            storeys[k].walls = walls::detect_storey_walls(
                cloud, storeys[k].storey, extent, viewpoint, options.walls, options.rooms.cell);
            log_walls(k, storeys[k].walls);
            debug.storey_walls(k, storeys[k].walls);
        }
    });
    run_step(steps, kRooms, [&] {
        for (std::size_t k = 0; k < storeys.size(); ++k) {
            storeys[k].rooms =
                rooms::segment_storey(cloud, storeys[k].storey, extent, storeys[k].walls, viewpoint,
                                      options.rooms, options.walls);
            debug.storey_rooms(k, storeys[k].rooms);
        }
    });
    run_step(steps, kOpenings, [&] {
        for (auto& s : storeys) {
            s.openings = rooms::find_openings(s.walls.walls, s.walls.faces, cloud, s.storey.floor_z,
                                              s.storey.ceiling_low_z,
                                              options.openings.for_spacing(s.walls.spacing));
        }
    });

    model::FloorPlan plan = assemble_plan(storeys);
    require_rooms(plan);
    plan.frame.rotation = levelled.levelled_from_input;
    plan.points_used = cloud.size();
    return plan;
}

}  // namespace

model::FloorPlan plan_from_cloud(PointCloud cloud, const PlanOptions& options) {
    options.validate();
    StepRunner steps(kStepCount);
    PointCloud sampled =
        run_step(steps, kRead, [&] { return cloud::voxel_downsample(cloud, options.voxel); });
    std::uint64_t points_in = cloud.size();
    cloud = PointCloud();
    auto keep = run_step(steps, kOutliers,
                         [&] { return cloud::inlier_indices(sampled, options.outliers); });
    sampled = sampled.select(keep);
    model::FloorPlan plan = plan_levelled(sampled, options, steps, DebugSink{});
    plan.frame.origin_in_input = sampled.origin;  // positions are relative to it
    plan.points_in = points_in;
    plan.seconds = steps.seconds();
    return plan;
}

model::FloorPlan run_plan(const std::string& input, const std::string& out_dir,
                          const PlanOptions& options) {
    options.validate();
    Stopwatch total;
    io::check_input_file(input);  // before OUTDIR is made: a bad input leaves nothing behind
    OutputSet outputs(out_dir, options.debug);
    const std::string& staging = outputs.staging();
    const DebugSink debug(outputs.debug_dir());

    StepRunner steps(kStepCount);
    cloud::LoadOptions load = options.load;
    load.voxel_m = options.voxel;
    load.estimate_spacing = false;  // the plan steps do not use it
    cloud::LoadedScan scan = run_step(steps, kRead, [&] { return cloud::load_scan(input, load); });
    PointCloud& cloud = scan.cloud;
    debug.cloud("cloud_downsampled.ply", cloud);
    auto keep =
        run_step(steps, kOutliers, [&] { return cloud::inlier_indices(cloud, options.outliers); });
    if (keep.size() < options.min_points) {
        throw ProcessingError("plan", input, "",
                              log::str("only ", keep.size(), " of ", cloud.size(),
                                       " points left after downsampling and outlier removal: "
                                       "nothing to plan",
                                       cloud::units_hint(cloud, scan.units)));
    }
    cloud = cloud.select(keep);

    model::FloorPlan plan;
    try {
        plan = plan_levelled(cloud, options, steps, debug);
    } catch (const ProcessingError& e) {
        // The debug files show why no plan came out; the earlier plan outputs stay.
        outputs.publish_debug_only();
        throw ProcessingError(e.stage(), input, e.position(), e.detail());
    }
    plan.frame.rotation = plan.frame.rotation * scan.up_rotation * scan.handedness;
    plan.frame.scale_to_m = scan.scale_to_m;
    plan.frame.origin_in_input = scan.origin_in_input;
    plan.points_in = scan.info.points;
    plan.input = {{"path", input},
                  {"format", io::format_name(scan.info.format)},
                  {"points", scan.info.points},
                  {"units", scan.units},
                  {"units_evidence", scan.units_evidence},
                  {"up_axis", scan.up_axis},
                  {"up_evidence", scan.up_evidence}};

    run_step(steps, kOutputs, [&] {
        model::set_drawing_rotations(plan, options.orientation);
        if (options.render) {
            render::RenderOptions render_options;
            render_options.units = options.display_units;
            const render::PlanDrawing drawing = render::lay_out_plan(plan, render_options);
            const render::ScanUnderlay underlay =
                render::scan_underlay(cloud, render::storey_heights(plan));
            render::write_drawings(drawing, plan, staging, render_options, &underlay);
            exporter::DxfOptions dxf_options;
            dxf_options.units = options.display_units;
            dxf_options.local = options.local;
            exporter::write_dxf(drawing, staging + "/plan.dxf", dxf_options);
            exporter::write_ifc(plan, staging + "/plan.ifc");
        }
        write_file_atomic(staging + "/options.json", to_json(options).dump(2) + "\n");
    });
    plan.seconds = steps.seconds();
    plan.seconds.emplace_back("total", total.seconds());
    model::save_plan(plan, staging + "/plan.json");

    outputs.publish();
    return plan;
}

}  // namespace floorscan::plan
