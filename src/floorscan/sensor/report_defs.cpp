// The definitions section of a sensor report: every column with its % base, and under the
// dissertation method the differences from the default definitions.
#include "floorscan/sensor/number_text.h"
#include "floorscan/sensor/report_parts.h"

namespace floorscan::sensor {

namespace {
std::vector<std::vector<std::string>> definitions(const AnalysisOptions& o, bool diss) {
    const std::string noisy = number_text(o.noisy_range_mm, 0);
    const std::string base = diss ? "% of all pixels" : "% of pixels with >= 2 valid samples";
    return {
        {"zero px", "zero (invalid) samples", "% of pixels x frames"},
        {"never valid", "pixels without any valid sample", "% of all pixels"},
        {"per-pixel mean",
         diss ? "sum of the pixel's samples, zeros included, / frames"
              : "mean of the pixel's valid samples",
         "mm"},
        {"per-pixel range",
         diss ? "max - min of the pixel's samples, a zero sample counting as 0"
              : "max - min of the pixel's valid samples (>= 2 of them)",
         "mm"},
        {"noisy px", "pixels whose per-pixel range exceeds " + noisy + " mm", base},
        {"range bins",
         "per-pixel ranges in bins 0, 1 ... 5, 6-10, 11-15, 16-25, 26+ mm (range "
         "rounded to the depth unit, then the first bin whose upper limit is >= it)",
         base},
        {"mean depth, clean mean", "mean of the per-pixel means, all / without noisy pixels", "mm"},
        {"offset, clean offset", diss ? "|mean depth - GT| / GT" : "(mean depth - GT) / GT",
         "% of the tape distance GT"},
        {"avg range, clean range", "mean per-pixel range, all / without noisy pixels", "mm"},
        {"fill", "valid ROI pixels per frame, averaged over frames", "% of ROI pixels"},
        {"plane RMS",
         "RMS of the perpendicular distances to the plane fitted (orthogonal least "
         "squares) to the ROI points after trimming " +
             number_text(100 * o.trim_fraction, 1) + " % of depths at each end",
         "mm; % of GT"},
        {"Z accuracy",
         "median over the ROI of the signed offset along z from the GT plane (the "
         "fitted normal, through GT on the optical axis); > 0: reads too far",
         "% of GT"},
        {"subpixel RMS",
         "RMS of fB/z - fB/z_plane along each pixel's ray (f: focal length, B: "
         "baseline)",
         "px"},
        {"DQT Z accuracy, plane RMS, subpixel RMS",
         "the Depth Quality Tool's: plane fitted to "
         "every ROI point, errors perpendicular to it",
         "% of GT; % of the plane's distance; px"},
        {"random error",
         "RMS of the per-pixel temporal std (n - 1) over ROI pixels, flying "
         "pixels left out",
         "mm"},
        {"flying px",
         "ROI pixels with a sample further from their mean than n Gaussian samples "
         "of the ROI's median std would stray (false-alarm rate " +
             number_text(o.flying_false_alarm, 4) + ")",
         "% of ROI pixels with >= 2 samples"},
        {"temporal noise", "median over ROI pixels of std / mean", "% of the pixel's mean"},
        {"systematic error", "mean of the ROI's per-pixel means (flying pixels left out) - GT",
         "mm"},
        {"step", "median gap between distinct depths of the central 32 x 32 pixels", "mm"},
        {"depth unit",
         "what every depth is a whole multiple of (snapped to it before ranges "
         "are binned); continuous: none",
         "mm"},
    };
}
}  // namespace

void add_definitions(doc::Document& d, const SensorReport& r, const AnalysisOptions& o) {
    const bool diss = r.method == Method::kDissertation;
    if (diss) {
        d.section("Differences from the default definitions");
        d.list(
            {"Zero samples: the dissertation's per-pixel mean and range take them as depth 0 "
             "(a pixel with one dropout has a range equal to its maximum and counts as noisy); "
             "the default leaves zero samples out.",
             "Percentages: noisy pixels and range bins are % of all pixels (never-valid pixels "
             "fall in bin 0); the default takes % of pixels with at least 2 valid samples.",
             "Offset: |mean - GT| / GT, unsigned, of the means with zeros; the default is "
             "signed, (mean - GT) / GT, over valid samples.",
             "Accuracy verdict: the offset without noisy pixels; the default uses the Intel "
             "DQT Z accuracy.",
             "Kept in both: the range (not the mean depth) is compared with the noisy "
             "threshold, and ranges are not capped at 3 m (the two bugs of the "
             "dissertation's script)."});
    }
    d.section("Definitions");
    d.text(
        "GT: the tape-measured distance from the sensor to the wall along the optical axis. "
        "Method: " +
        std::string(method_name(r.method)) + ". Intrinsics: fx " + number_text(r.intrinsics.fx, 1) +
        ", fy " + number_text(r.intrinsics.fy, 1) + ", cx " + number_text(r.intrinsics.cx, 1) +
        ", cy " + number_text(r.intrinsics.cy, 1) + " px" +
        (r.intrinsics.baseline_mm > 0
             ? ", baseline " + number_text(r.intrinsics.baseline_mm, 2) + " mm"
             : "") +
        " (" + r.intrinsics_source + "). Sources: docs/sensor-metrics.md.");
    doc::Table t{"definitions", {"quantity", "definition", "unit or % base"}, definitions(o, diss)};
    d.table(t);
}

}  // namespace floorscan::sensor
