#include "floorscan/sensor/simulate.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "floorscan/core/atomic_file.h"
#include "floorscan/core/error.h"
#include "floorscan/core/log.h"
#include "floorscan/depth/readers.h"

namespace floorscan::sensor {

namespace {
constexpr double kPi = 3.14159265358979323846;

// Offsets of the resolution scene's boxes from the wall (mm), as the dissertation's objects.
constexpr double kSceneOffsets[] = {10, 20, 50, 100, 200};

int decimals_for(const sim::NoiseModel& m) {
    // RealSense and Kinect v2 deliver whole millimetres; the others keep 0.01 mm.
    return m.kind == sim::SensorKind::kRealsenseD435 || m.kind == sim::SensorKind::kKinectV2 ? 0
                                                                                             : 2;
}

std::string distance_token(double d) {
    std::ostringstream s;
    if (std::abs(d - std::round(d)) < 1e-9) {
        s << static_cast<long long>(std::llround(d));
    } else {
        s << d;
    }
    return s.str();
}
}  // namespace

void SimulateOptions::validate() const {
    sim::noise_model(model);  // throws UsageError for unknown names
    auto bad = [](const std::string& what) { throw UsageError("sensor", "", "", what); };
    if (distances_mm.empty()) bad("no distances to simulate");
    for (double d : distances_mm) {
        if (!(d > 0)) bad("distances must be positive");
    }
    if (frames < 1 || frames > 10000) bad("frames must be 1 to 10000");
    if (width < 0 || height < 0 || width > 8192 || height > 8192) bad("bad image size");
    if (!(std::abs(tilt_deg) < 60)) bad("the tilt must be below 60 degrees");
    if (format != "csv" && format != "png") bad("the format must be csv or png");
    if (!(scene_distance_mm >= 0)) bad("the scene distance must be positive");
    if (!(std::abs(bias_pct) < 50)) bad("the bias must be within 50 %");
    if (!(flying_fraction >= 0 && flying_fraction < 1)) bad("the flying share must be in [0, 1)");
}

std::vector<double> parse_distances(const std::string& spec) {
    auto num = [&](const std::string& s) {
        double v = 0;
        auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
        if (ec != std::errc() || p != s.data() + s.size() || !(v > 0)) {
            throw UsageError("sensor", "", "", "bad distance \"" + s + "\" in \"" + spec + "\"");
        }
        return v;
    };
    std::vector<double> out;
    if (spec.find(':') != std::string::npos) {
        std::vector<std::string> parts;
        std::stringstream in(spec);
        std::string t;
        while (std::getline(in, t, ':')) parts.push_back(t);
        if (parts.size() != 3) {
            throw UsageError("sensor", "", "",
                             "distances as START:STOP:STEP, got \"" + spec + "\"");
        }
        double a = num(parts[0]), b = num(parts[1]), step = num(parts[2]);
        if (b < a) throw UsageError("sensor", "", "", "STOP is below START in \"" + spec + "\"");
        for (int i = 0; a + i * step <= b + 1e-9 && i < 10000; ++i) out.push_back(a + i * step);
    } else {
        std::stringstream in(spec);
        std::string t;
        while (std::getline(in, t, ',')) out.push_back(num(t));
    }
    return out;
}

std::string file_token(const std::string& model) {
    std::string t;
    for (char c : model) {
        if (c != '_') t += c;
    }
    return t;
}

depth::DepthFrame render_wall(const sim::NoiseModel& model, int width, int height, double focal_px,
                              double distance_mm, double tilt_deg, unsigned long long seed) {
    std::mt19937_64 rng(seed);
    depth::DepthFrame f;
    f.width = width;
    f.height = height;
    f.mm.resize(static_cast<std::size_t>(width) * height);
    const double t = tilt_deg * kPi / 180.0;
    const double nx = std::sin(t), nz = std::cos(t);
    const double cx = (width - 1) / 2.0, cy = (height - 1) / 2.0;
    const double d_m = distance_mm / 1000.0;
    for (int y = 0; y < height; ++y) {
        for (int x = 0; x < width; ++x) {
            // Ray (u, v, 1) meets the plane n . p = d cos t at z = d cos t / (n . ray).
            double z = d_m * nz / (nx * (x - cx) / focal_px + nz);
            double s = model.sample(z, rng);
            f.mm[static_cast<std::size_t>(y) * width + x] =
                std::isfinite(s) && s > 0 ? static_cast<float>(s * 1000.0) : 0.0f;
        }
    }
    (void)cy;
    return f;
}

void add_flying_pixels(depth::DepthFrame& frame, const sim::NoiseModel& model, double true_mm,
                       double fraction, std::mt19937_64& rng) {
    if (!(fraction > 0)) return;
    std::uniform_real_distribution<double> u(0.0, 1.0), factor(0.6, 1.4);
    for (float& v : frame.mm) {
        if (!(v > 0) || u(rng) >= fraction) continue;
        v = static_cast<float>(model.quantize(true_mm * factor(rng) / 1000.0) * 1000.0);
    }
}

double scene_distance(const sim::NoiseModel& model, const SimulateOptions& options) {
    if (options.scene_distance_mm > 0) return options.scene_distance_mm;
    const double nearest_box =
        *std::max_element(std::begin(kSceneOffsets), std::end(kSceneOffsets));
    const double lo = model.min_range_m * 1000.0 + nearest_box + 50, hi = model.max_range_m * 1000;
    double best = 0;
    for (double d : options.distances_mm) {
        if (d < lo || d > hi) continue;
        if (best == 0 || std::abs(d - 1500) < std::abs(best - 1500)) best = d;
    }
    return best > 0 ? best : std::min(hi, std::max(lo, 1500.0));
}

namespace {
struct Writer {
    const SimulateOptions& options;
    int decimals = 0;
    std::vector<std::string> files;
    void operator()(const std::string& path, const depth::DepthFrame& f) {
        if (options.format == "png") {
            depth::write_png_frame(path, f);
        } else {
            depth::write_csv_frame(path, f, decimals);
        }
        files.push_back(path);
    }
};

// One frame of the wall at d (mm) as the simulated sensor delivers it: bias, noise, flying pixels.
depth::DepthFrame wall_frame(const sim::NoiseModel& model, int width, int height, double focal,
                             double d, const SimulateOptions& o, unsigned long long seed) {
    const double seen = d * (1 + o.bias_pct / 100);
    auto f = render_wall(model, width, height, focal, seen, o.tilt_deg, seed);
    std::mt19937_64 rng(seed ^ 0x9E3779B97F4A7C15ULL);
    add_flying_pixels(f, model, seen, o.flying_fraction, rng);
    return f;
}

void write_scene(const std::string& out_dir, const sim::NoiseModel& model, int width, int height,
                 double focal, const SimulateOptions& options, Writer& write) {
    const double d = scene_distance(model, options);
    const std::string scene = out_dir + "/scene";
    std::filesystem::create_directories(scene);
    nlohmann::json regions;
    regions["wall_distance_mm"] = d;
    regions["wall"] = {{"x0", 0}, {"y0", 0}, {"x1", width}, {"y1", height / 6}};
    regions["regions"] = nlohmann::json::array();
    const int n = static_cast<int>(std::size(kSceneOffsets));
    const int box_w = width / (n + 1), box_h = height / 3, y0 = height / 2 - box_h / 2;
    std::vector<std::array<int, 4>> boxes;
    for (int k = 0; k < n; ++k) {
        int x0 = box_w / (n + 1) * (k + 1) + box_w * k;
        boxes.push_back({x0, y0, x0 + box_w, y0 + box_h});
        regions["regions"].push_back({{"label", "box_" + distance_token(kSceneOffsets[k]) + "mm"},
                                      {"x0", x0},
                                      {"y0", y0},
                                      {"x1", x0 + box_w},
                                      {"y1", y0 + box_h},
                                      {"offset_mm", kSceneOffsets[k]}});
    }
    const std::string token = file_token(model.name);
    const std::string ext = options.format == "png" ? ".png" : ".csv";
    for (int i = 0; i < options.frames; ++i) {
        auto f = render_wall(model, width, height, focal, d, 0.0, options.seed * 7919ULL + i);
        std::mt19937_64 rng(options.seed * 104729ULL + i);
        for (int k = 0; k < n; ++k) {
            double z = (d - kSceneOffsets[k]) / 1000.0;
            for (int y = boxes[k][1]; y < boxes[k][3]; ++y) {
                for (int x = boxes[k][0]; x < boxes[k][2]; ++x) {
                    double s = model.sample(z, rng);
                    f.mm[static_cast<std::size_t>(y) * width + x] =
                        std::isfinite(s) && s > 0 ? static_cast<float>(s * 1000.0) : 0.0f;
                }
            }
        }
        write(log::str(scene, "/", token, "_", distance_token(d), "_", i, ext), f);
    }
    write_file_atomic(scene + "/regions.json", regions.dump(2) + "\n");
    write.files.push_back(scene + "/regions.json");
}

nlohmann::json truth_header(const sim::NoiseModel& model, int width, int height, double focal,
                            const SimulateOptions& options) {
    nlohmann::json truth;
    truth["schema"] = "floorscan.sensor-simulation/1";
    truth["model"] = model.name;
    truth["width"] = width;
    truth["height"] = height;
    truth["fx"] = focal;
    truth["fy"] = focal;
    truth["cx"] = (width - 1) / 2.0;
    truth["cy"] = (height - 1) / 2.0;
    truth["tilt_deg"] = options.tilt_deg;
    truth["frames"] = options.frames;
    truth["format"] = options.format;
    truth["bias_pct"] = options.bias_pct;
    truth["flying_fraction"] = options.flying_fraction;
    truth["distances"] = nlohmann::json::array();
    return truth;
}
}  // namespace

std::vector<std::string> simulate_recording(const std::string& out_dir,
                                            const SimulateOptions& options) {
    options.validate();
    const sim::NoiseModel& model = sim::noise_model(options.model);
    const int width = options.width ? options.width : model.width_px;
    const int height = options.height ? options.height : model.height_px;
    const double focal = model.focal_px * width / model.width_px;
    std::filesystem::create_directories(out_dir);
    Writer write{options, options.format == "png" ? 0 : decimals_for(model), {}};
    const std::string token = file_token(model.name);
    const std::string ext = options.format == "png" ? ".png" : ".csv";
    nlohmann::json truth = truth_header(model, width, height, focal, options);
    const int frame_digits = options.frames > 100 ? 4 : 2;
    for (std::size_t di = 0; di < options.distances_mm.size(); ++di) {
        const double d = options.distances_mm[di];
        const double seen = d * (1 + options.bias_pct / 100) / 1000.0;
        if (seen < model.min_range_m || seen > model.max_range_m) {
            log::warn(log::str("sensor simulate: ", d, " mm is outside the ", model.name,
                               " range (", model.min_range_m, " to ", model.max_range_m,
                               " m): skipped"));
            continue;
        }
        truth["distances"].push_back(
            {{"distance_mm", d},
             {"sigma_mm", model.sigma_m(seen) * 1000.0},
             {"bias_mm", (seen * 1000.0 - d)},
             {"quantization_step_mm", model.quantization_step_m(seen) * 1000.0},
             {"dropout", model.dropout}});
        for (int i = 0; i < options.frames; ++i) {
            auto f = wall_frame(model, width, height, focal, d, options,
                                options.seed * 1000003ULL + di * 10007ULL + i);
            std::string n = std::to_string(i);
            n.insert(0, std::max(0, frame_digits - static_cast<int>(n.size())), '0');
            write(log::str(out_dir, "/", token, "_", distance_token(d), "_", n, ext), f);
        }
    }
    if (truth["distances"].empty()) {
        throw UsageError("sensor", "", "", "no distance lies in the range of " + model.name);
    }
    if (options.resolution_scene) write_scene(out_dir, model, width, height, focal, options, write);
    write_file_atomic(out_dir + "/simulation.json", truth.dump(2) + "\n");
    write.files.push_back(out_dir + "/simulation.json");
    return write.files;
}

}  // namespace floorscan::sensor
