#include "floorscan/sensor/compare.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "floorscan/core/error.h"
#include "floorscan/sensor/json_file.h"
#include "floorscan/sensor/number_text.h"

namespace floorscan::sensor {

namespace {
double get(const nlohmann::json& j, const char* key) {
    if (!j.is_object()) return NAN;
    auto it = j.find(key);
    return it != j.end() && it->is_number() ? it->get<double>() : NAN;
}

Polynomial noise_model_from(const nlohmann::json& m) {
    Polynomial p;
    if (!m.contains("noise_model") || !m["noise_model"].is_object()) return p;
    const auto& nm = m["noise_model"];
    p.c = {get(nm, "a"), get(nm, "b"), get(nm, "c")};
    for (double& c : p.c) c = std::isfinite(c) ? c : 0.0;
    p.degree = nm.value("degree", -1);
    p.dof = nm.value("dof", 0);
    if (nm.contains("cov") && nm["cov"].is_array() && nm["cov"].size() == 3) {
        for (int i = 0; i < 3; ++i) {
            for (int k = 0; k < 3 && nm["cov"][i].is_array() && k < int(nm["cov"][i].size()); ++k) {
                p.cov[i][k] = nm["cov"][i][k].is_number() ? nm["cov"][i][k].get<double>() : 0.0;
            }
        }
    } else {
        p.dof = 0;
    }
    return p;
}

std::string test_cell(const TestResult& t) {
    if (!t.measured) return "NA";
    int dec = t.key == "usable_range" ? 0 : 1;
    return number_text(t.value, dec) + " " + (t.pass ? "PASS" : "FAIL");
}

std::string limit_text(const TestResult& t) {
    int dec = t.key == "usable_range" ? 0 : 1;
    return std::string(t.upper ? "<= " : ">= ") + number_text(t.limit, dec) + " " + t.unit;
}
}  // namespace

nlohmann::json thresholds_json(const Thresholds& t) {
    return {{"max_noisy_pct", t.max_noisy_pct},
            {"max_accuracy_pct", t.max_accuracy_pct},
            {"min_fill_pct", t.min_fill_pct},
            {"max_plane_rms_pct", t.max_plane_rms_pct},
            {"min_range_mm", t.min_range_mm},
            {"max_resolution_mm", t.max_resolution_mm},
            {"max_room_error_pct", t.max_room_error_pct}};
}

SensorFacts facts_from_metrics(const nlohmann::json& m, const std::string& source) {
    if (!m.is_object() || m.value("schema", "") != "floorscan.sensor/1" ||
        !m.contains("distances") || !m["distances"].is_array() || m["distances"].empty()) {
        throw FormatError("sensor", source, "",
                          "not a floorscan.sensor/1 metrics.json with distances");
    }
    SensorFacts f;
    f.sensor = m.value("sensor", "sensor");
    f.method =
        m.value("method", "default") == "dissertation" ? Method::kDissertation : Method::kDefault;
    const bool diss = f.method == Method::kDissertation;
    std::size_t i = 0;
    for (const auto& d : m["distances"]) {
        const std::string where = "distance " + std::to_string(i++);
        DistanceFacts x;
        x.distance_mm = get(d, "distance_mm");
        if (!(x.distance_mm > 0)) throw FormatError("sensor", source, where, "no distance_mm");
        const nlohmann::json& set = diss && d.contains("dissertation") ? d["dissertation"] : d;
        x.noisy_pct = get(set, "noisy_pixels_pct");
        x.accuracy_pct = diss ? get(set, "offset_clean_pct") : get(d, "z_accuracy_pct");
        x.fill_pct = get(d, "fill_rate_pct");
        x.plane_rms_pct = get(d, "plane_fit_rms_pct");
        f.distances.push_back(x);
    }
    std::sort(f.distances.begin(), f.distances.end(),
              [](const DistanceFacts& a, const DistanceFacts& b) {
                  return a.distance_mm < b.distance_mm;
              });
    f.noise_model = noise_model_from(m);
    if (m.contains("resolution") && m["resolution"].is_object()) {
        const auto& r = m["resolution"];
        f.resolution = ResolutionFacts{get(r, "distance_mm"), get(r, "mean_abs_error_mm"),
                                       get(r, "mean_abs_error_pct"), r.value("regions_count", 0),
                                       r.value("missing", 0)};
    }
    if (m.contains("room") && m["room"].is_object()) {
        const auto& r = m["room"];
        f.room =
            RoomFacts{r.value("room", ""), get(r, "max_abs_error_pct"), get(r, "max_abs_error_m")};
    }
    return f;
}

CompareRow summarize_metrics(const nlohmann::json& m, const std::string& source,
                             const Thresholds& t) {
    SensorFacts f = facts_from_metrics(m, source);
    CompareRow r;
    r.source = source;
    r.sensor = f.sensor;
    r.method = f.method;
    r.distances = static_cast<int>(f.distances.size());
    r.min_distance_mm = f.distances.front().distance_mm;
    r.max_distance_mm = f.distances.back().distance_mm;
    if (f.noise_model.degree >= 0) {
        r.sigma_at_1m_mm = f.noise_model(1.0);
        r.sigma_at_3m_mm = f.noise_model(3.0);
        r.sigma_ci_1m_mm = f.noise_model.ci95(1.0);
        r.sigma_ci_3m_mm = f.noise_model.ci95(3.0);
    } else {
        r.sigma_at_1m_mm = r.sigma_at_3m_mm = r.sigma_ci_1m_mm = r.sigma_ci_3m_mm = NAN;
    }
    r.summary = summarize_sensor(f, t);
    return r;
}

std::vector<CompareRow> compare_sensors(const std::vector<std::string>& files,
                                        const Thresholds& t) {
    t.validate();
    if (files.empty()) throw UsageError("sensor", "", "", "give at least one metrics.json");
    std::vector<CompareRow> rows;
    for (const auto& f : files) {
        nlohmann::json j = read_json_file(f);
        rows.push_back(summarize_metrics(j, f, t));
    }
    std::stable_sort(rows.begin(), rows.end(), [](const CompareRow& a, const CompareRow& b) {
        const Summary &x = a.summary, &y = b.summary;
        if (x.pass != y.pass) return x.pass;
        if (std::abs(x.total_miss - y.total_miss) > 1e-9) return x.total_miss < y.total_miss;
        if (x.failed != y.failed) return x.failed < y.failed;
        if (x.usable_max_mm != y.usable_max_mm) return x.usable_max_mm > y.usable_max_mm;
        auto sigma = [](double v) { return std::isfinite(v) ? v : INFINITY; };
        return sigma(a.sigma_at_3m_mm) < sigma(b.sigma_at_3m_mm);
    });
    for (std::size_t i = 0; i < rows.size(); ++i) rows[i].rank = static_cast<int>(i + 1);
    return rows;
}

std::string compare_markdown(const std::vector<CompareRow>& rows, const Thresholds& t) {
    std::ostringstream out;
    out << "## Ranking\n\n| rank | sensor | distances (mm) | sigma 1 m (mm) | sigma 3 m (mm) | "
           "total miss | verdict |\n|---|---|---|---|---|---|---|\n";
    auto sigma = [](double v, double ci) {
        return number_text(v, 2) + (std::isfinite(ci) ? " +- " + number_text(ci, 2) : "");
    };
    for (const auto& r : rows) {
        out << "| " << r.rank << " | " << r.sensor << " | " << number_text(r.min_distance_mm, 0)
            << "-" << number_text(r.max_distance_mm, 0) << " (" << r.distances << ") | "
            << sigma(r.sigma_at_1m_mm, r.sigma_ci_1m_mm) << " | "
            << sigma(r.sigma_at_3m_mm, r.sigma_ci_3m_mm) << " | "
            << number_text(100 * r.summary.total_miss, 0) << " % | "
            << (r.summary.pass ? "PASS" : "FAIL") << " |\n";
    }
    out << "\n## Summary of all tests (the dissertation's Table 5.12)\n\n| test | threshold |";
    for (const auto& r : rows) out << " " << r.sensor << " |";
    out << "\n|---|---|";
    for (std::size_t i = 0; i < rows.size(); ++i) out << "---|";
    out << "\n";
    for (std::size_t k = 0; !rows.empty() && k < rows[0].summary.tests.size(); ++k) {
        const TestResult& head = rows[0].summary.tests[k];
        out << "| " << head.name << " | " << limit_text(head) << " |";
        for (const auto& r : rows) out << " " << test_cell(r.summary.tests[k]) << " |";
        out << "\n";
    }
    out << "| verdict | all measured tests pass |";
    for (const auto& r : rows) out << " " << (r.summary.pass ? "PASS" : "FAIL") << " |";
    out << "\n\nWall tests (noise, accuracy, fill, plane RMS) take the worst distance up to "
        << number_text(t.min_range_mm, 0)
        << " mm. Ranking: sensors passing every measured test first, then by the total miss (the "
           "sum over failed tests of |value - threshold| / threshold), then fewer failed tests, "
           "the longer usable range and the smaller sigma at 3 m. NA: not measured.\n\n";
    for (const auto& r : rows) {
        out << r.rank << ". " << r.sensor << ": " << (r.summary.pass ? "PASS" : "FAIL")
            << " (total miss " << number_text(100 * r.summary.total_miss, 0) << " %) - "
            << r.summary.explanation << "\n";
    }
    return out.str();
}

nlohmann::json compare_json(const std::vector<CompareRow>& rows, const Thresholds& t) {
    nlohmann::json j;
    j["schema"] = "floorscan.sensor-compare/2";
    j["thresholds"] = thresholds_json(t);
    j["sensors"] = nlohmann::json::array();
    auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); };
    for (const auto& r : rows) {
        nlohmann::json tests = nlohmann::json::object();
        for (const auto& x : r.summary.tests) {
            tests[x.key] = {{"value", num(x.value)}, {"limit", x.limit}, {"measured", x.measured},
                            {"pass", x.pass},        {"miss", x.miss},   {"detail", x.detail}};
        }
        j["sensors"].push_back({{"rank", r.rank},
                                {"sensor", r.sensor},
                                {"source", r.source},
                                {"method", method_name(r.method)},
                                {"pass", r.summary.pass},
                                {"total_miss", r.summary.total_miss},
                                {"failed", r.summary.failed},
                                {"explanation", r.summary.explanation},
                                {"tests", tests},
                                {"usable_min_mm", r.summary.usable_min_mm},
                                {"usable_range_mm", r.summary.usable_max_mm},
                                {"sigma_at_1m_mm", num(r.sigma_at_1m_mm)},
                                {"sigma_at_3m_mm", num(r.sigma_at_3m_mm)},
                                {"sigma_ci95_1m_mm", num(r.sigma_ci_1m_mm)},
                                {"sigma_ci95_3m_mm", num(r.sigma_ci_3m_mm)}});
    }
    return j;
}

}  // namespace floorscan::sensor
