#include "floorscan/walls/storey_walls.h"

#include <algorithm>

#include "floorscan/cloud/spacing.h"
#include "floorscan/walls/ceiling_map.h"

namespace floorscan::walls {

double vertical_spacing(const VerticalPoints& points) {
    std::vector<Vec3f> xyz(points.xy.size());
    for (std::size_t i = 0; i < xyz.size(); ++i) {
        xyz[i] = Vec3f(static_cast<float>(points.xy[i].x()), static_cast<float>(points.xy[i].y()),
                       points.z[i]);
    }
    // Whole cells of the storey keep the spacing being measured; a few thousand queries give
    // the median to a few per cent.
    return cloud::median_spacing(xyz, 5000, 500000);
}

namespace {

// Each wall's top from the ceiling over it; walls clearly lower than the storey (knee walls under
// a sloped roof) take that height.
void set_wall_tops(std::vector<WallFaces>& walls, const CeilingMap& ceilings,
                   const cloud::Storey& storey) {
    for (auto& w : walls) {
        // No higher than the storey's highest ceiling (the noise of a flat ceiling's points).
        w.top_z =
            std::min(ceiling_along(ceilings, w.wall.start, w.wall.end), storey.ceiling_high_z);
        if (w.top_z > 0 && w.top_z < storey.ceiling_low_z - 0.3) {
            w.wall.height_m = w.top_z - storey.floor_z;
        }
    }
}

}  // namespace

FreeSpaceInput storey_input(const PointCloud& levelled, const cloud::Storey& storey,
                            const PlanExtent& extent) {
    return {&levelled,  storey.floor_z, storey.ceiling_low_z, storey.ceiling_high_z,
            extent.min, extent.max};
}

StoreyWalls detect_storey_walls(const PointCloud& levelled, const cloud::Storey& storey,
                                const PlanExtent& extent, const Vec3d& viewpoint,
                                const WallOptions& given, double ray_cell_m) {
    StoreyWalls out;
    VerticalPoints points = vertical_points(levelled, storey.floor_z + given.min_above_floor_m,
                                            storey.ceiling_high_z, given.vertical_max_nz);
    const FreeSpaceInput input = storey_input(levelled, storey, extent);
    out.rays = ray_free_space(input, viewpoint, ray_cell_m, given.rays);
    // The samples of a single-position scan thin out with range, so no one spacing describes
    // its faces: they keep the dense lengths and their own sparse-face rules (bridging over
    // their own point gaps, coverage over the bins the rays saw).
    if (given.point_spacing_m > 0) {
        out.spacing_m = given.point_spacing_m;
    } else if (!out.rays.single_viewpoint) {
        out.spacing_m = vertical_spacing(points);
    }
    const WallOptions options = given.for_spacing(out.spacing_m);
    const CeilingMap ceilings = ceiling_map(input, options.vertical_max_nz);
    set_band_heights(points, ceilings, storey.floor_z, storey.ceiling_low_z, storey.ceiling_z,
                     options);
    out.directions = dominant_directions(points, options);
    out.side_free = free_space(input, options.side_cell, options.side_close_cells);
    const Raster horizontal = horizontal_counts(input, options.horizontal_cell_m);
    FaceInput faces{&points,
                    &out.directions,
                    &out.side_free,
                    &horizontal,
                    out.rays.single_viewpoint ? &out.rays.free : nullptr,
                    storey.floor_z,
                    storey.ceiling_low_z};
    out.faces = detect_faces(faces, options, &out.directions);
    out.walls = build_walls(out.faces, storey.ceiling_z - storey.floor_z, options);
    set_wall_tops(out.walls, ceilings, storey);
    return out;
}

}  // namespace floorscan::walls
