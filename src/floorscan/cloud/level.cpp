#include "floorscan/cloud/level.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "floorscan/cloud/storeys.h"
#include "floorscan/core/error.h"
#include "floorscan/core/log.h"

namespace floorscan::cloud {

void LevelOptions::validate() const {
    auto bad = [](const char* what) { throw UsageError("level", "", "", what); };
    if (!(horizontal_tolerance_deg > 0 && horizontal_tolerance_deg < 45)) {
        bad("horizontal_tolerance_deg must be in (0, 45)");
    }
    if (!(bin > 0 && bin <= 0.2)) bad("bin must be in (0, 0.2] m");
    if (!(significant_fraction > 0 && significant_fraction < 1))
        bad("significant_fraction must be in (0, 1)");
    if (!(max_tilt_deg >= 0 && max_tilt_deg < 30)) bad("max_tilt_deg must be in [0, 30)");
    if (!(min_storey_height > 0.5 && max_storey_height > min_storey_height)) {
        bad("need 0.5 < min_storey_height < max_storey_height");
    }
    if (!(max_slab_thickness > 0)) bad("max_slab_thickness must be > 0");
    if (!(flat_ceiling_share > 0 && flat_ceiling_share <= 1))
        bad("flat_ceiling_share must be in (0, 1]");
    if (!(usual_ceiling_min_m > 0 && usual_ceiling_max_m > usual_ceiling_min_m)) {
        bad("need 0 < usual_ceiling_min_m < usual_ceiling_max_m");
    }
}

std::string unusual_ceiling(const Storey& storey, const LevelOptions& options) {
    const double height = storey.ceiling_z - storey.floor_z;
    if (height >= options.usual_ceiling_min_m && height <= options.usual_ceiling_max_m) return "";
    char text[200];
    std::snprintf(text, sizeof text,
                  "the ceiling is %.2f m above the floor, outside the usual %.1f-%.1f m of rooms: "
                  "%s",
                  height, options.usual_ceiling_min_m, options.usual_ceiling_max_m,
                  height < options.usual_ceiling_min_m
                      ? "check that the floor and ceiling are not furniture tops, or a loft"
                      : "a hall or a double-height space, or check that no floor or ceiling was "
                        "missed");
    return text;
}

namespace {

void rotate_cloud(PointCloud& cloud, const Eigen::Matrix3f& rotation) {
    for (auto& p : cloud.positions) p = rotation * p;
    for (auto& n : cloud.normals) n = rotation * n;
}

}  // namespace

LevelResult level_cloud(PointCloud& cloud, const LevelOptions& options) {
    options.validate();
    if (!cloud.has_normals()) throw ProcessingError("level", "", "", "normals are required");
    LevelResult result;
    const double min_nz = std::cos(options.horizontal_tolerance_deg * M_PI / 180.0);

    // The floor plane: least squares on the horizontal points near the lowest significant peak,
    // twice, so that the second pass sees a band no longer smeared by the tilt.
    for (int pass = 0; pass < 2; ++pass) {
        auto peaks = horizontal_planes(cloud, options, false);
        if (peaks.empty()) {
            throw ProcessingError("level", "", "", "no horizontal surface (floor) in the scan");
        }
        double floor_z = peaks.front().z;
        double band = pass == 0 ? 0.08 : 0.04;
        Eigen::Vector3d sum = Eigen::Vector3d::Zero();
        Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
        std::size_t count = 0;
        for (std::size_t i = 0; i < cloud.size(); ++i) {
            const Vec3f& p = cloud.positions[i];
            if (std::abs(cloud.normals[i].z()) < min_nz || std::abs(p.z() - floor_z) > band)
                continue;
            Eigen::Vector3d q = p.cast<double>();
            sum += q;
            outer += q * q.transpose();
            ++count;
        }
        if (count < 50) break;
        Eigen::Vector3d mean = sum / static_cast<double>(count);
        Eigen::Matrix3d cov = outer / static_cast<double>(count) - mean * mean.transpose();
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(cov);
        Eigen::Vector3d normal = solver.eigenvectors().col(0);
        if (normal.z() < 0) normal = -normal;
        double tilt = std::acos(std::clamp(normal.z(), -1.0, 1.0)) * 180.0 / M_PI;
        if (tilt > options.max_tilt_deg || tilt < 0.01) break;
        Eigen::Matrix3d rotation =
            Eigen::Quaterniond::FromTwoVectors(normal, Eigen::Vector3d::UnitZ()).toRotationMatrix();
        rotate_cloud(cloud, rotation.cast<float>());
        result.levelled_from_input = rotation * result.levelled_from_input;
        result.tilt_deg += tilt;
    }

    result.storeys = find_storeys(cloud, options);
    return result;
}

}  // namespace floorscan::cloud
