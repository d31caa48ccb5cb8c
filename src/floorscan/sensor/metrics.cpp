#include "floorscan/sensor/metrics.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

#include "floorscan/core/error.h"

namespace floorscan::sensor {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kPi = 3.14159265358979323846;

double median_of(std::vector<float>& v) {
    if (v.empty()) return kNaN;
    auto mid = v.begin() + v.size() / 2;
    std::nth_element(v.begin(), mid, v.end());
    double hi = *mid;
    if (v.size() % 2 == 1) return hi;
    double lo = *std::max_element(v.begin(), mid);
    return 0.5 * (lo + hi);
}
}  // namespace

void AnalysisOptions::validate() const {
    auto bad = [](const std::string& what) { throw UsageError("sensor", "", "", what); };
    if (!(noisy_range_mm > 0)) bad("the noisy-pixel range threshold must be positive");
    if (!(roi_fraction > 0 && roi_fraction <= 1)) bad("the ROI fraction must be in (0, 1]");
    if (!(trim_fraction >= 0 && trim_fraction < 0.5)) bad("the plane-fit trim must be in [0, 0.5)");
    if (!(usable_fill_pct >= 0 && usable_fill_pct <= 100))
        bad("the usable fill rate must be 0-100 %");
    if (!(usable_accuracy_pct > 0)) bad("the usable accuracy must be positive");
    if (quantization_patch < 2) bad("the quantisation patch must be at least 2 pixels");
}

const std::array<const char*, kRangeBins>& range_bin_labels() {
    static const std::array<const char*, kRangeBins> labels = {
        "0", "1", "2", "3", "4", "5", "6-10", "11-15", "16-25", "26+"};
    return labels;
}

int range_bin(double r) {
    if (r <= 0) return 0;
    if (r > 25) return 9;
    if (r > 15) return 8;
    if (r > 10) return 7;
    if (r > 5) return 6;
    return static_cast<int>(std::ceil(r));
}

double quantization_step(std::vector<float> values) {
    std::sort(values.begin(), values.end());
    std::vector<float> levels;
    for (float v : values) {
        if (levels.empty() || v != levels.back()) levels.push_back(v);
    }
    if (levels.size() < 2 || levels.size() * 2 > values.size()) return 0.0;
    std::vector<float> gaps;
    for (std::size_t i = 1; i < levels.size(); ++i) gaps.push_back(levels[i] - levels[i - 1]);
    return median_of(gaps);
}

Polynomial fit_polynomial(const std::vector<double>& x, const std::vector<double>& y, int degree) {
    Polynomial p;
    std::vector<std::size_t> use;
    for (std::size_t i = 0; i < x.size() && i < y.size(); ++i) {
        if (std::isfinite(x[i]) && std::isfinite(y[i])) use.push_back(i);
    }
    if (use.empty()) return p;
    degree = std::min<int>(degree, static_cast<int>(use.size()) - 1);
    Eigen::MatrixXd a(use.size(), degree + 1);
    Eigen::VectorXd b(use.size());
    for (std::size_t r = 0; r < use.size(); ++r) {
        for (int k = 0; k <= degree; ++k) a(r, k) = std::pow(x[use[r]], k);
        b(r) = y[use[r]];
    }
    Eigen::VectorXd c = a.colPivHouseholderQr().solve(b);
    p.degree = degree;
    for (int k = 0; k <= degree; ++k) p.c[k] = c(k);
    double ss = 0;
    for (std::size_t r = 0; r < use.size(); ++r) {
        double e = p(x[use[r]]) - y[use[r]];
        ss += e * e;
    }
    p.rms = std::sqrt(ss / use.size());
    return p;
}

SeriesAccumulator::SeriesAccumulator(double distance_mm, const depth::Intrinsics& intrinsics,
                                     const AnalysisOptions& options)
    : distance_mm_(distance_mm), intr_(intrinsics), opt_(options) {
    opt_.validate();
    if (!(distance_mm > 0))
        throw UsageError("sensor", "", "", "the true distance must be positive");
}

void SeriesAccumulator::init(int width, int height) {
    width_ = width;
    height_ = height;
    std::size_t n = static_cast<std::size_t>(width) * height;
    count_.assign(n, 0);
    ref_.assign(n, 0.0f);
    min_.assign(n, std::numeric_limits<float>::max());
    max_.assign(n, 0.0f);
    sum_.assign(n, 0.0);
    sum2_.assign(n, 0.0);
    int rw = std::max(1, static_cast<int>(std::lround(width * opt_.roi_fraction)));
    int rh = std::max(1, static_cast<int>(std::lround(height * opt_.roi_fraction)));
    roi_x0_ = (width - rw) / 2;
    roi_y0_ = (height - rh) / 2;
    roi_x1_ = roi_x0_ + rw;
    roi_y1_ = roi_y0_ + rh;
    if (!intr_.valid()) {
        throw UsageError("sensor", "", "", "intrinsics with positive focal lengths are needed");
    }
}

void SeriesAccumulator::add(const depth::DepthFrame& frame) {
    if (frames_ == 0) {
        init(frame.width, frame.height);
    } else if (frame.width != width_ || frame.height != height_) {
        throw InputError("sensor", frame.source, "",
                         "mixed resolutions: " + std::to_string(frame.width) + "x" +
                             std::to_string(frame.height) + " after " + std::to_string(width_) +
                             "x" + std::to_string(height_));
    }
    if (frames_ >= 65535) throw InputError("sensor", frame.source, "", "more than 65535 frames");
    const std::size_t n = frame.mm.size();
    const float* v = frame.mm.data();
    std::uint64_t zeros = 0;
    for (std::size_t i = 0; i < n; ++i) {
        float z = v[i];
        if (!(z > 0)) {
            ++zeros;
            continue;
        }
        if (count_[i] == 0) ref_[i] = z;
        double d = static_cast<double>(z) - ref_[i];
        sum_[i] += d;
        sum2_[i] += d * d;
        ++count_[i];
        min_[i] = std::min(min_[i], z);
        max_[i] = std::max(max_[i], z);
    }
    zero_samples_ += zeros;
    int half = opt_.quantization_patch / 2;
    int cx = width_ / 2, cy = height_ / 2;
    for (int y = std::max(0, cy - half); y < std::min(height_, cy + half); ++y) {
        for (int x = std::max(0, cx - half); x < std::min(width_, cx + half); ++x) {
            float z = frame.at(x, y);
            if (z > 0) patch_values_.push_back(z);
        }
    }
    fit_plane(frame);
    ++frames_;
}

// Intel DQT per frame: ROI fill rate; deproject the valid ROI pixels, drop the trim_fraction
// nearest and farthest depths, fit a plane by orthogonal least squares (smallest eigenvector of
// the covariance), then RMS of point-to-plane distances, median signed error against the GT
// plane (same normal, at the GT distance), subpixel RMS in disparity and tilt.
void SeriesAccumulator::fit_plane(const depth::DepthFrame& frame) {
    const int roi_pixels = (roi_x1_ - roi_x0_) * (roi_y1_ - roi_y0_);
    scratch_.clear();
    for (int y = roi_y0_; y < roi_y1_; ++y) {
        for (int x = roi_x0_; x < roi_x1_; ++x) {
            float z = frame.at(x, y);
            if (z > 0) scratch_.push_back(z);
        }
    }
    fill_sum_ += 100.0 * scratch_.size() / roi_pixels;
    if (scratch_.size() < 3) return;
    std::vector<float> sorted = scratch_;
    std::size_t k = static_cast<std::size_t>(std::floor(sorted.size() * opt_.trim_fraction));
    float lo = -std::numeric_limits<float>::max(), hi = std::numeric_limits<float>::max();
    if (k > 0 && 2 * k + 3 <= sorted.size()) {
        std::nth_element(sorted.begin(), sorted.begin() + k, sorted.end());
        lo = sorted[k];
        std::nth_element(sorted.begin(), sorted.end() - 1 - k, sorted.end());
        hi = sorted[sorted.size() - 1 - k];
    }
    // One pass of raw moments about a reference point near the wall keeps the sums well
    // conditioned (coordinates relative to the ROI's median depth).
    const double z_ref = scratch_[scratch_.size() / 2];
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
    std::size_t m = 0;
    auto point = [&](int x, int y, double z) {
        return Eigen::Vector3d((x - intr_.cx) * z / intr_.fx, (y - intr_.cy) * z / intr_.fy, z);
    };
    for (int y = roi_y0_; y < roi_y1_; ++y) {
        for (int x = roi_x0_; x < roi_x1_; ++x) {
            float z = frame.at(x, y);
            if (!(z > 0) || z < lo || z > hi) continue;
            Eigen::Vector3d p = point(x, y, z);
            p.z() -= z_ref;
            sum += p;
            outer.selfadjointView<Eigen::Lower>().rankUpdate(p);
            ++m;
        }
    }
    if (m < 3) return;
    Eigen::Vector3d centroid = sum / static_cast<double>(m);
    Eigen::Matrix3d cov = outer.selfadjointView<Eigen::Lower>();
    cov -= static_cast<double>(m) * centroid * centroid.transpose();
    Eigen::Vector3d mean = centroid + Eigen::Vector3d(0, 0, z_ref);
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
    Eigen::Vector3d normal = eig.eigenvectors().col(0);
    if (normal.z() < 0) normal = -normal;
    double offset = normal.dot(mean);  // plane: normal . p = offset
    double ss = 0, ss_disp = 0;
    std::vector<float>& err = sorted;
    err.clear();
    const bool stereo = intr_.baseline_mm > 0;
    const double bf = intr_.baseline_mm * intr_.fx;
    for (int y = roi_y0_; y < roi_y1_; ++y) {
        for (int x = roi_x0_; x < roi_x1_; ++x) {
            float z = frame.at(x, y);
            if (!(z > 0) || z < lo || z > hi) continue;
            Eigen::Vector3d p = point(x, y, z);
            double along = normal.dot(p);
            double d = along - offset;
            ss += d * d;
            // Offset from the GT plane (the fitted normal, through the point GT on the optical
            // axis), measured along z as the tool's "transposed Z".
            err.push_back(static_cast<float>((along - normal.z() * distance_mm_) / normal.z()));
            if (stereo) {
                Eigen::Vector3d ray((x - intr_.cx) / intr_.fx, (y - intr_.cy) / intr_.fy, 1.0);
                double z_fit = offset / normal.dot(ray);
                double e = bf / z - bf / z_fit;
                ss_disp += e * e;
            }
        }
    }
    rms_sum_ += std::sqrt(ss / m);
    zacc_sum_ += median_of(err);
    tilt_sum_ += std::acos(std::min(1.0, std::abs(normal.z()))) * 180.0 / kPi;
    ++fits_;
    if (stereo) {
        subpx_sum_ += std::sqrt(ss_disp / m);
        ++subpx_fits_;
    }
}

DistanceMetrics SeriesAccumulator::finish(bool keep_images) const {
    if (frames_ == 0) throw ProcessingError("sensor", "", "", "no frames to analyse");
    DistanceMetrics out;
    out.distance_mm = distance_mm_;
    out.frames = frames_;
    out.width = width_;
    out.height = height_;
    const std::size_t n = count_.size();
    out.zero_pixels_pct = 100.0 * zero_samples_ / (static_cast<double>(n) * frames_);
    double mean_all = 0, mean_clean = 0, range_all = 0, range_clean = 0;
    std::size_t with_any = 0, with_two = 0, noisy = 0, clean = 0, never = 0;
    std::array<std::size_t, kRangeBins> bins{};
    double roi_mean = 0, roi_var = 0;
    std::size_t roi_any = 0, roi_two = 0;
    std::vector<float> roi_std, roi_rel;
    if (keep_images) {
        out.mean_image.assign(n, std::numeric_limits<float>::quiet_NaN());
        out.range_image.assign(n, std::numeric_limits<float>::quiet_NaN());
        out.valid_image.assign(n, 0.0f);
    }
    for (std::size_t i = 0; i < n; ++i) {
        const unsigned c = count_[i];
        if (keep_images) out.valid_image[i] = 100.0f * c / frames_;
        if (c == 0) {
            ++never;
            continue;
        }
        const double mean = ref_[i] + sum_[i] / c;
        const int x = static_cast<int>(i % width_), y = static_cast<int>(i / width_);
        const bool in_roi = x >= roi_x0_ && x < roi_x1_ && y >= roi_y0_ && y < roi_y1_;
        ++with_any;
        mean_all += mean;
        if (keep_images) out.mean_image[i] = static_cast<float>(mean);
        if (in_roi) {
            roi_mean += mean;
            ++roi_any;
        }
        if (c < 2) continue;
        const double range = static_cast<double>(max_[i]) - min_[i];
        if (keep_images) out.range_image[i] = static_cast<float>(range);
        ++with_two;
        ++bins[range_bin(range)];
        range_all += range;
        if (range > opt_.noisy_range_mm) {
            ++noisy;
        } else {
            ++clean;
            mean_clean += mean;
            range_clean += range;
        }
        if (in_roi) {
            double var = std::max(0.0, (sum2_[i] - sum_[i] * sum_[i] / c) / (c - 1));
            roi_var += var;
            ++roi_two;
            roi_std.push_back(static_cast<float>(std::sqrt(var)));
            roi_rel.push_back(static_cast<float>(100.0 * std::sqrt(var) / mean));
        }
    }
    auto pct = [](double a, double b) { return b > 0 ? 100.0 * a / b : kNaN; };
    auto avg = [](double a, std::size_t b) { return b > 0 ? a / b : kNaN; };
    out.never_valid_pct = pct(never, n);
    out.noisy_pixels_pct = pct(noisy, with_two);
    out.mean_depth_mm = avg(mean_all, with_any);
    out.mean_depth_clean_mm = avg(mean_clean, clean);
    out.offset_pct = pct(out.mean_depth_mm - distance_mm_, distance_mm_);
    out.offset_clean_pct = pct(out.mean_depth_clean_mm - distance_mm_, distance_mm_);
    out.avg_range_mm = avg(range_all, with_two);
    out.avg_range_clean_mm = avg(range_clean, clean);
    for (int b = 0; b < kRangeBins; ++b) out.range_bins_pct[b] = pct(bins[b], with_two);

    out.fill_rate_pct = fill_sum_ / frames_;
    out.plane_fit_rms_mm = fits_ ? rms_sum_ / fits_ : kNaN;
    out.plane_fit_rms_pct = pct(out.plane_fit_rms_mm, distance_mm_);
    out.z_accuracy_mm = fits_ ? zacc_sum_ / fits_ : kNaN;
    out.z_accuracy_pct = pct(out.z_accuracy_mm, distance_mm_);
    out.tilt_deg = fits_ ? tilt_sum_ / fits_ : kNaN;
    out.subpixel_rms_px = subpx_fits_ ? subpx_sum_ / subpx_fits_ : -1;
    out.temporal_noise_pct = median_of(roi_rel);

    out.systematic_error_mm = avg(roi_mean, roi_any) - distance_mm_;
    out.temporal_std_mm = roi_two ? std::sqrt(roi_var / roi_two) : kNaN;
    out.temporal_std_median_mm = median_of(roi_std);
    out.quantization_step_mm = quantization_step(patch_values_);
    // Random error as published sensor figures state it: the temporal std of the delivered
    // (quantised) depths, so the quantisation step is reported beside it, not removed from it.
    out.random_error_mm = out.temporal_std_mm;
    return out;
}

}  // namespace floorscan::sensor
