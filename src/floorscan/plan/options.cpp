#include "floorscan/plan/options.h"

#include "floorscan/core/error.h"

namespace floorscan::cloud {
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(LoadOptions, units, up, mesh_spacing_m)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(OutlierOptions, cell, min_neighbors)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(NormalOptions, radius, min_neighbors, sparse_k, sparse_radius)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(LevelOptions, horizontal_tolerance_deg, bin,
                                   significant_fraction, max_tilt_deg, min_storey_height,
                                   max_storey_height, max_slab_thickness, flat_ceiling_share)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(ExtentOptions, cell_m, min_cell_points, bridge_cells,
                                   min_cluster_share, near_m, margin_m, max_raster_cells)
}  // namespace floorscan::cloud

namespace floorscan::walls {
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(WallOptions, vertical_max_nz, band_height, band_top_margin,
                                   band_min_above_floor, direction_bin_deg, direction_tolerance_deg,
                                   min_direction_share, max_directions, offset_bin, inlier_distance,
                                   merge_distance, along_bin, gap_bridge, min_length,
                                   min_band_coverage, free_probe, side_cell, min_thickness,
                                   max_thickness, default_thickness, corner_join)
}  // namespace floorscan::walls

namespace floorscan::rooms {
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(RoomOptions, cell, free_close_cells, wall_extension, wall_pixels,
                                   min_area, min_wall_contact, min_free_share, snap_distance,
                                   snap_angle_deg, corridor_max_width, corridor_min_aspect,
                                   open_side_reach, open_side_clip, min_lobe_face, lobe_fill)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(OpeningOptions, cell, face_distance, min_door_width,
                                   max_door_width, min_door_height, max_door_height,
                                   min_window_width, min_sill, occluder_depth, recess, max_recess,
                                   min_fill)
}  // namespace floorscan::rooms

namespace floorscan::plan {

void PlanOptions::validate() const {
    load.validate();
    if (!(voxel > 0 && voxel <= 0.1))
        throw UsageError("plan", "", "", "voxel must be in (0, 0.1] m");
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
}

nlohmann::json to_json(const PlanOptions& options) {
    return {{"load", options.load},         {"voxel_m", options.voxel},
            {"outliers", options.outliers}, {"normals", options.normals},
            {"level", options.level},       {"walls", options.walls},
            {"rooms", options.rooms},       {"openings", options.openings},
            {"extent", options.extent},     {"display_units", options.display_units},
            {"render", options.render},     {"debug", options.debug},
            {"local", options.local}};
}

}  // namespace floorscan::plan
