#include "floorscan/io/mesh_sampling.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <random>

#include "floorscan/core/error.h"
#include "floorscan/core/log.h"

namespace floorscan::io {

namespace {

bool corners(const TriangleMesh& mesh, const std::array<std::uint32_t, 3>& t, Vec3d& a, Vec3d& b,
             Vec3d& c) {
    const auto n = mesh.vertices.size();
    if (t[0] >= n || t[1] >= n || t[2] >= n) return false;
    a = mesh.vertices[t[0]].cast<double>();
    b = mesh.vertices[t[1]].cast<double>();
    c = mesh.vertices[t[2]].cast<double>();
    return a.allFinite() && b.allFinite() && c.allFinite();
}

}  // namespace

void MeshSamplingOptions::validate() const {
    if (!(spacing > 0) || !std::isfinite(spacing)) {
        throw UsageError("io", "", "", "mesh sampling spacing must be positive");
    }
    if (max_samples == 0) throw UsageError("io", "", "", "mesh max_samples must be positive");
    if (!(max_widening >= 1)) throw UsageError("io", "", "", "mesh max_widening must be >= 1");
}

double mesh_area(const TriangleMesh& mesh) {
    double total = 0;
    Vec3d a, b, c;
    for (const auto& t : mesh.triangles) {
        if (corners(mesh, t, a, b, c)) total += 0.5 * (b - a).cross(c - a).norm();
    }
    return total;
}

PointCloud sample_mesh(const TriangleMesh& mesh, const MeshSamplingOptions& options) {
    options.validate();
    PointCloud out;
    double area = mesh_area(mesh);
    if (!(area > 0)) return out;
    double cell = options.spacing * options.spacing;
    double expected = area / cell;
    if (expected > static_cast<double>(options.max_samples)) {
        cell = area / static_cast<double>(options.max_samples);
        if (std::sqrt(cell) > options.max_widening * options.spacing) {
            throw InputError(
                "io", "", "",
                log::str("the mesh's surface (", area, " square units) would need ", expected,
                         " samples at spacing ", options.spacing, ", more than ",
                         options.max_widening * options.max_widening, " times the budget of ",
                         options.max_samples, ": far too large for a building (wrong units?)"));
        }
        log::warn(log::str("mesh sampling: ", static_cast<std::uint64_t>(expected),
                           " samples at spacing ", options.spacing,
                           " exceed the limit; using spacing ", std::sqrt(cell)));
        expected = static_cast<double>(options.max_samples);
    }
    const bool colors = mesh.vertex_colors.size() == mesh.vertices.size() && !mesh.vertices.empty();
    auto reserve = static_cast<std::size_t>(expected) + 1;
    out.positions.reserve(reserve);
    out.normals.reserve(reserve);
    if (colors) out.colors.reserve(reserve);

    std::mt19937_64 rng(options.seed);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    // Systematic sampling: sample k sits at cumulative area (k + shift) * cell.
    double shift = unit(rng);
    double cumulative = 0;
    double next = shift * cell;
    // R2 sequence (generalised golden ratio in two dimensions).
    constexpr double kG = 1.32471795724474602596;
    constexpr double kA1 = 1.0 / kG, kA2 = 1.0 / (kG * kG);
    Vec3d a, b, c;
    for (const auto& t : mesh.triangles) {
        if (!corners(mesh, t, a, b, c)) continue;
        Vec3d cross = (b - a).cross(c - a);
        double tri_area = 0.5 * cross.norm();
        if (!(tri_area > 0)) continue;
        cumulative += tri_area;
        if (next >= cumulative) continue;
        auto count = static_cast<std::size_t>((cumulative - next) / cell) + 1;
        next += static_cast<double>(count) * cell;
        Vec3f normal = (cross / (2.0 * tri_area)).cast<float>();
        double u0 = unit(rng), v0 = unit(rng);
        for (std::size_t k = 0; k < count; ++k) {
            double u = u0 + kA1 * static_cast<double>(k);
            double v = v0 + kA2 * static_cast<double>(k);
            u -= std::floor(u);
            v -= std::floor(v);
            // Folding the unit square onto the triangle keeps the density uniform.
            if (u + v > 1.0) {
                u = 1.0 - u;
                v = 1.0 - v;
            }
            Vec3d p = a + u * (b - a) + v * (c - a);
            out.positions.push_back(p.cast<float>());
            out.normals.push_back(normal);
            if (colors) {
                Rgb8 col{};
                for (int ch = 0; ch < 3; ++ch) {
                    double value = (1 - u - v) * mesh.vertex_colors[t[0]][ch] +
                                   u * mesh.vertex_colors[t[1]][ch] +
                                   v * mesh.vertex_colors[t[2]][ch];
                    col[ch] = static_cast<std::uint8_t>(std::lround(std::clamp(value, 0.0, 255.0)));
                }
                out.colors.push_back(col);
            }
        }
    }
    return out;
}

}  // namespace floorscan::io
