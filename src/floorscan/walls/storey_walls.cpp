#include "floorscan/walls/storey_walls.h"

#include <algorithm>
#include <cmath>
#include <tuple>

#include "floorscan/cloud/spacing.h"
#include "floorscan/walls/ceiling_map.h"

namespace floorscan::walls {

double sample_spacing(const std::vector<Vec3f>& points) {
    // Whole cells of the storey keep the spacing being measured; a few thousand queries give
    // the median to a few per cent. What the scales need is the surface each sample covers:
    // irregular samples (a moving sensor's frames) lie about half of that from their nearest
    // neighbour, while a wall two voxels thick has more samples per area than its voxel pitch
    // says; the larger of the two measures holds for both.
    return std::max(cloud::median_spacing(points, 5000, 500000),
                    cloud::surface_spacing(points, 8, 5000, 500000));
}

std::vector<Vec3f> band_points(const VerticalPoints& points, double z_lo, double z_hi) {
    std::vector<Vec3f> xyz;
    for (std::size_t i = 0; i < points.xy.size(); ++i) {
        if (points.z[i] < z_lo || points.z[i] > z_hi) continue;
        xyz.emplace_back(static_cast<float>(points.xy[i].x()), static_cast<float>(points.xy[i].y()),
                         points.z[i]);
    }
    return xyz;
}

std::vector<Vec3f> horizontal_points(const FreeSpaceInput& input) {
    std::vector<Vec3f> xyz;
    for (std::size_t i = 0; i < input.cloud->size(); ++i) {
        if (is_floor_or_ceiling(input, i)) xyz.push_back(input.cloud->positions[i]);
    }
    return xyz;
}

Raster side_image(const VerticalPoints& points, const FreeSpaceInput& input,
                  const WallOptions& options) {
    if (!(options.side_floor_radius_m > 0)) {
        return free_space(input, options.side_cell, options.side_close_cells);
    }
    const auto band = wall_band(input.floor_z, input.ceiling_low_z, options);
    std::vector<Vec2d> wall_xy;
    for (std::size_t i = 0; i < points.xy.size(); ++i) {
        if (points.z[i] >= band.first && points.z[i] <= band.second)
            wall_xy.push_back(points.xy[i]);
    }
    return sparse_free_space(input, options.side_cell, options.side_floor_radius_m, wall_xy,
                             options.side_wall_radius_m);
}

SampleSpacing storey_spacing(const VerticalPoints& points, const FreeSpaceInput& input,
                             const WallOptions& options) {
    const auto band = wall_band(input.floor_z, input.ceiling_low_z, options);
    const std::vector<Vec3f> in_band = band_points(points, band.first, band.second);
    SampleSpacing out;
    out.pitch_m = cloud::median_spacing(in_band, 5000, 500000);
    out.band_m = std::max(out.pitch_m, cloud::surface_spacing(in_band, 8, 5000, 500000));
    out.horizontal_m = sample_spacing(horizontal_points(input));
    return out;
}

double seen_band_low(const VerticalPoints& points, double floor_z, double ceiling_low_z,
                     const WallOptions& options) {
    constexpr double kBinM = 0.1;
    const auto band = wall_band(floor_z, ceiling_low_z, options);
    const double lowest = floor_z + options.band_min_above_floor;
    const int bins = static_cast<int>((band.second - lowest) / kBinM);
    const int window =
        std::max(1, static_cast<int>(std::lround((band.second - band.first) / kBinM)));
    if (bins <= window) return band.first;  // no room to reach down
    const double base = band.second - bins * kBinM;
    std::vector<double> count(static_cast<std::size_t>(bins), 0.0);
    for (float z : points.band_z) {
        const int b = static_cast<int>(std::floor((z - base) / kBinM));
        if (b >= 0 && b < bins) count[static_cast<std::size_t>(b)] += 1;
    }
    // Points per bin of the window whose top bin ends at bin `top`.
    auto seen = [&](int top) {
        double sum = 0;
        for (int b = top - window; b < top; ++b) sum += count[static_cast<std::size_t>(b)];
        return sum / window;
    };
    double best = 0;
    for (int top = window; top <= bins; ++top) best = std::max(best, seen(top));
    if (!(best > 0) || seen(bins) >= options.band_min_seen_share * best) return band.first;
    int top = bins;
    while (top > window && seen(top) < options.band_moved_seen_share * best) --top;
    return base + (top - window) * kBinM;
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

// The options with the wall band reaching down to where the walls were seen (seen_band_low), the
// points' band heights set for it, and the band recorded in `out`.
WallOptions seen_band(VerticalPoints& points, const CeilingMap& ceilings,
                      const cloud::Storey& storey, const WallOptions& given, StoreyWalls& out) {
    set_band_heights(points, ceilings, storey.floor_z, storey.ceiling_low_z, storey.ceiling_z,
                     given);
    WallOptions banded = given;
    const double low = seen_band_low(points, storey.floor_z, storey.ceiling_low_z, given);
    const auto band = wall_band(storey.floor_z, storey.ceiling_low_z, given);
    if (low < band.first - 1e-9) {
        banded.band_height = band.second - low;
        set_band_heights(points, ceilings, storey.floor_z, storey.ceiling_low_z, storey.ceiling_z,
                         banded);
        out.band_moved = true;
    }
    std::tie(out.band_low_z, out.band_high_z) =
        wall_band(storey.floor_z, storey.ceiling_low_z, banded);
    return banded;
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
    // Each scale follows the points it is measured on: the band's for the faces' coverage, the
    // floor's and ceiling's for the free-space image (a sensor that sees the upper walls
    // obliquely samples them several times more sparsely than the floor).
    const CeilingMap ceilings = ceiling_map(input, given.vertical_max_nz);
    const WallOptions banded = seen_band(points, ceilings, storey, given, out);
    if (banded.point_spacing_m > 0) {
        const double h = banded.point_spacing_m;
        out.spacing = {h, h, h};
    } else if (!out.rays.single_viewpoint) {
        out.spacing = storey_spacing(points, input, banded);
    }
    const WallOptions options = banded.for_spacing(out.spacing);
    out.directions = dominant_directions(points, options);
    out.side_free = side_image(points, input, options);
    const Raster horizontal = horizontal_counts(input, options.horizontal_cell_m);
    const Raster floor = horizontal_counts(input, options.horizontal_cell_m, true);
    FaceInput faces{&points,        &out.directions,
                    &out.side_free, &horizontal,
                    &floor,         out.rays.single_viewpoint ? &out.rays.free : nullptr,
                    storey.floor_z, storey.ceiling_low_z};
    out.faces = detect_faces(faces, options, &out.directions);
    out.walls = build_walls(out.faces, storey.ceiling_z - storey.floor_z, options);
    set_wall_tops(out.walls, ceilings, storey);
    return out;
}

}  // namespace floorscan::walls
