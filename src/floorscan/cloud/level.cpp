#include "floorscan/cloud/level.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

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
}

namespace {

struct Peak {
    double z = 0;
    double mass = 0;
};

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
std::vector<Peak> peaks_of(const HeightHistogram& h) {
    const int n = static_cast<int>(h.counts.size());
    std::vector<double> smooth(n, 0.0);
    for (int i = 0; i < n; ++i) {
        for (int k = -2; k <= 2; ++k) {
            if (i + k >= 0 && i + k < n) smooth[i] += h.counts[i + k];
        }
    }
    std::vector<Peak> peaks;
    for (int i = 0; i < n; ++i) {
        bool is_max = smooth[i] > 0;
        for (int k = -4; k <= 4 && is_max; ++k) {
            int j = i + k;
            if (k == 0 || j < 0 || j >= n) continue;
            if (smooth[j] > smooth[i] || (smooth[j] == smooth[i] && j < i)) is_max = false;
        }
        if (!is_max) continue;
        Peak p;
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

std::vector<Peak> significant_peaks(const PointCloud& cloud, const LevelOptions& options) {
    double min_nz = std::cos(options.horizontal_tolerance_deg * M_PI / 180.0);
    auto peaks = peaks_of(horizontal_histogram(cloud, min_nz, options.bin));
    double best = 0;
    for (const auto& p : peaks) best = std::max(best, p.mass);
    std::vector<Peak> out;
    for (const auto& p : peaks) {
        if (p.mass >= options.significant_fraction * best && p.mass >= 20) out.push_back(p);
    }
    std::sort(out.begin(), out.end(), [](const Peak& a, const Peak& b) { return a.z < b.z; });
    return out;
}

void rotate_cloud(PointCloud& cloud, const Eigen::Matrix3f& rotation) {
    for (auto& p : cloud.positions) p = rotation * p;
    for (auto& n : cloud.normals) n = rotation * n;
}

// Heights of horizontal points above `z_from` that lie below `z_to`, sorted.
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
    return sorted[static_cast<std::size_t>(q * (sorted.size() - 1))];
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
        auto peaks = significant_peaks(cloud, options);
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

    // Storeys: the lowest peak is a floor; the next significant peak at least a storey height
    // above it is its ceiling, unless a second peak follows within a slab thickness and another
    // storey fits above, in which case that pair is a slab between two storeys.
    auto peaks = significant_peaks(cloud, options);
    if (peaks.empty()) throw ProcessingError("level", "", "", "no floor found");
    std::size_t i = 0;
    while (i < peaks.size()) {
        Storey storey;
        storey.floor_z = peaks[i].z;
        std::vector<std::size_t> ceilings;
        for (std::size_t j = i + 1; j < peaks.size(); ++j) {
            double h = peaks[j].z - storey.floor_z;
            if (h >= options.min_storey_height && h <= options.max_storey_height)
                ceilings.push_back(j);
        }
        std::size_t next = peaks.size();
        for (std::size_t c = 0; c + 1 < ceilings.size(); ++c) {
            std::size_t j = ceilings[c];
            double gap = peaks[j + 1].z - peaks[j].z;
            bool storey_above = false;
            for (std::size_t k = j + 2; k < peaks.size(); ++k) {
                if (peaks[k].z - peaks[j + 1].z >= options.min_storey_height) storey_above = true;
            }
            if (gap > 0.05 && gap <= options.max_slab_thickness && storey_above) {
                ceilings.resize(c + 1);
                next = j + 1;
                break;
            }
        }
        double top =
            next < peaks.size() ? peaks[next].z - 0.02 : storey.floor_z + options.max_storey_height;
        if (!ceilings.empty()) {
            double best_mass = 0;
            storey.ceiling_low_z = peaks[ceilings.front()].z;
            storey.ceiling_high_z = peaks[ceilings.back()].z;
            double peak_mass = 0;
            for (std::size_t j : ceilings) {
                peak_mass += peaks[j].mass;
                if (peaks[j].mass > best_mass) {
                    best_mass = peaks[j].mass;
                    storey.ceiling_z = peaks[j].z;
                }
            }
            // A sloped or vaulted ceiling also makes peaks (noise over a spread of heights), but
            // they hold little of the high horizontal surface: then its quantiles bound the
            // ceiling, so that the walls under its low end still reach into the wall band.
            auto zs = horizontal_heights(cloud, std::cos(30 * M_PI / 180),
                                         storey.floor_z + options.min_storey_height, top);
            if (zs.size() >= 50 &&
                peak_mass < options.flat_ceiling_share * static_cast<double>(zs.size())) {
                storey.ceiling_low_z = std::min(storey.ceiling_low_z, quantile(zs, 0.05));
                storey.ceiling_z = quantile(zs, 0.5);
                storey.ceiling_high_z = std::max(storey.ceiling_high_z, quantile(zs, 0.98));
            }
        } else {
            // No flat ceiling (sloped, or not scanned): use the spread of the highest horizontal
            // points, else the top of the scan.
            auto zs = horizontal_heights(cloud, std::cos(30 * M_PI / 180),
                                         storey.floor_z + options.min_storey_height, top);
            if (zs.size() >= 50) {
                storey.ceiling_low_z = quantile(zs, 0.05);
                storey.ceiling_z = quantile(zs, 0.5);
                storey.ceiling_high_z = quantile(zs, 0.98);
            } else {
                std::vector<double> all;
                for (const auto& p : cloud.positions) {
                    if (p.z() > storey.floor_z && p.z() < top) all.push_back(p.z());
                }
                std::sort(all.begin(), all.end());
                if (all.size() < 50 || quantile(all, 0.99) - storey.floor_z < 1.2) {
                    if (!result.storeys.empty()) break;
                    throw ProcessingError("level", "", "",
                                          log::str("no ceiling or walls above the floor at z = ",
                                                   storey.floor_z, " m: not an indoor scan?"));
                }
                storey.ceiling_low_z = storey.ceiling_z = storey.ceiling_high_z =
                    quantile(all, 0.99);
            }
        }
        result.storeys.push_back(storey);
        i = next;
    }
    return result;
}

}  // namespace floorscan::cloud
