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

namespace {
constexpr int kProtocolFrames = 60;  // the dissertation's 60 frames: 4 per second for 15 s

std::string round_str(double v, double step) { return log::str(std::round(v / step) * step); }

// Warnings about one distance: few frames, empty frames, depths far from the stated distance.
void check_distance(const DistanceMetrics& d, const std::string& first_file,
                    std::vector<std::string>& warnings) {
    const std::string at = " at " + round_str(d.distance_mm, 0.1) + " mm";
    if (d.frames < kProtocolFrames) {
        warnings.push_back(log::str("only ", d.frames, " frames", at, " (", first_file,
                                    "): per-pixel ranges and noisy-pixel shares grow with the ",
                                    "frame count; the dissertation's protocol takes 60"));
    }
    if (d.empty_frames > 0) {
        warnings.push_back(log::str(d.empty_frames, " of ", d.frames, " frames", at,
                                    " have no valid pixel (counted as 0 % fill)"));
    }
    if (!(d.mean_depth_mm > 0)) return;
    const double ratio = d.mean_depth_mm / d.distance_mm;
    if (ratio < 0.5 || ratio > 2.0) {
        const double scale = std::pow(10.0, std::round(std::log10(1.0 / ratio)));
        std::string hint = scale == 1000   ? ": the values look like metres (--value-scale 1000)"
                           : scale == 10   ? ": the values look like centimetres (--value-scale 10)"
                           : scale == 1e-3 ? ": the values look like micrometres"
                                           : ": check the units and the stated distance";
        warnings.push_back("implausible units" + at + ": the mean depth is " +
                           round_str(d.mean_depth_mm, 0.001) + " mm, " + round_str(ratio, 0.0001) +
                           " x the stated distance" + hint);
    } else if (std::abs(ratio - 1) > 0.2) {
        warnings.push_back("the mean depth" + at + " is " + round_str(d.mean_depth_mm, 0.1) +
                           " mm, " + round_str(100 * (ratio - 1), 1) +
                           " % off the stated distance: check the distance and the units");
    }
}

std::vector<std::string> frame_count_warnings(const SensorReport& r) {
    int lo = 1 << 30, hi = 0;
    for (const auto& d : r.distances) {
        lo = std::min(lo, d.frames);
        hi = std::max(hi, d.frames);
    }
    if (r.distances.size() < 2 || lo == hi) return {};
    return {log::str("the distances have ", lo, " to ", hi,
                     " frames: ranges and noisy-pixel shares are comparable only at equal counts")};
}

// Reads one series into an accumulator and returns its metrics.
DistanceMetrics analyze_series(depth::SeriesSpec& spec, const depth::InputOptions& input,
                               const AnalysisOptions& options, bool keep_images,
                               depth::Intrinsics* intr, std::string* source) {
    std::unique_ptr<SeriesAccumulator> acc;
    depth::for_each_frame(spec, input, [&](const depth::DepthFrame& frame) {
        if (!acc) {
            if (spec.intrinsics && spec.intrinsics->valid()) {
                *intr = *spec.intrinsics;
                bool bag = spec.files.size() == 1 && spec.files[0].size() > 4 &&
                           spec.files[0].compare(spec.files[0].size() - 4, 4, ".bag") == 0;
                *source = bag ? "bag" : "manifest";
            } else {
                *intr = default_intrinsics(spec.sensor, frame.width, frame.height, source);
            }
            acc = std::make_unique<SeriesAccumulator>(spec.distance_mm, *intr, options);
        }
        acc->add(frame);
    });
    if (acc->frames() < 2) {
        throw InputError("sensor", spec.files[0], "",
                         log::str(acc->frames(), " frame at ", spec.distance_mm,
                                  " mm: the per-pixel temporal metrics need at least 2 frames "
                                  "(the dissertation takes 60)"));
    }
    DistanceMetrics m = acc->finish(keep_images);
    m.sensor = spec.sensor;
    return m;
}
}  // namespace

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

SensorFacts facts_of(const SensorReport& r) {
    SensorFacts f;
    f.sensor = r.sensor;
    f.method = r.method;
    f.noise_model = r.noise_model;
    const bool diss = r.method == Method::kDissertation;
    for (const auto& d : r.distances) {
        DistanceFacts x;
        x.distance_mm = d.distance_mm;
        x.noisy_pct = diss ? d.dissertation.noisy_pixels_pct : d.noisy_pixels_pct;
        x.accuracy_pct = diss ? d.dissertation.offset_clean_pct : d.z_accuracy_pct;
        x.fill_pct = d.fill_rate_pct;
        x.plane_rms_pct = d.plane_fit_rms_pct;
        f.distances.push_back(x);
    }
    if (r.resolution) {
        const auto& res = r.resolution->result;
        f.resolution = ResolutionFacts{r.resolution->distance_mm, res.mean_abs_error_mm,
                                       res.mean_abs_error_pct, static_cast<int>(res.regions.size()),
                                       res.missing};
    }
    if (r.room) {
        f.room =
            RoomFacts{r.room->room, r.room->check.max_abs_error_pct, r.room->check.max_abs_error_m};
    }
    return f;
}

void update_summary(SensorReport& r) {
    r.summary = summarize_sensor(facts_of(r), r.thresholds);
    r.usable_min_mm = r.summary.usable_min_mm;
    r.usable_range_mm = r.summary.usable_max_mm;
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
            report.warnings.push_back("wall tilted " + round_str(d.tilt_deg, 0.1) + " deg at " +
                                      log::str(d.distance_mm) + " mm (more than " +
                                      log::str(options.tilt_warn_deg) +
                                      "): align the sensor with the wall");
        }
    }
    for (const auto& w : frame_count_warnings(report)) report.warnings.push_back(w);
    report.method = options.method;
    report.noise_model = fit_polynomial(z, sigma, 2);
    report.bias_model = fit_polynomial(z, bias, 2);
    update_summary(report);
}

std::vector<SensorReport> analyze_input(const std::string& input,
                                        const depth::InputOptions& input_options,
                                        const AnalysisOptions& options,
                                        const Thresholds& thresholds, bool keep_images) {
    options.validate();
    thresholds.validate();
    auto series = depth::discover_series(input, input_options);
    std::map<std::string, SensorReport> reports;
    std::vector<std::string> order;
    Progress progress("sensor: analysing", series.size());
    std::size_t done = 0;
    for (auto& spec : series) {
        auto start = std::chrono::steady_clock::now();
        std::string source;
        depth::Intrinsics intr;
        DistanceMetrics m =
            analyze_series(spec, input_options, options, keep_images, &intr, &source);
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
            r.thresholds = thresholds;
            if (!intr.known) {
                r.warnings.push_back("no intrinsics in the input: deprojection uses " + source);
            }
        }
        check_distance(m, spec.files[0], r.warnings);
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

ResolutionRun analyze_resolution(const std::string& scene, const std::string& regions_file,
                                 depth::InputOptions input) {
    ResolutionRun run;
    run.scene = scene;
    run.regions_file = regions_file;
    ResolutionSpec spec = read_resolution_spec(regions_file);
    if (input.distance_mm <= 0 && spec.wall_distance_mm > 0) {
        // The regions' tape distance stands in for file names without one.
        try {
            depth::discover_series(scene, input);
        } catch (const InputError&) {
            input.distance_mm = spec.wall_distance_mm;
        }
    }
    auto reports = analyze_input(scene, input, AnalysisOptions{}, Thresholds{}, true);
    if (reports.size() != 1 || reports[0].distances.size() != 1) {
        throw InputError("sensor", scene, "",
                         "a resolution scene is one sensor at one distance, found " +
                             std::to_string(reports.size()) + " sensors");
    }
    const auto& d = reports[0].distances[0];
    if (spec.wall_distance_mm <= 0) spec.wall_distance_mm = d.distance_mm;
    run.sensor = reports[0].sensor;
    run.distance_mm = d.distance_mm;
    run.frames = d.frames;
    run.result = measure_resolution(d.mean_image, d.width, d.height, spec);
    return run;
}

}  // namespace floorscan::sensor
