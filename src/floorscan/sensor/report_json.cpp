// metrics.json: every number of the report, by key (docs/sensor-metrics.md).
#include <cmath>

#include "floorscan/core/version.h"
#include "floorscan/sensor/compare.h"
#include "floorscan/sensor/report.h"

namespace floorscan::sensor {

namespace {
nlohmann::json num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

nlohmann::json bins_json(const std::array<double, kRangeBins>& b) {
    nlohmann::json j;
    const auto& labels = range_bin_labels();
    for (int i = 0; i < kRangeBins; ++i) j[labels[i]] = num(b[i]);
    return j;
}

nlohmann::json poly_json(const Polynomial& p, const char* units) {
    nlohmann::json cov = nlohmann::json::array();
    for (const auto& row : p.cov) cov.push_back({row[0], row[1], row[2]});
    return {{"a", num(p.c[0])},
            {"b", num(p.c[1])},
            {"c", num(p.c[2])},
            {"degree", p.degree},
            {"rms_mm", num(p.rms)},
            {"dof", p.dof},
            {"cov", cov},
            {"units", units},
            {"at_1m_mm", num(p(1.0))},
            {"ci95_at_1m_mm", num(p.ci95(1.0))},
            {"at_3m_mm", num(p(3.0))},
            {"ci95_at_3m_mm", num(p.ci95(3.0))}};
}

nlohmann::json test_json(const TestResult& t) {
    return {{"key", t.key},     {"name", t.name},    {"value", num(t.value)},  {"limit", t.limit},
            {"upper", t.upper}, {"unit", t.unit},    {"measured", t.measured}, {"pass", t.pass},
            {"miss", t.miss},   {"detail", t.detail}};
}

nlohmann::json distance_json(const DistanceMetrics& d, const DistanceVerdict* v) {
    const DissertationSet& s = d.dissertation;
    nlohmann::json verdict;
    if (v) {
        verdict["pass"] = v->pass;
        for (const auto& t : v->tests) verdict[t.key] = test_json(t);
    }
    return {
        {"distance_mm", d.distance_mm},
        {"frames", d.frames},
        {"empty_frames", d.empty_frames},
        {"width", d.width},
        {"height", d.height},
        {"depth_unit_mm", d.depth_unit_mm > 0 ? num(d.depth_unit_mm) : nlohmann::json()},
        {"roi", {d.roi.x0, d.roi.y0, d.roi.x1, d.roi.y1}},
        {"zero_pixels_pct", num(d.zero_pixels_pct)},
        {"never_valid_pct", num(d.never_valid_pct)},
        {"noisy_pixels_pct", num(d.noisy_pixels_pct)},
        {"mean_depth_mm", num(d.mean_depth_mm)},
        {"mean_depth_clean_mm", num(d.mean_depth_clean_mm)},
        {"offset_pct", num(d.offset_pct)},
        {"offset_clean_pct", num(d.offset_clean_pct)},
        {"avg_range_mm", num(d.avg_range_mm)},
        {"avg_range_clean_mm", num(d.avg_range_clean_mm)},
        {"range_bins_pct", bins_json(d.range_bins_pct)},
        {"dissertation",
         {{"noisy_pixels_pct", num(s.noisy_pixels_pct)},
          {"range_bins_pct", bins_json(s.range_bins_pct)},
          {"avg_range_mm", num(s.avg_range_mm)},
          {"avg_range_clean_mm", num(s.avg_range_clean_mm)},
          {"mean_depth_mm", num(s.mean_depth_mm)},
          {"mean_depth_clean_mm", num(s.mean_depth_clean_mm)},
          {"offset_pct", num(s.offset_pct)},
          {"offset_clean_pct", num(s.offset_clean_pct)}}},
        {"temporal_std_mm", num(d.temporal_std_mm)},
        {"temporal_std_all_mm", num(d.temporal_std_all_mm)},
        {"temporal_std_median_mm", num(d.temporal_std_median_mm)},
        {"flying_pixels_pct", num(d.flying_pixels_pct)},
        {"random_error_mm", num(d.random_error_mm)},
        {"systematic_error_mm", num(d.systematic_error_mm)},
        {"temporal_noise_pct", num(d.temporal_noise_pct)},
        {"fill_rate_pct", num(d.fill_rate_pct)},
        {"plane_fit_rms_mm", num(d.plane_fit_rms_mm)},
        {"plane_fit_rms_pct", num(d.plane_fit_rms_pct)},
        {"z_accuracy_pct", num(d.z_accuracy_pct)},
        {"z_accuracy_mm", num(d.z_accuracy_mm)},
        {"subpixel_rms_px", d.subpixel_rms_px >= 0 ? num(d.subpixel_rms_px) : nlohmann::json()},
        {"dqt",
         {{"z_accuracy_mm", num(d.dqt.z_accuracy_mm)},
          {"z_accuracy_pct", num(d.dqt.z_accuracy_pct)},
          {"plane_fit_rms_mm", num(d.dqt.plane_fit_rms_mm)},
          {"plane_fit_rms_pct", num(d.dqt.plane_fit_rms_pct)},
          {"subpixel_rms_px",
           d.dqt.subpixel_rms_px >= 0 ? num(d.dqt.subpixel_rms_px) : nlohmann::json()}}},
        {"quantization_step_mm", num(d.quantization_step_mm)},
        {"tilt_deg", num(d.tilt_deg)},
        {"verdict", verdict},
    };
}
}  // namespace

nlohmann::json summary_json(const Summary& s) {
    nlohmann::json tests = nlohmann::json::array();
    for (const auto& t : s.tests) tests.push_back(test_json(t));
    return {{"pass", s.pass},
            {"failed", s.failed},
            {"not_measured", s.not_measured},
            {"total_miss", s.total_miss},
            {"usable_min_mm", s.usable_min_mm},
            {"usable_max_mm", s.usable_max_mm},
            {"explanation", s.explanation},
            {"tests", tests}};
}

nlohmann::json resolution_json(const ResolutionRun& run) {
    const ResolutionResult& r = run.result;
    nlohmann::json regions = nlohmann::json::array();
    for (const auto& rr : r.regions) {
        regions.push_back({{"label", rr.label},
                           {"true_offset_mm", rr.true_offset_mm},
                           {"true_distance_mm", rr.true_distance_mm},
                           {"measured_offset_mm", num(rr.measured_offset_mm)},
                           {"error_mm", num(rr.error_mm)},
                           {"error_pct", num(rr.error_pct)},
                           {"valid_pct", rr.valid_pct}});
    }
    return {{"schema", "floorscan.sensor-resolution/1"},
            {"sensor", run.sensor},
            {"scene", run.scene},
            {"regions_file", run.regions_file},
            {"distance_mm", run.distance_mm},
            {"frames", run.frames},
            {"wall_depth_mm", r.wall_depth_mm},
            {"wall_from_region", r.wall_from_region},
            {"regions", regions},
            {"regions_count", static_cast<int>(r.regions.size())},
            {"missing", r.missing},
            {"mean_abs_error_mm", num(r.mean_abs_error_mm)},
            {"mean_abs_error_pct", num(r.mean_abs_error_pct)},
            {"mean_error_mm", num(r.mean_error_mm)}};
}

nlohmann::json report_json(const SensorReport& r, const AnalysisOptions& o) {
    nlohmann::json j;
    j["schema"] = "floorscan.sensor/1";
    j["floorscan_version"] = kVersion;
    j["sensor"] = r.sensor;
    j["method"] = method_name(r.method);
    j["intrinsics"] = {
        {"fx", r.intrinsics.fx},
        {"fy", r.intrinsics.fy},
        {"cx", r.intrinsics.cx},
        {"cy", r.intrinsics.cy},
        {"baseline_mm", num(r.intrinsics.baseline_mm > 0 ? r.intrinsics.baseline_mm : NAN)},
        {"source", r.intrinsics_source}};
    j["options"] = {{"noisy_range_mm", o.noisy_range_mm},
                    {"roi_fraction", o.roi_fraction},
                    {"roi_px", o.roi_px.empty() ? nlohmann::json()
                                                : nlohmann::json({o.roi_px.x0, o.roi_px.y0,
                                                                  o.roi_px.x1, o.roi_px.y1})},
                    {"trim_fraction", o.trim_fraction},
                    {"tilt_warn_deg", o.tilt_warn_deg},
                    {"flying_false_alarm", o.flying_false_alarm}};
    j["thresholds"] = thresholds_json(r.thresholds);
    j["distances"] = nlohmann::json::array();
    for (std::size_t i = 0; i < r.distances.size(); ++i) {
        const DistanceVerdict* v =
            i < r.summary.distances.size() ? &r.summary.distances[i] : nullptr;
        j["distances"].push_back(distance_json(r.distances[i], v));
    }
    j["noise_model"] = poly_json(r.noise_model, "random_error_mm = a + b*z_m + c*z_m^2");
    j["bias_model"] = poly_json(r.bias_model, "systematic_error_mm = a + b*z_m + c*z_m^2");
    j["usable_range_mm"] = r.usable_range_mm;
    j["usable_min_mm"] = r.usable_min_mm;
    j["summary"] = summary_json(r.summary);
    j["resolution"] = r.resolution ? resolution_json(*r.resolution) : nlohmann::json();
    j["room"] = r.room ? room_json(*r.room) : nlohmann::json();
    j["warnings"] = r.warnings;
    j["analysis_seconds"] = r.seconds;
    return j;
}

}  // namespace floorscan::sensor
