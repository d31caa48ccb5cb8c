#include "floorscan/sensor/resolution.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "floorscan/core/error.h"
#include "floorscan/sensor/json_file.h"

namespace floorscan::sensor {

namespace {
Region parse_region(const nlohmann::json& e, const std::string& path, const std::string& where,
                    bool need_offset) {
    if (!e.is_object()) throw FormatError("sensor", path, where, "a region must be an object");
    auto get_int = [&](const char* key) {
        if (!e.contains(key) || !e[key].is_number()) {
            throw FormatError("sensor", path, where, std::string("needs a number \"") + key + "\"");
        }
        return static_cast<int>(std::lround(e[key].get<double>()));
    };
    Region r;
    r.label = e.value("label", where);
    if (e.contains("x") && e.contains("y")) {
        r.x0 = get_int("x");
        r.y0 = get_int("y");
        r.x1 = r.x0 + 1;
        r.y1 = r.y0 + 1;
    } else {
        r.x0 = get_int("x0");
        r.y0 = get_int("y0");
        r.x1 = get_int("x1");
        r.y1 = get_int("y1");
    }
    if (r.x1 <= r.x0 || r.y1 <= r.y0 || r.x0 < 0 || r.y0 < 0) {
        throw FormatError("sensor", path, where, "empty or negative region bounds");
    }
    if (need_offset) {
        if (!e.contains("offset_mm") || !e["offset_mm"].is_number()) {
            throw FormatError("sensor", path, where, "needs a number \"offset_mm\"");
        }
        r.offset_mm = e["offset_mm"].get<double>();
    }
    return r;
}

double median(std::vector<float> v) {
    if (v.empty()) return NAN;
    auto mid = v.begin() + v.size() / 2;
    std::nth_element(v.begin(), mid, v.end());
    double hi = *mid;
    if (v.size() % 2) return hi;
    return 0.5 * (hi + *std::max_element(v.begin(), mid));
}

std::vector<float> values_in(const std::vector<float>& img, int w, int h, const Region& r) {
    std::vector<float> out;
    for (int y = r.y0; y < std::min(h, r.y1); ++y) {
        for (int x = r.x0; x < std::min(w, r.x1); ++x) {
            float v = img[static_cast<std::size_t>(y) * w + x];
            if (std::isfinite(v) && v > 0) out.push_back(v);
        }
    }
    return out;
}
}  // namespace

ResolutionSpec read_resolution_spec(const std::string& path) {
    nlohmann::json j = read_json_file(path);
    ResolutionSpec spec;
    spec.source = path;
    if (!j.is_object() || !j.contains("regions") || !j["regions"].is_array() ||
        j["regions"].empty()) {
        throw FormatError("sensor", path, "", "needs a non-empty \"regions\" array");
    }
    if (j.contains("wall_distance_mm") && j["wall_distance_mm"].is_number()) {
        spec.wall_distance_mm = j["wall_distance_mm"].get<double>();
    }
    if (j.contains("wall")) spec.wall = parse_region(j["wall"], path, "wall", false);
    if (!spec.wall && !(spec.wall_distance_mm > 0)) {
        throw FormatError("sensor", path, "", "needs \"wall_distance_mm\" or a \"wall\" region");
    }
    std::size_t i = 0;
    for (const auto& e : j["regions"]) {
        spec.regions.push_back(parse_region(e, path, "region " + std::to_string(i++), true));
    }
    return spec;
}

ResolutionResult measure_resolution(const std::vector<float>& img, int w, int h,
                                    const ResolutionSpec& spec) {
    ResolutionResult out;
    out.wall_depth_mm = spec.wall_distance_mm;
    if (spec.wall) {
        double wall = median(values_in(img, w, h, *spec.wall));
        if (std::isfinite(wall)) {
            out.wall_depth_mm = wall;
            out.wall_from_region = true;
        }
    }
    if (!(out.wall_depth_mm > 0)) {
        throw ProcessingError("sensor", spec.source, "wall", "the wall region has no valid pixels");
    }
    double sum_abs = 0, sum = 0, sum_pct = 0;
    int n = 0;
    const double wall_true = spec.wall_distance_mm > 0 ? spec.wall_distance_mm : out.wall_depth_mm;
    for (const auto& r : spec.regions) {
        if (r.x0 >= w || r.y0 >= h) {
            throw InputError("sensor", spec.source, r.label,
                             "region lies outside the " + std::to_string(w) + "x" +
                                 std::to_string(h) + " image");
        }
        auto v = values_in(img, w, h, r);
        RegionResult rr;
        rr.label = r.label;
        rr.true_offset_mm = r.offset_mm;
        int area = (std::min(w, r.x1) - r.x0) * (std::min(h, r.y1) - r.y0);
        rr.valid_pct = 100.0 * v.size() / area;
        rr.measured_offset_mm = out.wall_depth_mm - median(v);
        rr.error_mm = rr.measured_offset_mm - r.offset_mm;
        rr.true_distance_mm = wall_true - r.offset_mm;
        rr.error_pct = rr.true_distance_mm > 0 ? 100.0 * rr.error_mm / rr.true_distance_mm : NAN;
        if (std::isfinite(rr.error_mm)) {
            sum_abs += std::abs(rr.error_mm);
            sum += rr.error_mm;
            sum_pct += std::abs(rr.error_pct);
            ++n;
        } else {
            ++out.missing;
        }
        out.regions.push_back(rr);
    }
    out.mean_abs_error_mm = n ? sum_abs / n : NAN;
    out.mean_error_mm = n ? sum / n : NAN;
    out.mean_abs_error_pct = n ? sum_pct / n : NAN;
    return out;
}

}  // namespace floorscan::sensor
