#pragma once

#include <cstdint>

#include "floorscan/core/point_cloud.h"

namespace floorscan::io {

struct MeshSamplingOptions {
    double spacing = 0.01;   // mean distance between samples, mesh units (m)
    std::uint64_t seed = 1;  // same seed, same samples
    // The point budget: beyond it the spacing is widened (with a warning) to fit, by at most
    // max_widening times; a mesh that would need more (a 1000 km triangle, wrong units) is
    // refused with an InputError before anything is sampled. 20 M samples with normals are
    // 480 MB, 2000 m² of surface at 1 cm.
    std::size_t max_samples = 20'000'000;
    double max_widening = 4;  // >= 1; infinity never refuses
    void validate() const;
};

// Area-weighted uniform sampling of a triangle mesh's surface: about area / spacing^2 samples in
// all. Each triangle receives its share by systematic sampling along the cumulative area (so
// the total is exact and no triangle gets more than one sample above its share), and places
// them by a randomly shifted R2 low-discrepancy sequence folded into the triangle, which
// spreads them more evenly than independent random draws. Samples carry the face normal
// (right-hand rule on the corner order) and, when the mesh has them, interpolated vertex
// colours. Degenerate and non-finite triangles are skipped.
PointCloud sample_mesh(const TriangleMesh& mesh, const MeshSamplingOptions& options = {});

// Total area of the finite, non-degenerate triangles.
double mesh_area(const TriangleMesh& mesh);

}  // namespace floorscan::io
