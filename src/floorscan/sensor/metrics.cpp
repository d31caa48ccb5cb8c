#include "floorscan/sensor/metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "floorscan/core/error.h"

namespace floorscan::sensor {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double median_of(std::vector<float>& v) {
    if (v.empty()) return kNaN;
    auto mid = v.begin() + v.size() / 2;
    std::nth_element(v.begin(), mid, v.end());
    double hi = *mid;
    if (v.size() % 2 == 1) return hi;
    double lo = *std::max_element(v.begin(), mid);
    return 0.5 * (lo + hi);
}

// A range as a whole number of depth units (exact, unlike the float difference it came from).
double snapped(double range_mm, double unit_mm) {
    return unit_mm > 0 ? std::round(range_mm / unit_mm) * unit_mm : range_mm;
}

double pct(double a, double b) { return b > 0 ? 100.0 * a / b : kNaN; }
double avg(double a, std::size_t b) { return b > 0 ? a / b : kNaN; }

// Sums of the dissertation's whole-image set under one definition.
struct SetSums {
    double mean_all = 0, mean_clean = 0, range_all = 0, range_clean = 0;
    std::size_t base = 0, means = 0, clean = 0, noisy = 0;
    std::array<std::size_t, kRangeBins> bins{};
    void add_range(double range, double mean, double unit, double noisy_mm) {
        const double r = snapped(range, unit);
        ++bins[range_bin(r, unit)];
        range_all += r;
        if (r > noisy_mm + 1e-9) {
            ++noisy;
        } else {
            ++clean;
            mean_clean += mean;
            range_clean += r;
        }
    }
    DissertationSet finish(double gt_mm, bool unsigned_offset) const {
        DissertationSet s;
        s.noisy_pixels_pct = pct(noisy, base);
        for (int b = 0; b < kRangeBins; ++b) s.range_bins_pct[b] = pct(bins[b], base);
        s.avg_range_mm = avg(range_all, base);
        s.avg_range_clean_mm = avg(range_clean, clean);
        s.mean_depth_mm = avg(mean_all, means);
        s.mean_depth_clean_mm = avg(mean_clean, clean);
        auto offset = [&](double mean) {
            double o = pct(mean - gt_mm, gt_mm);
            return unsigned_offset ? std::abs(o) : o;
        };
        s.offset_pct = offset(s.mean_depth_mm);
        s.offset_clean_pct = offset(s.mean_depth_clean_mm);
        return s;
    }
};
}  // namespace

Method parse_method(const std::string& name) {
    if (name == "default" || name == "floorscan") return Method::kDefault;
    if (name == "dissertation") return Method::kDissertation;
    throw UsageError("sensor", "", "", "unknown method \"" + name + "\" (default, dissertation)");
}

const char* method_name(Method m) {
    return m == Method::kDissertation ? "dissertation" : "default";
}

void AnalysisOptions::validate() const {
    auto bad = [](const std::string& what) { throw UsageError("sensor", "", "", what); };
    if (!(noisy_range_mm > 0)) bad("the noisy-pixel range threshold must be positive");
    if (!(roi_fraction > 0 && roi_fraction <= 1)) bad("the ROI fraction must be in (0, 1]");
    if (roi_px.x0 < 0 || roi_px.y0 < 0 || (!roi_px.empty() && roi_px.pixels() < 3) ||
        (roi_px.empty() && (roi_px.x1 != 0 || roi_px.y1 != 0))) {
        bad("the ROI must be X0,Y0,X1,Y1 pixels with X1 > X0 >= 0 and Y1 > Y0 >= 0");
    }
    if (!(trim_fraction >= 0 && trim_fraction < 0.5)) bad("the plane-fit trim must be in [0, 0.5)");
    if (!(flying_false_alarm > 0 && flying_false_alarm < 0.5)) {
        bad("the flying-pixel false-alarm rate must be in (0, 0.5)");
    }
    if (quantization_patch < 2) bad("the quantisation patch must be at least 2 pixels");
}

const std::array<const char*, kRangeBins>& range_bin_labels() {
    static const std::array<const char*, kRangeBins> labels = {
        "0", "1", "2", "3", "4", "5", "6-10", "11-15", "16-25", "26+"};
    return labels;
}

int range_bin(double r, double unit_mm) {
    // Snapped to the unit, a range sits on its edge exactly; the tolerance only absorbs the last
    // bit of the multiplication.
    const double eps = unit_mm > 0 ? 1e-6 * unit_mm : 0.0;
    r = snapped(r, unit_mm);
    if (r <= eps) return 0;
    if (r > 25 + eps) return 9;
    if (r > 15 + eps) return 8;
    if (r > 10 + eps) return 7;
    if (r > 5 + eps) return 6;
    return static_cast<int>(std::ceil(r - eps));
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
    if (!opt_.roi_px.empty()) {
        roi_ = opt_.roi_px;
        if (roi_.x1 > width || roi_.y1 > height) {
            throw UsageError("sensor", "", "",
                             "the ROI " + std::to_string(roi_.x0) + "," + std::to_string(roi_.y0) +
                                 "," + std::to_string(roi_.x1) + "," + std::to_string(roi_.y1) +
                                 " lies outside the " + std::to_string(width) + "x" +
                                 std::to_string(height) + " image");
        }
    } else {
        int rw = std::max(1, static_cast<int>(std::lround(width * opt_.roi_fraction)));
        int rh = std::max(1, static_cast<int>(std::lround(height * opt_.roi_fraction)));
        roi_ = {(width - rw) / 2, (height - rh) / 2, (width - rw) / 2 + rw, (height - rh) / 2 + rh};
    }
    if (!intr_.valid()) {
        throw UsageError("sensor", "", "", "intrinsics with positive focal lengths are needed");
    }
}

// The series' unit: the common one, or the finer of two when the coarser is a whole multiple of
// it; otherwise (or when any frame is continuous) the series is binned as continuous.
void SeriesAccumulator::add_unit(double u) {
    if (unit_mm_ < 0) {
        unit_mm_ = u;
        return;
    }
    if (unit_mm_ == 0 || u == 0) {
        unit_mm_ = 0;
        return;
    }
    double fine = std::min(unit_mm_, u), coarse = std::max(unit_mm_, u);
    double ratio = coarse / fine;
    unit_mm_ = std::abs(ratio - std::round(ratio)) < 1e-9 * ratio ? fine : 0.0;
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
    if (zeros == n) {
        ++empty_frames_;
    } else {
        add_unit(frame.unit_mm);
    }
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

void SeriesAccumulator::finish_images(DistanceMetrics& out) const {
    const std::size_t n = count_.size();
    out.mean_image.assign(n, std::numeric_limits<float>::quiet_NaN());
    out.range_image.assign(n, std::numeric_limits<float>::quiet_NaN());
    out.valid_image.assign(n, 0.0f);
    for (std::size_t i = 0; i < n; ++i) {
        const unsigned c = count_[i];
        out.valid_image[i] = 100.0f * c / frames_;
        if (c > 0) out.mean_image[i] = static_cast<float>(ref_[i] + sum_[i] / c);
        if (c > 1)
            out.range_image[i] = static_cast<float>(snapped(max_[i] - min_[i], out.depth_unit_mm));
    }
}

// The dissertation's whole-image set: ours over valid samples (per-pixel means of pixels with a
// sample, ranges and bins over pixels with >= 2 samples), and the dissertation's with zero
// samples as depth 0 (a pixel with a zero sample has range = its maximum; bins over all pixels).
void SeriesAccumulator::finish_dissertation_set(DistanceMetrics& out) const {
    const std::size_t n = count_.size();
    const double unit = out.depth_unit_mm, noisy = opt_.noisy_range_mm;
    SetSums ours, theirs;
    theirs.base = theirs.means = n;
    std::size_t never = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const unsigned c = count_[i];
        const double mean = c ? ref_[i] + sum_[i] / c : 0.0;
        const double range =
            c ? static_cast<double>(max_[i]) - (static_cast<int>(c) < frames_ ? 0.0f : min_[i]) : 0;
        const double mean_with_zeros = mean * c / frames_;
        theirs.mean_all += mean_with_zeros;
        theirs.add_range(range, mean_with_zeros, unit, noisy);
        if (c == 0) {
            ++never;
            continue;
        }
        ++ours.means;
        ours.mean_all += mean;
        if (c < 2) continue;
        ++ours.base;
        ours.add_range(static_cast<double>(max_[i]) - min_[i], mean, unit, noisy);
    }
    out.zero_pixels_pct = 100.0 * zero_samples_ / (static_cast<double>(n) * frames_);
    out.never_valid_pct = pct(never, n);
    const DissertationSet d = ours.finish(distance_mm_, false);
    out.noisy_pixels_pct = d.noisy_pixels_pct;
    out.range_bins_pct = d.range_bins_pct;
    out.avg_range_mm = d.avg_range_mm;
    out.avg_range_clean_mm = d.avg_range_clean_mm;
    out.mean_depth_mm = d.mean_depth_mm;
    out.mean_depth_clean_mm = d.mean_depth_clean_mm;
    out.offset_pct = d.offset_pct;
    out.offset_clean_pct = d.offset_clean_pct;
    out.dissertation = theirs.finish(distance_mm_, true);
}

// Noise in the ROI. A flying pixel (a sample that strays far from the pixel's other samples: an
// edge, a multipath return) inflates its std by orders of magnitude, so the RMS over the ROI
// would be dominated by a few of them. The reference is the ROI's median per-pixel std s; a pixel
// of n samples is left out when one of them lies further from its mean than
// Phi^-1(1 - a / 2n) s + the depth unit or quantisation step, which n Gaussian samples of std s
// exceed with probability a (flying_false_alarm).
void SeriesAccumulator::finish_roi_noise(DistanceMetrics& out) const {
    struct Px {
        std::size_t i;
        double mean, var;
    };
    std::vector<Px> px;
    std::vector<float> stds, rel;
    double roi_sum_single = 0, var_all = 0;
    std::size_t roi_single = 0;
    for (int y = roi_.y0; y < roi_.y1; ++y) {
        for (int x = roi_.x0; x < roi_.x1; ++x) {
            const std::size_t i = static_cast<std::size_t>(y) * width_ + x;
            const unsigned c = count_[i];
            if (c == 0) continue;
            const double mean = ref_[i] + sum_[i] / c;
            if (c < 2) {
                roi_sum_single += mean;
                ++roi_single;
                continue;
            }
            const double var = std::max(0.0, (sum2_[i] - sum_[i] * sum_[i] / c) / (c - 1));
            px.push_back({i, mean, var});
            stds.push_back(static_cast<float>(std::sqrt(var)));
            rel.push_back(static_cast<float>(100.0 * std::sqrt(var) / mean));
            var_all += var;
        }
    }
    out.temporal_noise_pct = median_of(rel);
    out.temporal_std_all_mm = px.empty() ? kNaN : std::sqrt(var_all / px.size());
    const double s = median_of(stds);
    // Quantised depths stray up to about a level beyond k s (the level spacing counts only
    // where it is within the noise: two levels of a steady wall and its fliers are not noise).
    const double margin =
        std::max({out.depth_unit_mm, std::min(out.quantization_step_mm, 2 * s), 1e-3});
    std::vector<double> k(frames_ + 1, 0.0);
    for (int c = 2; c <= frames_; ++c) {
        k[c] = normal_quantile(1.0 - opt_.flying_false_alarm / (2.0 * c));
    }
    double var_kept = 0, mean_kept = roi_sum_single;
    std::size_t kept = 0;
    std::vector<float> kept_std;
    for (const auto& p : px) {
        const double dev = std::max(max_[p.i] - p.mean, p.mean - min_[p.i]);
        if (dev > k[count_[p.i]] * s + margin) continue;
        var_kept += p.var;
        mean_kept += p.mean;
        kept_std.push_back(static_cast<float>(std::sqrt(p.var)));
        ++kept;
    }
    out.flying_pixels_pct = pct(px.size() - kept, px.size());
    out.temporal_std_mm = kept ? std::sqrt(var_kept / kept) : kNaN;
    out.temporal_std_median_mm = median_of(kept_std);
    out.systematic_error_mm = avg(mean_kept, kept + roi_single) - distance_mm_;
    // Random error as published sensor figures state it: the temporal std of the delivered
    // (quantised) depths, so the quantisation step is reported beside it, not removed from it.
    out.random_error_mm = out.temporal_std_mm;
}

void SeriesAccumulator::finish_plane(DistanceMetrics& out) const {
    const PlaneSums& p = plane_;
    auto per_fit = [&](double sum) { return p.fits ? sum / p.fits : kNaN; };
    out.fill_rate_pct = p.fill / frames_;
    out.plane_fit_rms_mm = per_fit(p.rms);
    out.plane_fit_rms_pct = pct(out.plane_fit_rms_mm, distance_mm_);
    out.z_accuracy_mm = per_fit(p.zacc);
    out.z_accuracy_pct = pct(out.z_accuracy_mm, distance_mm_);
    out.tilt_deg = per_fit(p.tilt);
    out.subpixel_rms_px = p.subpx_fits ? p.subpx / p.subpx_fits : -1;
    out.dqt.plane_fit_rms_mm = per_fit(p.dqt_rms);
    out.dqt.plane_fit_rms_pct = per_fit(p.dqt_rms_pct);
    out.dqt.z_accuracy_mm = per_fit(p.dqt_zacc);
    out.dqt.z_accuracy_pct = pct(out.dqt.z_accuracy_mm, distance_mm_);
    out.dqt.subpixel_rms_px = p.subpx_fits ? p.dqt_subpx / p.subpx_fits : -1;
}

DistanceMetrics SeriesAccumulator::finish(bool keep_images) const {
    if (frames_ == 0) throw ProcessingError("sensor", "", "", "no frames to analyse");
    DistanceMetrics out;
    out.distance_mm = distance_mm_;
    out.frames = frames_;
    out.width = width_;
    out.height = height_;
    out.empty_frames = empty_frames_;
    out.depth_unit_mm = std::max(0.0, unit_mm_);
    out.roi = roi_;
    out.quantization_step_mm = quantization_step(patch_values_);
    finish_dissertation_set(out);
    finish_roi_noise(out);
    finish_plane(out);
    if (keep_images) finish_images(out);
    return out;
}

}  // namespace floorscan::sensor
