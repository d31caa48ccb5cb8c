// The per-frame ROI plane fits of SeriesAccumulator: ours (trim, then fit; errors along z and the
// ray) and Intel's Depth Quality Tool's (fit all, then trim; errors perpendicular to the plane).
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

#include "floorscan/sensor/metrics.h"

namespace floorscan::sensor {

namespace {
constexpr double kPi = 3.14159265358979323846;
using RoiPoint = SeriesAccumulator::RoiPoint;

// Marks in `keep` all but the `k` nearest and `k` farthest points by depth (exactly n - 2k of
// them; among equal depths the first ones in scan order go), as the DQT does by sorting.
void trim_by_depth(const std::vector<RoiPoint>& pts, std::size_t k, std::vector<char>& keep) {
    const std::size_t n = pts.size();
    keep.assign(n, 1);
    if (k == 0 || 2 * k >= n) return;
    std::vector<float> z(n);
    for (std::size_t i = 0; i < n; ++i) z[i] = pts[i].z;
    std::nth_element(z.begin(), z.begin() + k, z.end());
    const float lo = z[k];
    std::nth_element(z.begin(), z.end() - 1 - k, z.end());
    const float hi = z[n - 1 - k];
    std::size_t below = 0, above = 0;
    for (const auto& p : pts) {
        below += p.z < lo;
        above += p.z > hi;
    }
    std::size_t drop_lo = k - below, drop_hi = k - above;
    for (std::size_t i = 0; i < n; ++i) {
        const float v = pts[i].z;
        if (v < lo || v > hi) {
            keep[i] = 0;
        } else if (v == lo && drop_lo > 0) {
            keep[i] = 0;
            --drop_lo;
        } else if (v == hi && drop_hi > 0) {
            keep[i] = 0;
            --drop_hi;
        }
    }
}

struct Plane {
    Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // unit, towards +z
    double offset = 0;                                  // normal . p = offset (mm)
    bool ok = false;
};

Eigen::Vector3d deproject(const RoiPoint& q, const depth::Intrinsics& in) {
    return {(q.x - in.cx) * q.z / in.fx, (q.y - in.cy) * q.z / in.fy, q.z};
}

// Orthogonal least squares: the normal is the eigenvector of the smallest eigenvalue of the
// covariance. Moments are taken about z_ref (near the wall) to keep the sums well conditioned.
Plane fit(const std::vector<RoiPoint>& pts, const std::vector<char>* keep,
          const depth::Intrinsics& in) {
    Plane out;
    const double z_ref = pts[pts.size() / 2].z;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
    std::size_t m = 0;
    for (std::size_t i = 0; i < pts.size(); ++i) {
        if (keep && !(*keep)[i]) continue;
        Eigen::Vector3d p = deproject(pts[i], in);
        p.z() -= z_ref;
        sum += p;
        outer.selfadjointView<Eigen::Lower>().rankUpdate(p);
        ++m;
    }
    if (m < 3) return out;
    Eigen::Vector3d centroid = sum / static_cast<double>(m);
    Eigen::Matrix3d cov = outer.selfadjointView<Eigen::Lower>();
    cov -= static_cast<double>(m) * centroid * centroid.transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
    out.normal = eig.eigenvectors().col(0);
    if (out.normal.z() < 0) out.normal = -out.normal;
    out.offset = out.normal.dot(centroid + Eigen::Vector3d(0, 0, z_ref));
    out.ok = std::abs(out.normal.z()) > 1e-6;
    return out;
}

double median_inplace(std::vector<double>& v, bool upper) {
    if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
    auto mid = v.begin() + v.size() / 2;
    std::nth_element(v.begin(), mid, v.end());
    if (upper || v.size() % 2 == 1) return *mid;  // the DQT takes element n / 2 of the sorted set
    return 0.5 * (*mid + *std::max_element(v.begin(), mid));
}
struct FrameErrors {
    double rms = 0, zacc = 0, subpx = 0, dqt_rms = 0, dqt_zacc = 0, dqt_subpx = 0;
    std::size_t m = 0, dm = 0;
};

// The errors of one frame's points against our plane (the points in `keep`) and the DQT's plane
// (the points in `dqt_keep`). The subpixel errors need the baseline (0 = unknown: left at 0).
FrameErrors plane_errors(const std::vector<RoiPoint>& pts, const std::vector<char>& keep,
                         const std::vector<char>& dqt_keep, const Plane& ours, const Plane& dqt,
                         const depth::Intrinsics& in, double gt_mm) {
    const double bf = in.baseline_mm * in.fx;
    const double axis_z = dqt.offset / dqt.normal.z();  // the DQT plane on the optical axis
    double ss = 0, ss_disp = 0, dqt_ss = 0, dqt_ss_disp = 0;
    std::vector<double> err, dqt_err;
    FrameErrors out;
    for (std::size_t i = 0; i < pts.size(); ++i) {
        const Eigen::Vector3d p = deproject(pts[i], in);
        if (keep[i]) {
            const double d = ours.normal.dot(p) - ours.offset;
            ss += d * d;
            // Offset from the GT plane (the fitted normal, through the point GT on the optical
            // axis), measured along z as the tool's "transposed Z".
            err.push_back((ours.normal.dot(p) - ours.normal.z() * gt_mm) / ours.normal.z());
            if (bf > 0) {
                Eigen::Vector3d ray((pts[i].x - in.cx) / in.fx, (pts[i].y - in.cy) / in.fy, 1.0);
                double e = bf / p.z() - bf / (ours.offset / ours.normal.dot(ray));
                ss_disp += e * e;
            }
            ++out.m;
        }
        if (dqt_keep[i]) {
            const double d = dqt.normal.dot(p) - dqt.offset;  // > 0: beyond the fitted plane
            dqt_ss += d * d;
            dqt_err.push_back(axis_z - gt_mm + d);
            if (bf > 0) {
                double e = bf / p.norm() - bf / (p - d * dqt.normal).norm();
                dqt_ss_disp += e * e;
            }
            ++out.dm;
        }
    }
    if (out.m == 0 || out.dm == 0) return out;
    out.rms = std::sqrt(ss / out.m);
    out.zacc = median_inplace(err, false);
    out.subpx = std::sqrt(ss_disp / out.m);
    out.dqt_rms = std::sqrt(dqt_ss / out.dm);
    out.dqt_zacc = median_inplace(dqt_err, true);
    out.dqt_subpx = std::sqrt(dqt_ss_disp / out.dm);
    return out;
}
}  // namespace

// Intel DQT per frame: ROI fill rate; deproject the valid ROI pixels; our fit drops the
// trim_fraction nearest and farthest depths and fits a plane by orthogonal least squares, then RMS
// of point-to-plane distances, median signed error along z against the GT plane (same normal, at
// the GT distance), subpixel RMS along the ray and tilt. The DQT variant fits every point, then
// drops 1/200 at each end (librealsense tools/depth-quality, rs-depth-quality.cpp).
void SeriesAccumulator::fit_plane(const depth::DepthFrame& frame) {
    points_.clear();
    for (int y = roi_.y0; y < roi_.y1; ++y) {
        for (int x = roi_.x0; x < roi_.x1; ++x) {
            float z = frame.at(x, y);
            if (z > 0) points_.push_back({static_cast<float>(x), static_cast<float>(y), z});
        }
    }
    plane_.fill += 100.0 * points_.size() / roi_.pixels();
    if (points_.size() < 3) return;
    trim_by_depth(points_, static_cast<std::size_t>(points_.size() * opt_.trim_fraction), keep_);
    const Plane ours = fit(points_, &keep_, intr_);
    const Plane dqt = fit(points_, nullptr, intr_);
    if (!ours.ok || !dqt.ok) return;
    std::vector<char> dqt_keep;
    const std::size_t dqt_k = points_.size() / 200;
    const bool same_trim = dqt_k == static_cast<std::size_t>(points_.size() * opt_.trim_fraction);
    if (!same_trim) trim_by_depth(points_, dqt_k, dqt_keep);
    const std::vector<char>& dk = same_trim ? keep_ : dqt_keep;
    const FrameErrors e = plane_errors(points_, keep_, dk, ours, dqt, intr_, distance_mm_);
    if (e.m == 0 || e.dm == 0) return;
    plane_.rms += e.rms;
    plane_.zacc += e.zacc;
    plane_.tilt += std::acos(std::min(1.0, std::abs(ours.normal.z()))) * 180.0 / kPi;
    plane_.dqt_rms += e.dqt_rms;
    plane_.dqt_rms_pct += 100.0 * e.dqt_rms / dqt.offset;
    plane_.dqt_zacc += e.dqt_zacc;
    ++plane_.fits;
    if (intr_.baseline_mm > 0) {
        plane_.subpx += e.subpx;
        plane_.dqt_subpx += e.dqt_subpx;
        ++plane_.subpx_fits;
    }
}

}  // namespace floorscan::sensor
