#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "floorscan/depth/depth_frame.h"

namespace floorscan::sensor {

// A pixel rectangle, x1 and y1 exclusive.
struct Roi {
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    bool empty() const { return x1 <= x0 || y1 <= y0; }
    int pixels() const { return empty() ? 0 : (x1 - x0) * (y1 - y0); }
};

// Which definitions the dissertation-set tables and the verdicts use: ours (zero samples are
// invalid and left out, % of pixels with >= 2 samples, signed offset) or the dissertation's
// (zeros included as depth 0, % of all pixels, unsigned offset). docs/sensor-metrics.md.
enum class Method { kDefault, kDissertation };
Method parse_method(const std::string& name);  // "default", "dissertation"
const char* method_name(Method m);

// Options of the per-distance analysis; docs/sensor-metrics.md defines every metric.
struct AnalysisOptions {
    double noisy_range_mm = 25.0;  // a pixel whose temporal range exceeds this is noisy
    double roi_fraction = 0.4;     // centred ROI, share of each image side (Intel DQT default)
    Roi roi_px;                    // a user-given ROI in pixels; empty = the centred roi_fraction
    double trim_fraction = 0.005;  // plane fit: share of ROI depths dropped at each end
    double tilt_warn_deg = 3.0;
    // Noise figures leave out flying pixels: pixels with a sample further from their mean than n
    // Gaussian samples of the ROI's median temporal std would stray with this probability.
    double flying_false_alarm = 1e-3;
    // Quantisation step estimate: side of the centred patch whose values are collected (pixels).
    int quantization_patch = 32;
    Method method = Method::kDefault;
    void validate() const;
};

// Per-pixel temporal range bins, labels "0".."5", "6-10", "11-15", "16-25", "26+". A range r in mm
// falls in the bin whose upper limit is the first one >= r (ceiling binning): 0 < r <= 1 is "1",
// 5 < r <= 10 is "6-10", r > 25 is "26+", so fractional ranges never fall between bins. With a
// depth unit u > 0 the range is first rounded to a whole number of units, so that float rounding
// (10.9999 for 11 mm) cannot move it across an edge.
constexpr int kRangeBins = 10;
const std::array<const char*, kRangeBins>& range_bin_labels();
int range_bin(double range_mm, double unit_mm = 0.0);

// The dissertation's whole-image set, computed either way (Method).
struct DissertationSet {
    double noisy_pixels_pct = 0;  // pixels with range > noisy_range_mm
    std::array<double, kRangeBins> range_bins_pct{};
    double avg_range_mm = 0, avg_range_clean_mm = 0;    // mean per-pixel range, all / not noisy
    double mean_depth_mm = 0, mean_depth_clean_mm = 0;  // mean of per-pixel means
    double offset_pct = 0, offset_clean_pct = 0;
};

// Intel Depth Quality Tool metrics as the tool computes them (librealsense tools/depth-quality):
// the plane fitted to every valid ROI point, then 0.5 % of the points dropped at each end of z.
struct DqtSet {
    double z_accuracy_mm = 0, z_accuracy_pct = 0;        // median of (plane's z on the axis - GT) +
                                                         // the point's perpendicular plane distance
    double plane_fit_rms_mm = 0, plane_fit_rms_pct = 0;  // perpendicular; % of the plane distance
    double subpixel_rms_px = -1;  // RMS of fB/|p| - fB/|p projected onto the plane|; -1 unknown
};

struct DistanceMetrics {
    std::string sensor;
    double distance_mm = 0;  // ground truth (tape-measured)
    int frames = 0, width = 0, height = 0;
    int empty_frames = 0;      // frames without any valid pixel (counted as 0 % fill)
    double depth_unit_mm = 0;  // the unit values were snapped to before binning; 0 = continuous
    Roi roi;

    // The dissertation's set, over the whole image, per-pixel over valid (non-zero) samples.
    double zero_pixels_pct = 0;   // zero samples / (pixels x frames)
    double never_valid_pct = 0;   // pixels without any valid sample
    double noisy_pixels_pct = 0;  // pixels with range > noisy_range_mm, of pixels with >= 2 samples
    double mean_depth_mm = 0;     // mean over pixels of the per-pixel temporal mean
    double mean_depth_clean_mm = 0;  // same without noisy pixels
    double offset_pct = 0;           // (mean_depth - GT) / GT x 100
    double offset_clean_pct = 0;
    double avg_range_mm = 0;  // mean per-pixel range (max - min)
    double avg_range_clean_mm = 0;
    std::array<double, kRangeBins> range_bins_pct{};
    DissertationSet dissertation;  // the same set by the dissertation's definitions

    // Intel Depth Quality Tool metrics, in the ROI, averaged over frames (our variants: the plane
    // fitted after trimming, Z accuracy along z, subpixel error along the ray).
    double fill_rate_pct = 0;
    double plane_fit_rms_mm = 0;
    double plane_fit_rms_pct = 0;
    double z_accuracy_pct = 0;  // median signed error along z against the GT plane / GT x 100
    double z_accuracy_mm = 0;
    double subpixel_rms_px = -1;    // -1 when baseline or focal length is unknown
    double temporal_noise_pct = 0;  // median over ROI pixels of std / mean x 100
    double tilt_deg = 0;            // angle between the fitted plane normal and the optical axis
    DqtSet dqt;

    // Systematic and random error in the ROI, flying pixels left out.
    double systematic_error_mm = 0;  // mean of per-pixel temporal means - GT
    double temporal_std_mm = 0;      // RMS of per-pixel temporal std (sample std, n - 1)
    double temporal_std_all_mm = 0;  // the same over every ROI pixel, flying pixels included
    double temporal_std_median_mm = 0;
    double flying_pixels_pct = 0;     // ROI pixels with >= 2 samples left out as flying
    double random_error_mm = 0;       // = temporal_std_mm, quantisation included (as published)
    double quantization_step_mm = 0;  // median gap between distinct depth levels (0 = continuous)

    // Images for heat maps (width x height; NaN where a pixel has no value).
    std::vector<float> mean_image, range_image, valid_image;
};

// Accumulates one series frame by frame in a single pass: per-pixel count, shifted sums and
// min/max in flat arrays, and the per-frame ROI plane fits. Memory is O(pixels), not O(frames).
class SeriesAccumulator {
public:
    SeriesAccumulator(double distance_mm, const depth::Intrinsics& intrinsics,
                      const AnalysisOptions& options);
    void add(const depth::DepthFrame& frame);
    DistanceMetrics finish(bool keep_images = true) const;
    int frames() const { return frames_; }

    // Per-frame sums of the plane-fit metrics, averaged over the frames with a fit.
    struct PlaneSums {
        double fill = 0, rms = 0, zacc = 0, subpx = 0, tilt = 0;
        double dqt_rms = 0, dqt_rms_pct = 0, dqt_zacc = 0, dqt_subpx = 0;
        int fits = 0, subpx_fits = 0;
    };
    struct RoiPoint {
        float x, y, z;
    };

private:
    void init(int width, int height);
    void add_unit(double unit_mm);
    void fit_plane(const depth::DepthFrame& frame);
    void finish_images(DistanceMetrics& out) const;
    void finish_dissertation_set(DistanceMetrics& out) const;
    void finish_roi_noise(DistanceMetrics& out) const;
    void finish_plane(DistanceMetrics& out) const;

    double distance_mm_;
    depth::Intrinsics intr_;
    AnalysisOptions opt_;
    int width_ = 0, height_ = 0, frames_ = 0, empty_frames_ = 0;
    Roi roi_;
    double unit_mm_ = -1;  // -1 before the first frame; 0 = continuous
    std::uint64_t zero_samples_ = 0;
    std::vector<std::uint16_t> count_;
    std::vector<float> ref_, min_, max_;
    std::vector<double> sum_, sum2_;   // of (v - ref), per pixel
    std::vector<float> patch_values_;  // for the quantisation step
    PlaneSums plane_;
    std::vector<RoiPoint> points_;  // scratch: the valid ROI pixels of one frame
    std::vector<char> keep_;        // scratch: the trimmed set
};

// Least-squares polynomial y = c[0] + c[1] x + c[2] x^2 (degree <= 2, lowered when there are too
// few points). `rms` is the residual RMS; `cov` the covariance of the coefficients (residual
// variance x (A^T A)^-1) with `dof` degrees of freedom (0: no confidence interval).
struct Polynomial {
    std::array<double, 3> c{};
    int degree = -1;
    double rms = 0;
    int dof = 0;
    std::array<std::array<double, 3>, 3> cov{};
    double operator()(double x) const { return c[0] + c[1] * x + c[2] * x * x; }
    // Half-width of the 95 % confidence interval of the fitted value at x (Student's t); NaN
    // without degrees of freedom.
    double ci95(double x) const;
};
Polynomial fit_polynomial(const std::vector<double>& x, const std::vector<double>& y,
                          int degree = 2);

// The two-sided 97.5 % quantile of Student's t with `dof` degrees of freedom.
double student_t975(int dof);
// The standard normal quantile: Phi^-1(p), 0 < p < 1.
double normal_quantile(double p);

// Median gap between consecutive distinct values (0 when values are continuous: more than half of
// them distinct, or fewer than two levels).
double quantization_step(std::vector<float> values);

}  // namespace floorscan::sensor
