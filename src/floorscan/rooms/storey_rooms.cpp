#include "floorscan/rooms/storey_rooms.h"

namespace floorscan::rooms {

RoomSegmentation segment_storey(const PointCloud& levelled, const cloud::Storey& storey,
                                const walls::PlanExtent& extent, const walls::StoreyWalls& walls,
                                const Vec3d& viewpoint, const RoomOptions& given,
                                const walls::WallOptions& wall_options) {
    const RoomOptions options = given.for_spacing(walls.spacing);
    const walls::FreeSpaceInput input = walls::storey_input(levelled, storey, extent);
    walls::Raster free = walls::free_space(input, options.cell, options.free_close_cells);
    if (walls.rays.single_viewpoint) free.image |= walls.rays.free.image;
    const Vec2d viewpoint_in_plan = viewpoint.head<2>();
    RoomSegmentation out =
        segment_rooms(walls.faces, walls.directions, free, options,
                      walls.rays.single_viewpoint ? &viewpoint_in_plan : nullptr);
    const auto band = walls::wall_band(storey.floor_z, storey.ceiling_low_z, wall_options);
    assign_ceilings(out, levelled, storey.floor_z, band.second,
                    storey.ceiling_high_z + options.ceiling_search_above_m);
    return out;
}

}  // namespace floorscan::rooms
