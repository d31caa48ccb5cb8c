#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "floorscan/depth/depth_frame.h"

namespace floorscan::sensor {

// Options of the per-distance analysis; docs/sensor-metrics.md defines every metric.
struct AnalysisOptions {
    double noisy_range_mm = 25.0;  // a pixel whose temporal range exceeds this is noisy
    double roi_fraction = 0.4;     // centred ROI, share of each image side (Intel DQT default)
    double trim_fraction = 0.005;  // plane fit: share of ROI depths dropped at each end
    double tilt_warn_deg = 3.0;
    // Usable range: distances whose fill rate and |Z accuracy| stay within these.
    double usable_fill_pct = 80.0;
    double usable_accuracy_pct = 2.0;
    // Quantisation step estimate: side of the centred patch whose values are collected (pixels).
    int quantization_patch = 32;
    void validate() const;
};

// Per-pixel temporal range bins, labels "0".."5", "6-10", "11-15", "16-25", "26+". A range r in mm
// falls in the bin whose upper limit is the first one >= r (ceiling binning): 0 < r <= 1 is "1",
// 5 < r <= 10 is "6-10", r > 25 is "26+", so fractional ranges never fall between bins.
constexpr int kRangeBins = 10;
const std::array<const char*, kRangeBins>& range_bin_labels();
int range_bin(double range_mm);

struct DistanceMetrics {
    std::string sensor;
    double distance_mm = 0;  // ground truth (tape-measured)
    int frames = 0, width = 0, height = 0;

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

    // Intel Depth Quality Tool metrics, in the centred ROI, averaged over frames.
    double fill_rate_pct = 0;
    double plane_fit_rms_mm = 0;
    double plane_fit_rms_pct = 0;
    double z_accuracy_pct = 0;  // median signed error along the plane normal / GT x 100
    double z_accuracy_mm = 0;
    double subpixel_rms_px = -1;    // -1 when baseline or focal length is unknown
    double temporal_noise_pct = 0;  // median over ROI pixels of std / mean x 100
    double tilt_deg = 0;            // angle between the fitted plane normal and the optical axis

    // Systematic and random error in the ROI.
    double systematic_error_mm = 0;  // mean of per-pixel temporal means - GT
    double temporal_std_mm = 0;      // RMS of per-pixel temporal std (sample std, n - 1)
    double temporal_std_median_mm = 0;
    double random_error_mm = 0;       // = temporal_std_mm, quantisation included (as published)
    double quantization_step_mm = 0;  // median gap between distinct depth levels (0 = continuous)

    // Images for heat maps (width x height; NaN where a pixel has no value).
    std::vector<float> mean_image, range_image, valid_image;
};

// Accumulates one series frame by frame in a single pass: per-pixel count, shifted sums and
// min/max in flat arrays, and the per-frame ROI plane fit. Memory is O(pixels), not O(frames).
class SeriesAccumulator {
public:
    SeriesAccumulator(double distance_mm, const depth::Intrinsics& intrinsics,
                      const AnalysisOptions& options);
    void add(const depth::DepthFrame& frame);
    DistanceMetrics finish(bool keep_images = true) const;
    int frames() const { return frames_; }

private:
    void init(int width, int height);
    void fit_plane(const depth::DepthFrame& frame);

    double distance_mm_;
    depth::Intrinsics intr_;
    AnalysisOptions opt_;
    int width_ = 0, height_ = 0, frames_ = 0;
    int roi_x0_ = 0, roi_y0_ = 0, roi_x1_ = 0, roi_y1_ = 0;
    std::uint64_t zero_samples_ = 0;
    std::vector<std::uint16_t> count_;
    std::vector<float> ref_, min_, max_;
    std::vector<double> sum_, sum2_;   // of (v - ref), per pixel
    std::vector<float> patch_values_;  // for the quantisation step
    // Per-frame DQT sums.
    double fill_sum_ = 0, rms_sum_ = 0, zacc_sum_ = 0, subpx_sum_ = 0, tilt_sum_ = 0;
    int fits_ = 0, subpx_fits_ = 0;
    std::vector<float> scratch_;
};

// Least-squares polynomial y = c[0] + c[1] x + c[2] x^2 (degree <= 2, lowered when there are too
// few points). `rms` is the residual RMS.
struct Polynomial {
    std::array<double, 3> c{};
    int degree = -1;
    double rms = 0;
    double operator()(double x) const { return c[0] + c[1] * x + c[2] * x * x; }
};
Polynomial fit_polynomial(const std::vector<double>& x, const std::vector<double>& y,
                          int degree = 2);

// Median gap between consecutive distinct values (0 when values are continuous: more than half of
// them distinct, or fewer than two levels).
double quantization_step(std::vector<float> values);

}  // namespace floorscan::sensor
