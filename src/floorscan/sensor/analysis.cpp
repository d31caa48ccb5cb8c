#include "floorscan/sensor/analysis.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>

#include "floorscan/core/error.h"
#include "floorscan/core/log.h"
#include "floorscan/core/progress.h"
#include "floorscan/sim/depth_noise.h"

namespace floorscan::sensor {

depth::Intrinsics default_intrinsics(const std::string& sensor, int width, int height,
                                     std::string* source) {
    depth::Intrinsics intr;
    double focal = 0;
    double reference_width = 640;
    std::string what;
    auto bare = [](std::string s) {
        s.erase(std::remove(s.begin(), s.end(), '_'), s.end());
        return s;
    };
    for (const auto& name : sim::noise_model_names()) {
        // File names cannot hold '_' in the sensor token, so "kinectv1" matches "kinect_v1".
        if (bare(name) == bare(sensor)) {
            const auto& m = sim::noise_model(name);
            focal = m.focal_px;
            reference_width = m.width_px;
            what = name + " model";
            if (m.kind == sim::SensorKind::kRealsenseD435) intr.baseline_mm = 50.0;
            if (m.kind == sim::SensorKind::kKinectV1) intr.baseline_mm = 75.0;
        }
    }
    if (focal <= 0) {
        // 58 degrees across 640 px: f = 320 / tan(29 deg) ~ 577 px, the Kinect v1 depth camera.
        focal = 0.5 * reference_width / std::tan(29.0 * 3.14159265358979323846 / 180.0);
        what = "58 degree field of view";
    }
    intr.fx = intr.fy = focal * width / reference_width;
    intr.cx = (width - 1) / 2.0;
    intr.cy = (height - 1) / 2.0;
    intr.known = false;
    if (source) *source = "default (" + what + ")";
    return intr;
}

void summarize(SensorReport& report, const AnalysisOptions& options) {
    std::sort(report.distances.begin(), report.distances.end(),
              [](const DistanceMetrics& a, const DistanceMetrics& b) {
                  return a.distance_mm < b.distance_mm;
              });
    std::vector<double> z, sigma, bias;
    for (const auto& d : report.distances) {
        z.push_back(d.distance_mm / 1000.0);
        sigma.push_back(d.random_error_mm);
        bias.push_back(d.systematic_error_mm);
        if (d.tilt_deg > options.tilt_warn_deg) {
            report.warnings.push_back("wall tilted " + log::str(std::round(d.tilt_deg * 10) / 10) +
                                      " deg at " + log::str(d.distance_mm) + " mm (more than " +
                                      log::str(options.tilt_warn_deg) +
                                      "): align the sensor with the wall");
        }
    }
    report.noise_model = fit_polynomial(z, sigma, 2);
    report.bias_model = fit_polynomial(z, bias, 2);
    // The longest run of consecutive distances that all pass; ties go to the nearer run.
    double best_lo = 0, best_hi = 0, lo = 0;
    bool in_run = false;
    for (const auto& d : report.distances) {
        double acc = std::isfinite(d.z_accuracy_pct) ? d.z_accuracy_pct : d.offset_pct;
        bool pass = d.fill_rate_pct >= options.usable_fill_pct &&
                    std::abs(acc) <= options.usable_accuracy_pct;
        if (pass) {
            if (!in_run) lo = d.distance_mm;
            in_run = true;
            if (d.distance_mm - lo > best_hi - best_lo || best_hi == 0) {
                best_lo = lo;
                best_hi = d.distance_mm;
            }
        } else {
            in_run = false;
        }
    }
    report.usable_min_mm = best_lo;
    report.usable_range_mm = best_hi;
}

std::vector<SensorReport> analyze_input(const std::string& input,
                                        const depth::InputOptions& input_options,
                                        const AnalysisOptions& options, bool keep_images) {
    options.validate();
    auto series = depth::discover_series(input, input_options);
    std::map<std::string, SensorReport> reports;
    std::vector<std::string> order;
    Progress progress("sensor: analysing", series.size());
    std::size_t done = 0;
    for (auto& spec : series) {
        auto start = std::chrono::steady_clock::now();
        std::unique_ptr<SeriesAccumulator> acc;
        std::string source;
        depth::Intrinsics intr;
        depth::for_each_frame(spec, input_options, [&](const depth::DepthFrame& frame) {
            if (!acc) {
                if (spec.intrinsics && spec.intrinsics->valid()) {
                    intr = *spec.intrinsics;
                    bool bag = spec.files.size() == 1 && spec.files[0].size() > 4 &&
                               spec.files[0].compare(spec.files[0].size() - 4, 4, ".bag") == 0;
                    source = bag ? "bag" : "manifest";
                } else {
                    intr = default_intrinsics(spec.sensor, frame.width, frame.height, &source);
                }
                acc = std::make_unique<SeriesAccumulator>(spec.distance_mm, intr, options);
            }
            acc->add(frame);
        });
        DistanceMetrics m = acc->finish(keep_images);
        m.sensor = spec.sensor;
        double seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        log::verbose(log::str("sensor: ", spec.sensor, " at ", spec.distance_mm, " mm: ", m.frames,
                              " frames ", m.width, "x", m.height, " in ", seconds, " s"));
        auto [it, fresh] = reports.try_emplace(spec.sensor);
        SensorReport& r = it->second;
        if (fresh) {
            order.push_back(spec.sensor);
            r.sensor = spec.sensor;
            r.intrinsics = intr;
            r.intrinsics_source = source;
            if (!intr.known) {
                log::warn("sensor: " + spec.sensor + ": no intrinsics in the input, using " +
                          source);
                r.warnings.push_back("no intrinsics in the input: deprojection uses " + source);
            }
        }
        r.seconds += seconds;
        r.distances.push_back(std::move(m));
        progress.update(++done);
    }
    progress.finish();
    std::vector<SensorReport> out;
    for (const auto& name : order) {
        SensorReport& r = reports[name];
        summarize(r, options);
        out.push_back(std::move(r));
    }
    return out;
}

}  // namespace floorscan::sensor
