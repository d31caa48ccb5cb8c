#include "floorscan/plan/options.h"

#include <fstream>
#include <set>
#include <sstream>

#include "floorscan/core/error.h"

namespace floorscan::plan {

namespace {

// One list per options struct of the JSON key (with its unit) of every field; the same list
// writes options.json and reads it back, so the file is the whole truth and reruns the plan.
template <typename V>
void fields(V& v, cloud::LoadOptions& o) {
    v("units", o.units);
    v("up", o.up);
    v("mesh_spacing_m", o.mesh_spacing_m);
    v("mesh_max_samples", o.mesh_max_samples);
    v("mesh_max_widening", o.mesh_max_widening);
}

template <typename V>
void fields(V& v, cloud::OutlierOptions& o) {
    v("cell_m", o.cell);
    v("min_neighbors", o.min_neighbors);
}

template <typename V>
void fields(V& v, cloud::NormalOptions& o) {
    v("radius_m", o.radius);
    v("min_neighbors", o.min_neighbors);
    v("sparse_k", o.sparse_k);
    v("lattice_k", o.lattice_k);
    v("sparse_radius_m", o.sparse_radius);
    v("share_cube_m", o.share_cube);
}

template <typename V>
void fields(V& v, cloud::LevelOptions& o) {
    v("horizontal_tolerance_deg", o.horizontal_tolerance_deg);
    v("bin_m", o.bin);
    v("significant_fraction", o.significant_fraction);
    v("max_tilt_deg", o.max_tilt_deg);
    v("min_storey_height_m", o.min_storey_height);
    v("max_storey_height_m", o.max_storey_height);
    v("max_slab_thickness_m", o.max_slab_thickness);
    v("flat_ceiling_share", o.flat_ceiling_share);
    v("usual_ceiling_min_m", o.usual_ceiling_min_m);
    v("usual_ceiling_max_m", o.usual_ceiling_max_m);
}

template <typename V>
void fields(V& v, cloud::ExtentOptions& o) {
    v("cell_m", o.cell_m);
    v("min_cell_points", o.min_cell_points);
    v("bridge_cells", o.bridge_cells);
    v("min_cluster_share", o.min_cluster_share);
    v("near_m", o.near_m);
    v("margin_m", o.margin_m);
    v("max_raster_cells", o.max_raster_cells);
}

template <typename V>
void fields(V& v, walls::RayOptions& o) {
    v("voxel_m", o.voxel);
    v("skip_near_m", o.skip_near);
    v("skip_end_m", o.skip_end);
    v("max_blocked_share", o.max_blocked_share);
    v("stop_short_m", o.stop_short);
    v("test_rays", o.test_rays);
}

template <typename V>
void fields(V& v, walls::WallOptions& o) {
    v("vertical_max_nz", o.vertical_max_nz);
    v("band_height_m", o.band_height);
    v("band_top_margin_m", o.band_top_margin);
    v("band_min_above_floor_m", o.band_min_above_floor);
    v("band_max_above_floor_m", o.band_max_above_floor_m);
    v("band_min_seen_share", o.band_min_seen_share);
    v("band_moved_seen_share", o.band_moved_seen_share);
    v("direction_bin_deg", o.direction_bin_deg);
    v("direction_tolerance_deg", o.direction_tolerance_deg);
    v("min_direction_share", o.min_direction_share);
    v("max_directions", o.max_directions);
    v("offset_bin_m", o.offset_bin);
    v("inlier_distance_m", o.inlier_distance);
    v("merge_distance_m", o.merge_distance);
    v("along_bin_m", o.along_bin);
    v("gap_bridge_m", o.gap_bridge);
    v("min_length_m", o.min_length);
    v("min_band_coverage", o.min_band_coverage);
    v("free_probe_m", o.free_probe);
    v("side_cell_m", o.side_cell);
    v("side_close_cells", o.side_close_cells);
    v("side_floor_radius_m", o.side_floor_radius_m);
    v("side_wall_radius_m", o.side_wall_radius_m);
    v("min_thickness_m", o.min_thickness);
    v("max_thickness_m", o.max_thickness);
    v("default_thickness_m", o.default_thickness);
    v("corner_join_m", o.corner_join);
    v("min_above_floor_m", o.min_above_floor_m);
    v("horizontal_cell_m", o.horizontal_cell_m);
    v("point_spacing_m", o.point_spacing_m);
    v("rays", o.rays);
}

template <typename V>
void fields(V& v, rooms::RoomOptions& o) {
    v("cell_m", o.cell);
    v("free_close_cells", o.free_close_cells);
    v("wall_extension_m", o.wall_extension);
    v("max_unseen_gap_m", o.max_unseen_gap_m);
    v("wall_pixels", o.wall_pixels);
    v("min_area_m2", o.min_area);
    v("min_wall_contact", o.min_wall_contact);
    v("min_free_share", o.min_free_share);
    v("snap_distance_m", o.snap_distance);
    v("snap_angle_deg", o.snap_angle_deg);
    v("corridor_max_width_m", o.corridor_max_width);
    v("corridor_min_aspect", o.corridor_min_aspect);
    v("open_side_reach_m", o.open_side_reach);
    v("open_side_clip_m", o.open_side_clip);
    v("min_lobe_face_m", o.min_lobe_face);
    v("lobe_fill", o.lobe_fill);
    v("ceiling_search_above_m", o.ceiling_search_above_m);
}

template <typename V>
void fields(V& v, rooms::OpeningOptions& o) {
    v("cell_m", o.cell_m);
    v("face_distance_m", o.face_distance_m);
    v("behind_margin_m", o.behind_margin_m);
    v("floor_clearance_m", o.floor_clearance_m);
    v("occluder_depth_m", o.occluder_depth_m);
    v("min_fill", o.min_fill);
    v("fill_window_m", o.fill_window_m);
    v("min_face_fill", o.min_face_fill);
    v("dense_cell_points", o.dense_cell_points);
    v("fit_margin_m", o.fit_margin_m);
    v("level_band_above_door_m", o.level_band_above_door_m);
    v("min_level_band_m", o.min_level_band_m);
    v("level_smoothing_m", o.level_smoothing_m);
    v("min_door_width_m", o.min_door_width_m);
    v("max_door_width_m", o.max_door_width_m);
    v("min_door_height_m", o.min_door_height_m);
    v("max_door_height_m", o.max_door_height_m);
    v("door_band_bottom_m", o.door_band_bottom_m);
    v("door_band_top_margin_m", o.door_band_top_margin_m);
    v("door_gap_tolerance_m", o.door_gap_tolerance_m);
    v("door_run_slack_m", o.door_run_slack_m);
    v("min_lintel_m", o.min_lintel_m);
    v("lintel_search_below_m", o.lintel_search_below_m);
    v("min_level_head_share", o.min_level_head_share);
    v("head_tolerance_m", o.head_tolerance_m);
    v("floor_band_m", o.floor_band_m);
    v("floor_front_m", o.floor_front_m);
    v("min_floor_share", o.min_floor_share);
    v("floor_bin_m", o.floor_bin_m);
    v("recess_m", o.recess_m);
    v("max_recess_m", o.max_recess_m);
    v("leaf_column_share", o.leaf_column_share);
    v("min_leaf_rows_share", o.min_leaf_rows_share);
    v("flush_rows_share", o.flush_rows_share);
    v("leaf_depth_tolerance_m", o.leaf_depth_tolerance_m);
    v("leaf_depth_tolerance_share", o.leaf_depth_tolerance_share);
    v("min_consistent_share", o.min_consistent_share);
    v("step_search_out_m", o.step_search_out_m);
    v("step_search_in_m", o.step_search_in_m);
    v("flush_near_m", o.flush_near_m);
    v("flush_far_m", o.flush_far_m);
    v("leaf_foot_bottom_m", o.leaf_foot_bottom_m);
    v("leaf_foot_top_m", o.leaf_foot_top_m);
    v("head_search_below_m", o.head_search_below_m);
    v("min_window_width_m", o.min_window_width_m);
    v("min_sill_m", o.min_sill_m);
    v("min_window_height_m", o.min_window_height_m);
    v("window_step_m", o.window_step_m);
    v("window_run_slack_m", o.window_run_slack_m);
    v("edge_search_m", o.edge_search_m);
    v("edge_inset_m", o.edge_inset_m);
    v("reveal_depth_m", o.reveal_depth_m);
    v("duplicate_share", o.duplicate_share);
}

template <typename V>
void fields(V& v, PlanOptions& o) {
    v("load", o.load);
    v("voxel_m", o.voxel);
    v("min_points", o.min_points);
    v("outliers", o.outliers);
    v("normals", o.normals);
    v("level", o.level);
    v("walls", o.walls);
    v("rooms", o.rooms);
    v("openings", o.openings);
    v("extent", o.extent);
    v("display_units", o.display_units);
    v("orientation", o.orientation);
    v("render", o.render);
    v("debug", o.debug);
    v("local", o.local);
}

struct Writer {
    nlohmann::json& out;
    template <typename T>
    void operator()(const char* key, T& value) {
        if constexpr (std::is_class_v<T> && !std::is_same_v<T, std::string>) {
            nlohmann::json nested = nlohmann::json::object();
            Writer inner{nested};
            fields(inner, value);
            out[key] = nested;
        } else {
            out[key] = value;
        }
    }
};

struct Reader {
    const nlohmann::json& in;
    std::string path;    // where in the file, for messages ("walls.rays")
    std::string source;  // the file
    template <typename T>
    void operator()(const char* key, T& value) {
        auto it = in.find(key);
        if (it == in.end()) return;  // absent: the default
        const std::string where = path.empty() ? key : path + "." + key;
        if constexpr (std::is_class_v<T> && !std::is_same_v<T, std::string>) {
            if (!it->is_object()) bad(where, "an object");
            read_object(*it, value, where, source);
        } else {
            try {
                value = it->template get<T>();
            } catch (const nlohmann::json::exception&) {
                bad(where, std::is_same_v<T, std::string> ? "a string"
                           : std::is_same_v<T, bool>      ? "true or false"
                                                          : "a number in range");
            }
        }
    }
    [[noreturn]] void bad(const std::string& where, const char* expected) const {
        throw InputError("plan", source, where, std::string("expected ") + expected);
    }
    template <typename T>
    static void read_object(const nlohmann::json& in, T& value, const std::string& path,
                            const std::string& source) {
        std::set<std::string> known;
        auto collect = [&](const char* key, auto&) { known.insert(key); };
        fields(collect, value);
        for (const auto& item : in.items()) {
            if (!known.count(item.key())) {
                throw InputError("plan", source,
                                 path.empty() ? item.key() : path + "." + item.key(),
                                 "unknown option");
            }
        }
        Reader reader{in, path, source};
        fields(reader, value);
    }
};

}  // namespace

void PlanOptions::validate() const {
    load.validate();
    if (!(voxel > 0 && voxel <= 0.1))
        throw UsageError("plan", "", "", "voxel must be in (0, 0.1] m");
    if (min_points < 10) throw UsageError("plan", "", "", "min_points must be >= 10");
    outliers.validate();
    normals.validate();
    level.validate();
    walls.validate();
    rooms.validate();
    openings.validate();
    extent.validate();
    if (display_units != "m" && display_units != "cm") {
        throw UsageError("plan", "", "", "display units must be m or cm");
    }
    if (orientation != "building" && orientation != "scan") {
        throw UsageError("plan", "", "", "orientation must be building or scan");
    }
}

nlohmann::json to_json(const PlanOptions& options) {
    nlohmann::json out = nlohmann::json::object();
    Writer writer{out};
    PlanOptions copy = options;
    fields(writer, copy);
    return out;
}

PlanOptions options_from_json(const nlohmann::json& json, const std::string& source) {
    if (!json.is_object()) throw InputError("plan", source, "", "options must be a JSON object");
    PlanOptions options;
    Reader::read_object(json, options, "", source);
    return options;
}

PlanOptions load_options(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError("plan", path, "", "cannot open the options file");
    std::stringstream text;
    text << in.rdbuf();
    nlohmann::json json = nlohmann::json::parse(text.str(), nullptr, false);
    if (json.is_discarded()) throw InputError("plan", path, "", "not valid JSON");
    return options_from_json(json, path);
}

}  // namespace floorscan::plan
