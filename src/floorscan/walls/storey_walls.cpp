#include "floorscan/walls/storey_walls.h"

namespace floorscan::walls {

FreeSpaceInput storey_input(const PointCloud& levelled, const cloud::Storey& storey,
                            const PlanExtent& extent) {
    return {&levelled,  storey.floor_z, storey.ceiling_low_z, storey.ceiling_high_z,
            extent.min, extent.max};
}

StoreyWalls detect_storey_walls(const PointCloud& levelled, const cloud::Storey& storey,
                                const PlanExtent& extent, const Vec3d& viewpoint,
                                const WallOptions& options, double ray_cell_m) {
    StoreyWalls out;
    const VerticalPoints points =
        vertical_points(levelled, storey.floor_z + options.min_above_floor_m, storey.ceiling_high_z,
                        options.vertical_max_nz);
    out.directions = dominant_directions(points, options);
    const FreeSpaceInput input = storey_input(levelled, storey, extent);
    out.side_free = free_space(input, options.side_cell, 1);
    const Raster horizontal = horizontal_counts(input, options.horizontal_cell_m);
    out.rays = ray_free_space(input, viewpoint, ray_cell_m, options.rays);
    FaceInput faces{&points,
                    &out.directions,
                    &out.side_free,
                    &horizontal,
                    out.rays.single_viewpoint ? &out.rays.free : nullptr,
                    storey.floor_z,
                    storey.ceiling_low_z};
    out.faces = detect_faces(faces, options, &out.directions);
    out.walls = build_walls(out.faces, storey.ceiling_z - storey.floor_z, options);
    return out;
}

}  // namespace floorscan::walls
