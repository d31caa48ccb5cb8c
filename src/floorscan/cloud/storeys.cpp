#include "floorscan/cloud/storeys.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>

#include "floorscan/core/error.h"
#include "floorscan/core/log.h"

namespace floorscan::cloud {

namespace {

constexpr double kFootprintCell = 0.25;  // m
constexpr double kPlaneReach = 0.04;     // m, points this close to a plane's height are on it
constexpr double kSideGap = 0.1, kSideDepth = 1.0;  // m, the bands above and below a plane
constexpr double kVerticalMaxNz = 0.3;
// A ceiling plane this large (m2, or this share of its floor's area) can be the storey's low
// ceiling: a bathroom's lowered ceiling is, a stair landing is not.
constexpr double kMinCeilingArea = 2.0;
constexpr double kMinCeilingCover = 0.03;
constexpr double kMinSlabOverlap = 0.3;  // of the smaller footprint
constexpr double kFloorStep = 0.5;       // m, floors this close are one storey's

struct HeightHistogram {
    double z0 = 0;
    double bin = 0.02;
    std::vector<double> counts;
};

HeightHistogram horizontal_histogram(const PointCloud& cloud, double min_nz, double bin) {
    HeightHistogram h;
    h.bin = bin;
    float zmin = std::numeric_limits<float>::infinity(), zmax = -zmin;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        if (std::abs(cloud.normals[i].z()) < min_nz) continue;
        zmin = std::min(zmin, cloud.positions[i].z());
        zmax = std::max(zmax, cloud.positions[i].z());
    }
    if (!(zmin <= zmax)) return h;
    h.z0 = zmin - 5 * bin;
    h.counts.assign(static_cast<std::size_t>((zmax - h.z0) / bin) + 11, 0.0);
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        if (std::abs(cloud.normals[i].z()) < min_nz) continue;
        h.counts[static_cast<std::size_t>((cloud.positions[i].z() - h.z0) / bin)] += 1;
    }
    return h;
}

// Peaks of the histogram (local maxima of a 5-bin box filter), with the mass within +-3 bins.
std::vector<HorizontalPlane> peaks_of(const HeightHistogram& h) {
    const int n = static_cast<int>(h.counts.size());
    std::vector<double> smooth(n, 0.0);
    for (int i = 0; i < n; ++i) {
        for (int k = -2; k <= 2; ++k) {
            if (i + k >= 0 && i + k < n) smooth[i] += h.counts[i + k];
        }
    }
    std::vector<HorizontalPlane> peaks;
    for (int i = 0; i < n; ++i) {
        bool is_max = smooth[i] > 0;
        for (int k = -4; k <= 4 && is_max; ++k) {
            int j = i + k;
            if (k == 0 || j < 0 || j >= n) continue;
            if (smooth[j] > smooth[i] || (smooth[j] == smooth[i] && j < i)) is_max = false;
        }
        if (!is_max) continue;
        HorizontalPlane p;
        double weighted = 0;
        for (int k = -3; k <= 3; ++k) {
            int j = i + k;
            if (j < 0 || j >= n) continue;
            p.mass += h.counts[j];
            weighted += h.counts[j] * (h.z0 + (j + 0.5) * h.bin);
        }
        p.z = p.mass > 0 ? weighted / p.mass : h.z0 + (i + 0.5) * h.bin;
        peaks.push_back(p);
    }
    return peaks;
}

long cell_key(const Vec3f& p) {
    const auto ix = static_cast<std::int64_t>(std::floor(p.x() / kFootprintCell));
    const auto iy = static_cast<std::int64_t>(std::floor(p.y() / kFootprintCell));
    // Unsigned: shifting a negative index is undefined.
    const auto ux = static_cast<std::uint64_t>(ix), uy = static_cast<std::uint64_t>(iy);
    return static_cast<long>((ux << 32) ^ (uy & 0xffffffffu));
}

// Each plane's footprint, area and the vertical surface above and below it.
void measure_planes(const PointCloud& cloud, double min_nz, std::vector<HorizontalPlane>& planes) {
    const std::size_t n = std::min<std::size_t>(planes.size(), 64);
    std::unordered_map<long, std::uint64_t> owners;  // cell -> planes whose footprint holds it
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        if (std::abs(cloud.normals[i].z()) < min_nz) continue;
        const float z = cloud.positions[i].z();
        for (std::size_t k = 0; k < n; ++k) {
            if (std::abs(z - planes[k].z) <= kPlaneReach)
                owners[cell_key(cloud.positions[i])] |= std::uint64_t{1} << k;
        }
    }
    for (const auto& [cell, mask] : owners) {
        for (std::size_t k = 0; k < n; ++k) {
            if (mask >> k & 1) planes[k].cells.push_back(cell);
        }
    }
    // The bands end before the next plane either way: below a floor over a thin slab lies the
    // slab, not the storey underneath.
    std::vector<double> lo(n), hi(n);
    for (std::size_t k = 0; k < n; ++k) {
        lo[k] = planes[k].z - kSideDepth;
        hi[k] = planes[k].z + kSideDepth;
        if (k > 0) lo[k] = std::max(lo[k], planes[k - 1].z + kPlaneReach);
        if (k + 1 < n) hi[k] = std::min(hi[k], planes[k + 1].z - kPlaneReach);
    }
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        if (std::abs(cloud.normals[i].z()) >= kVerticalMaxNz) continue;
        auto it = owners.find(cell_key(cloud.positions[i]));
        if (it == owners.end()) continue;
        const double z = cloud.positions[i].z();
        for (std::size_t k = 0; k < n; ++k) {
            if (!(it->second >> k & 1)) continue;
            if (z > planes[k].z + kSideGap && z < hi[k]) planes[k].above += 1;
            if (z < planes[k].z - kSideGap && z > lo[k]) planes[k].below += 1;
        }
    }
    for (std::size_t k = 0; k < planes.size(); ++k) {
        HorizontalPlane& p = planes[k];
        std::sort(p.cells.begin(), p.cells.end());
        p.area_m2 = static_cast<double>(p.cells.size()) * kFootprintCell * kFootprintCell;
        if (k >= n || p.area_m2 <= 0) continue;
        // Per m2 of footprint and m of band height.
        const double up = hi[k] - planes[k].z - kSideGap, down = planes[k].z - kSideGap - lo[k];
        p.above = up > 0.05 ? p.above / (p.area_m2 * up) : 0.0;
        p.below = down > 0.05 ? p.below / (p.area_m2 * down) : 0.0;
    }
}

double overlap_share(const HorizontalPlane& a, const HorizontalPlane& b) {
    std::vector<long> both;
    std::set_intersection(a.cells.begin(), a.cells.end(), b.cells.begin(), b.cells.end(),
                          std::back_inserter(both));
    const std::size_t smaller = std::min(a.cells.size(), b.cells.size());
    return smaller > 0 ? static_cast<double>(both.size()) / static_cast<double>(smaller) : 0.0;
}

// Heights of the horizontal points above `z_from` that lie below `z_to`, sorted.
std::vector<double> horizontal_heights(const PointCloud& cloud, double min_nz, double z_from,
                                       double z_to) {
    std::vector<double> zs;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        double z = cloud.positions[i].z();
        if (std::abs(cloud.normals[i].z()) >= min_nz && z > z_from && z < z_to) zs.push_back(z);
    }
    std::sort(zs.begin(), zs.end());
    return zs;
}

double quantile(const std::vector<double>& sorted, double q) {
    return sorted[static_cast<std::size_t>(q * static_cast<double>(sorted.size() - 1))];
}

// The index of the slab's floor-like plane that ends the storey on planes[floor], and the index
// of the slab's ceiling, or {size, size} when the storey reaches the top.
std::pair<std::size_t, std::size_t> slab_above(const std::vector<HorizontalPlane>& planes,
                                               std::size_t floor, const LevelOptions& options) {
    const double floor_z = planes[floor].z;
    for (std::size_t c = floor + 1; c < planes.size(); ++c) {
        const double h = planes[c].z - floor_z;
        if (h < options.min_storey_height || h > options.max_storey_height) continue;
        if (planes[c].floor_like()) continue;
        for (std::size_t f = c + 1; f < planes.size(); ++f) {
            const double gap = planes[f].z - planes[c].z;
            if (gap > options.max_slab_thickness) break;
            if (gap > 0.05 && planes[f].floor_like() &&
                overlap_share(planes[c], planes[f]) >= kMinSlabOverlap)
                return {f, c};
        }
    }
    return {planes.size(), planes.size()};
}

// The ceilings of a storey from its ceiling planes, or from the spread of its high horizontal
// points when they do not hold most of them (a sloped or vaulted ceiling).
bool set_ceilings(const PointCloud& cloud, const std::vector<HorizontalPlane>& planes,
                  std::size_t floor, double top, const LevelOptions& options, Storey& storey) {
    const HorizontalPlane& f = planes[floor];
    std::vector<const HorizontalPlane*> ceilings;
    double peak_mass = 0;
    for (std::size_t j = floor + 1; j < planes.size() && planes[j].z <= top; ++j) {
        if (planes[j].z - f.z < options.min_storey_height || planes[j].floor_like()) continue;
        ceilings.push_back(&planes[j]);
        peak_mass += planes[j].mass;
    }
    if (!ceilings.empty()) {
        const HorizontalPlane* largest = ceilings.front();
        for (const auto* c : ceilings) {
            if (c->area_m2 > largest->area_m2) largest = c;
        }
        storey.ceiling_z = storey.ceiling_low_z = largest->z;
        storey.ceiling_high_z = ceilings.back()->z;
        const double cover = std::max(kMinCeilingArea, kMinCeilingCover * f.area_m2);
        for (const auto* c : ceilings) {
            if (c->area_m2 >= cover) storey.ceiling_low_z = std::min(storey.ceiling_low_z, c->z);
        }
    }
    const auto zs =
        horizontal_heights(cloud, std::cos(30 * M_PI / 180), f.z + options.min_storey_height, top);
    if (zs.size() < 50 || (!ceilings.empty() && peak_mass >= options.flat_ceiling_share *
                                                                 static_cast<double>(zs.size())))
        return !ceilings.empty();
    // A sloped or vaulted ceiling makes peaks too (noise over a spread of heights), but they
    // hold little of the high horizontal surface: its quantiles bound the ceiling, so that the
    // walls under its low end still reach into the wall band.
    const bool flat = !ceilings.empty();
    storey.ceiling_low_z =
        flat ? std::min(storey.ceiling_low_z, quantile(zs, 0.05)) : quantile(zs, 0.05);
    storey.ceiling_z = quantile(zs, 0.5);
    storey.ceiling_high_z =
        flat ? std::max(storey.ceiling_high_z, quantile(zs, 0.98)) : quantile(zs, 0.98);
    return true;
}

}  // namespace

std::vector<HorizontalPlane> horizontal_planes(const PointCloud& levelled,
                                               const LevelOptions& options, bool footprints) {
    const double min_nz = std::cos(options.horizontal_tolerance_deg * M_PI / 180.0);
    auto peaks = peaks_of(horizontal_histogram(levelled, min_nz, options.bin));
    double best = 0;
    for (const auto& p : peaks) best = std::max(best, p.mass);
    std::vector<HorizontalPlane> out;
    for (const auto& p : peaks) {
        if (p.mass >= options.significant_fraction * best && p.mass >= 20) out.push_back(p);
    }
    std::sort(out.begin(), out.end(),
              [](const HorizontalPlane& a, const HorizontalPlane& b) { return a.z < b.z; });
    if (footprints) measure_planes(levelled, min_nz, out);
    return out;
}

std::vector<Storey> find_storeys(const PointCloud& cloud, const LevelOptions& options) {
    const auto planes = horizontal_planes(cloud, options, true);
    if (planes.empty()) throw ProcessingError("level", "", "", "no floor found");
    for (const auto& p : planes) {
        log::verbose(log::str("  plane at ", p.z, " m: ", p.area_m2, " m2, vertical surface ",
                              p.above, " above, ", p.below, " below",
                              p.floor_like()     ? " (floor)"
                              : p.ceiling_like() ? " (ceiling)"
                                                 : ""));
    }
    std::vector<Storey> storeys;
    std::size_t i = 0;
    while (i < planes.size()) {
        // A storey's floor: the largest floor-like plane within a step of its lowest (a sunken
        // area, the foot of a stair).
        for (std::size_t j = i + 1; j < planes.size() && planes[j].z - planes[i].z < kFloorStep;
             ++j) {
            if (planes[j].floor_like() && planes[j].area_m2 > planes[i].area_m2) i = j;
        }
        Storey storey;
        storey.floor_z = planes[i].z;
        const auto [next, slab_ceiling] = slab_above(planes, i, options);
        const double top = next < planes.size() ? planes[slab_ceiling].z + 0.01
                                                : storey.floor_z + options.max_storey_height;
        if (!set_ceilings(cloud, planes, i, top, options, storey)) {
            // Nothing horizontal above the floor: the top of the points above it.
            std::vector<double> all;
            for (const auto& p : cloud.positions) {
                if (p.z() > storey.floor_z && p.z() < top) all.push_back(p.z());
            }
            std::sort(all.begin(), all.end());
            if (all.size() < 50 || quantile(all, 0.99) - storey.floor_z < 1.2) {
                if (!storeys.empty()) break;
                throw ProcessingError("level", "", "",
                                      log::str("no ceiling or walls above the floor at z = ",
                                               storey.floor_z, " m: not an indoor scan?"));
            }
            storey.ceiling_low_z = storey.ceiling_z = storey.ceiling_high_z = quantile(all, 0.99);
        }
        storeys.push_back(storey);
        i = next;
    }
    return storeys;
}

}  // namespace floorscan::cloud
