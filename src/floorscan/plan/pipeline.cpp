#include "floorscan/plan/pipeline.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <opencv2/imgproc.hpp>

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
#include "floorscan/io/reader.h"
#include "floorscan/io/writers.h"
#include "floorscan/plan/outputs.h"
#include "floorscan/plan/png.h"
#include "floorscan/render/render.h"
#include "floorscan/rooms/openings.h"
#include "floorscan/rooms/rooms.h"
#include "floorscan/walls/faces.h"
#include "floorscan/walls/raster.h"
#include "floorscan/walls/walls.h"

namespace floorscan::plan {

namespace fs = std::filesystem;

namespace {

constexpr int kSteps = 9;

// Where the intermediate clouds and images go (empty: nowhere).
struct Debug {
    std::string dir;
    bool on() const { return !dir.empty(); }
    std::string path(const std::string& name) const { return dir + "/" + name; }
};

cv::Mat to_rgb_labels(const cv::Mat& labels, const cv::Mat& walls) {
    cv::Mat out(labels.rows, labels.cols, CV_8UC3, cv::Scalar(255, 255, 255));
    for (int r = 0; r < labels.rows; ++r) {
        for (int c = 0; c < labels.cols; ++c) {
            int k = labels.at<int>(r, c);
            auto& px = out.at<cv::Vec3b>(r, c);
            if (walls.at<std::uint8_t>(r, c)) {
                px = cv::Vec3b(0, 0, 0);
            } else if (k > 0) {
                // Distinct hues by the golden angle.
                double h = std::fmod(k * 137.508, 360.0) / 60.0;
                double x = 1 - std::abs(std::fmod(h, 2.0) - 1);
                double rgb[3] = {0, 0, 0};
                int sector = static_cast<int>(h);
                const int map[6][3] = {{0, 1, 2}, {1, 0, 2}, {2, 0, 1},
                                       {2, 1, 0}, {1, 2, 0}, {0, 2, 1}};
                rgb[map[sector][0]] = 1;
                rgb[map[sector][1]] = x;
                for (int ch = 0; ch < 3; ++ch)
                    px[ch] = static_cast<std::uint8_t>(100 + 130 * rgb[ch]);
            }
        }
    }
    return out;
}

void debug_faces_image(const Debug& debug, const std::string& name, const walls::Raster& free,
                       const std::vector<walls::Face>& faces) {
    cv::Mat img;
    cv::cvtColor(free.image / 2 + 127, img, cv::COLOR_GRAY2RGB);
    for (const auto& f : faces) {
        cv::line(img, free.pixel_of(f.start()), free.pixel_of(f.end()), cv::Scalar(200, 0, 0), 2);
        Vec2d mid = 0.5 * (f.start() + f.end());
        cv::line(img, free.pixel_of(mid), free.pixel_of(mid + 0.15 * f.normal),
                 cv::Scalar(0, 0, 200), 1);
    }
    write_png(debug.path(name), img);
}

model::FloorPlan plan_levelled(PointCloud& cloud, const PlanOptions& options, StepRunner& steps,
                               const Debug& debug) {
    model::FloorPlan plan;
    plan.points_used = cloud.size();
    log::verbose(log::str(cloud.size(), " points after downsampling and outlier removal"));
    if (cloud.size() < 100) {
        throw ProcessingError(
            "plan", "", "",
            log::str("only ", cloud.size(), " points after filtering: nothing to plan"));
    }
    steps.run("normals", [&] { cloud::estimate_normals(cloud, options.normals); });
    auto levelled = steps.run("level", [&] { return cloud::level_cloud(cloud, options.level); });
    plan.frame.rotation = levelled.levelled_from_input;
    if (debug.on()) io::write_ply(debug.path("cloud_levelled.ply"), cloud);
    log::verbose(log::str("levelled by ", levelled.tilt_deg, " deg; ", levelled.storeys.size(),
                          " storey(s)"));
    for (const auto& s : levelled.storeys) {
        log::verbose(log::str("  floor ", s.floor_z, " m, ceiling ", s.ceiling_z, " m (",
                              s.ceiling_low_z, " to ", s.ceiling_high_z, ")"));
    }

    struct StoreyWork {
        cloud::Storey storey;
        std::vector<walls::Direction> directions;
        std::vector<walls::Face> faces;
        std::vector<walls::WallFaces> walls;
        rooms::RoomSegmentation rooms;
        std::vector<model::Opening> openings;
        walls::RayFreeSpace rays;
    };
    std::vector<StoreyWork> work(levelled.storeys.size());
    const cloud::Extent2 extent = cloud::raster_extent(
        cloud, options.extent, std::min({options.walls.side_cell, options.rooms.cell, 0.05}));
    const Vec2d lo = extent.min, hi = extent.max;

    // The input's origin in the levelled frame: where a single-position scanner stood.
    const Vec3d viewpoint = levelled.levelled_from_input * (-cloud.origin);
    steps.run("walls", [&] {
        for (std::size_t k = 0; k < work.size(); ++k) {
            StoreyWork& w = work[k];
            w.storey = levelled.storeys[k];
            auto points =
                walls::vertical_points(cloud, w.storey.floor_z + 0.05, w.storey.ceiling_high_z,
                                       options.walls.vertical_max_nz);
            w.directions = walls::dominant_directions(points, options.walls);
            walls::FreeSpaceInput fin{
                &cloud, w.storey.floor_z, w.storey.ceiling_low_z, w.storey.ceiling_high_z, lo, hi};
            walls::Raster side_free = walls::free_space(fin, options.walls.side_cell, 1);
            walls::Raster horizontal = walls::horizontal_counts(fin, 0.05);
            w.rays = walls::ray_free_space(fin, viewpoint, options.rooms.cell);
            log::verbose(log::str(
                "storey ", k + 1, ": ", 100 * w.rays.blocked_share,
                " % of the rays from the origin blocked: ",
                w.rays.single_viewpoint ? "a single-position scan" : "not a single-position scan"));
            if (debug.on() && w.rays.single_viewpoint) {
                write_png(debug.path(log::str("level", k + 1, "_rays.png")), w.rays.free.image);
            }
            walls::FaceInput input{&points,
                                   &w.directions,
                                   &side_free,
                                   &horizontal,
                                   w.rays.single_viewpoint ? &w.rays.free : nullptr,
                                   w.storey.floor_z,
                                   w.storey.ceiling_low_z};
            w.faces = walls::detect_faces(input, options.walls, &w.directions);
            w.walls =
                walls::build_walls(w.faces, w.storey.ceiling_z - w.storey.floor_z, options.walls);
            if (debug.on())
                debug_faces_image(debug, log::str("level", k + 1, "_faces.png"), side_free,
                                  w.faces);
            std::string angles;
            for (const auto& d : w.directions) angles += log::str(" ", d.angle * 180 / M_PI);
            log::verbose(log::str("storey ", k + 1, ": directions (deg)", angles, "; ",
                                  w.faces.size(), " faces, ", w.walls.size(), " walls"));
        }
    });
    steps.run("rooms", [&] {
        for (std::size_t k = 0; k < work.size(); ++k) {
            StoreyWork& w = work[k];
            walls::FreeSpaceInput fin{
                &cloud, w.storey.floor_z, w.storey.ceiling_low_z, w.storey.ceiling_high_z, lo, hi};
            walls::Raster free =
                walls::free_space(fin, options.rooms.cell, options.rooms.free_close_cells);
            if (w.rays.single_viewpoint) free.image |= w.rays.free.image;
            const Vec2d viewpoint_in_plan = viewpoint.head<2>();
            w.rooms = rooms::segment_rooms(w.faces, w.directions, free, options.rooms,
                                           w.rays.single_viewpoint ? &viewpoint_in_plan : nullptr);
            auto band = walls::wall_band(w.storey.floor_z, w.storey.ceiling_low_z, options.walls);
            rooms::assign_ceilings(w.rooms, cloud, w.storey.floor_z, band.second,
                                   w.storey.ceiling_high_z + 0.2);
            if (debug.on()) {
                write_png(debug.path(log::str("level", k + 1, "_free.png")), w.rooms.free.image);
                write_png(debug.path(log::str("level", k + 1, "_rooms.png")),
                          to_rgb_labels(w.rooms.labels.image, w.rooms.walls.image));
            }
        }
    });
    steps.run("openings", [&] {
        for (auto& w : work) {
            w.openings = rooms::find_openings(w.walls, w.faces, cloud, w.storey.floor_z,
                                              w.storey.ceiling_low_z, options.openings);
        }
    });

    int number = 0;
    for (auto& w : work) {
        if (w.walls.empty() && w.rooms.rooms.empty()) continue;
        model::Level level;
        level.name = "Level " + std::to_string(++number);
        level.floor_z = w.storey.floor_z;
        level.ceiling_z = w.storey.ceiling_z;
        level.rooms = w.rooms.rooms;
        for (auto& wf : w.walls) level.walls.push_back(wf.wall);
        level.openings = w.openings;
        plan.levels.push_back(level);
    }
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
            log::str(
                walls,
                " wall(s) but no closed room: the walls do not enclose a space (a single wall, "
                "or an open or partial scan)"));
    }
    return plan;
}

}  // namespace

model::FloorPlan plan_from_cloud(PointCloud cloud, const PlanOptions& options) {
    options.validate();
    StepRunner steps(kSteps);
    PointCloud sampled =
        steps.run("downsample", [&] { return cloud::voxel_downsample(cloud, options.voxel); });
    std::uint64_t points_in = cloud.size();
    cloud = PointCloud();
    auto keep =
        steps.run("outliers", [&] { return cloud::inlier_indices(sampled, options.outliers); });
    sampled = sampled.select(keep);
    model::FloorPlan plan = plan_levelled(sampled, options, steps, Debug{});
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
    Debug debug{outputs.debug_dir()};

    StepRunner steps(kSteps);
    cloud::LoadOptions load = options.load;
    load.voxel_m = options.voxel;
    load.estimate_spacing = false;  // the plan steps do not use it
    cloud::LoadedScan scan =
        steps.run("read and downsample", [&] { return cloud::load_scan(input, load); });
    PointCloud& cloud = scan.cloud;
    if (debug.on()) io::write_ply(debug.path("cloud_downsampled.ply"), cloud);
    auto keep =
        steps.run("outliers", [&] { return cloud::inlier_indices(cloud, options.outliers); });
    if (keep.size() < 100) {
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

    steps.run("write outputs", [&] {
        if (options.render) {
            render::RenderOptions render_options;
            render_options.units = options.display_units;
            render::render_plan(plan, staging, render_options);
            exporter::DxfOptions dxf_options;
            dxf_options.units = options.display_units;
            dxf_options.local = options.local;
            exporter::write_dxf(plan, staging + "/plan.dxf", dxf_options);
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
