#include "floorscan/cloud/up_modes.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numeric>

namespace floorscan::cloud {

namespace {

constexpr int kFaceCells = 24;  // cells per cube-face side: about 4 degrees at the face centre
constexpr double kReachDeg = 10;
constexpr double kMinApartDeg = 25;
constexpr double kMinShare = 0.02;

// The cube-map cell of a unit direction: face (major axis and sign), then u and v in [0, cells).
int cell_of(const Vec3f& d) {
    const Vec3f a = d.cwiseAbs();
    int axis = 0;
    if (a.y() > a.x() && a.y() >= a.z()) axis = 1;
    if (a.z() > a.x() && a.z() > a.y()) axis = 2;
    const int face = 2 * axis + (d[axis] < 0 ? 1 : 0);
    const float m = a[axis];
    const float u = d[(axis + 1) % 3] / m, v = d[(axis + 2) % 3] / m;  // in [-1, 1]
    auto index = [](float x) {
        return std::clamp(static_cast<int>((x + 1.0f) * 0.5f * kFaceCells), 0, kFaceCells - 1);
    };
    return (face * kFaceCells + index(u)) * kFaceCells + index(v);
}

// The principal axis of the normals within `reach` of `seed`, and how many there are.
std::pair<Vec3d, double> refine(const std::vector<Vec3f>& normals, Vec3d seed) {
    const double cos_reach = std::cos(kReachDeg * M_PI / 180);
    double count = 0;
    for (int pass = 0; pass < 3; ++pass) {
        Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
        count = 0;
        for (const auto& n : normals) {
            const Vec3d m = n.cast<double>();
            if (std::abs(m.dot(seed)) < cos_reach) continue;
            scatter += m * m.transpose();
            count += 1;
        }
        if (count == 0) break;
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(scatter);
        Vec3d axis = solver.eigenvectors().col(2);
        seed = axis.dot(seed) < 0 ? -axis : axis;
    }
    return {seed, count};
}

}  // namespace

std::vector<NormalMode> normal_modes(const std::vector<Vec3f>& normals_in, std::size_t max_modes) {
    std::vector<Vec3f> normals;
    normals.reserve(normals_in.size());
    for (const auto& n : normals_in) {
        const float len = n.norm();
        if (len > 0.5f && std::isfinite(len)) normals.push_back(n / len);
    }
    std::vector<NormalMode> modes;
    if (normals.empty()) return modes;
    std::vector<double> cells(std::size_t{6} * kFaceCells * kFaceCells, 0.0);
    std::vector<Vec3d> sums(cells.size(), Vec3d::Zero());
    for (const auto& n : normals) {
        for (const Vec3f& d : {n, Vec3f(-n)}) {
            const int c = cell_of(d);
            cells[static_cast<std::size_t>(c)] += 1;
            sums[static_cast<std::size_t>(c)] += d.cast<double>();
        }
    }
    std::vector<std::size_t> order(cells.size());
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](auto a, auto b) { return cells[a] > cells[b]; });
    const double total = static_cast<double>(normals.size());
    const double cos_apart = std::cos(kMinApartDeg * M_PI / 180);
    for (std::size_t c : order) {
        if (modes.size() >= max_modes || cells[c] < 0.25 * kMinShare * total) break;
        const Vec3d seed = sums[c].normalized();
        bool near = false;
        for (const auto& m : modes) near = near || std::abs(m.direction.dot(seed)) > cos_apart;
        if (near) continue;
        auto [direction, count] = refine(normals, seed);
        for (const auto& m : modes) near = near || std::abs(m.direction.dot(direction)) > cos_apart;
        if (near || count < kMinShare * total) continue;
        modes.push_back({direction, count / total});
    }
    std::sort(modes.begin(), modes.end(),
              [](const NormalMode& a, const NormalMode& b) { return a.share > b.share; });
    return modes;
}

}  // namespace floorscan::cloud
