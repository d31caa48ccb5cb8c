#include "floorscan/sensor/compare.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "floorscan/core/error.h"

namespace floorscan::sensor {

namespace {
double get(const nlohmann::json& j, const char* key) {
    auto it = j.find(key);
    return it != j.end() && it->is_number() ? it->get<double>() : NAN;
}

std::string fmt(double v, int decimals = 1) {
    if (!std::isfinite(v)) return "-";
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
    return buf;
}

double mean_of(const std::vector<double>& v) {
    double s = 0;
    int n = 0;
    for (double x : v) {
        if (std::isfinite(x)) s += x, ++n;
    }
    return n ? s / n : NAN;
}
}  // namespace

void CompareThresholds::validate() const {
    if (!(max_accuracy_pct > 0) || !(max_noisy_pct >= 0) || !(min_usable_range_mm >= 0)) {
        throw UsageError("sensor", "", "", "compare thresholds must be positive");
    }
}

CompareRow summarize_metrics(const nlohmann::json& m, const std::string& source,
                             const CompareThresholds& t) {
    if (!m.is_object() || m.value("schema", "") != "floorscan.sensor/1" ||
        !m.contains("distances") || !m["distances"].is_array() || m["distances"].empty()) {
        throw FormatError("sensor", source, "",
                          "not a floorscan.sensor/1 metrics.json with distances");
    }
    CompareRow r;
    r.source = source;
    r.sensor = m.value("sensor", "sensor");
    std::vector<double> zero, noisy, range, range_clean, abs_clean, fill, rms;
    r.worst_offset_pct = 0;
    for (const auto& d : m["distances"]) {
        double dist = get(d, "distance_mm");
        if (r.distances == 0 || dist < r.min_distance_mm) r.min_distance_mm = dist;
        r.max_distance_mm = std::max(r.max_distance_mm, dist);
        ++r.distances;
        zero.push_back(get(d, "zero_pixels_pct"));
        noisy.push_back(get(d, "noisy_pixels_pct"));
        range.push_back(get(d, "avg_range_mm"));
        range_clean.push_back(get(d, "avg_range_clean_mm"));
        double off = get(d, "offset_clean_pct");
        if (!std::isfinite(off)) off = get(d, "offset_pct");
        abs_clean.push_back(std::abs(off));
        if (std::isfinite(off) && std::abs(off) >= std::abs(r.worst_offset_pct)) {
            r.worst_offset_pct = off;
            r.worst_offset_distance_mm = dist;
        }
        fill.push_back(get(d, "fill_rate_pct"));
        rms.push_back(get(d, "plane_fit_rms_mm") / dist * 100.0);
    }
    r.mean_zero_pct = mean_of(zero);
    r.mean_noisy_pct = mean_of(noisy);
    r.mean_range_mm = mean_of(range);
    r.mean_range_clean_mm = mean_of(range_clean);
    r.mean_abs_offset_clean_pct = mean_of(abs_clean);
    r.mean_fill_pct = mean_of(fill);
    r.mean_plane_rms_pct = mean_of(rms);
    if (m.contains("noise_model") && m["noise_model"].is_object()) {
        const auto& nm = m["noise_model"];
        double a = get(nm, "a"), b = get(nm, "b"), c = get(nm, "c");
        auto sigma = [&](double z) { return a + b * z + c * z * z; };
        r.sigma_at_1m_mm = sigma(1.0);
        r.sigma_at_3m_mm = sigma(3.0);
    }
    r.usable_range_mm = get(m, "usable_range_mm");
    bool acc_ok = std::abs(r.worst_offset_pct) <= t.max_accuracy_pct;
    bool noisy_ok = std::isfinite(r.mean_noisy_pct) && r.mean_noisy_pct <= t.max_noisy_pct;
    bool range_ok = std::isfinite(r.usable_range_mm) && r.usable_range_mm >= t.min_usable_range_mm;
    auto say = [&](bool ok, const std::string& good, const std::string& bad) {
        r.reasons.push_back(ok ? good : bad);
    };
    say(acc_ok,
        "accuracy within " + fmt(t.max_accuracy_pct) + " % (worst " + fmt(r.worst_offset_pct, 2) +
            " %)",
        "accuracy: offset " + fmt(r.worst_offset_pct, 2) + " % at " +
            fmt(r.worst_offset_distance_mm, 0) + " mm exceeds " + fmt(t.max_accuracy_pct) + " %");
    say(noisy_ok, "noisy pixels " + fmt(r.mean_noisy_pct) + " % <= " + fmt(t.max_noisy_pct) + " %",
        "noise: " + fmt(r.mean_noisy_pct) +
            " % of pixels vary by more than the noisy threshold (limit " + fmt(t.max_noisy_pct) +
            " %)");
    say(range_ok, "usable to " + fmt(r.usable_range_mm / 1000, 2) + " m",
        "range: usable only to " + fmt(r.usable_range_mm / 1000, 2) + " m, needs " +
            fmt(t.min_usable_range_mm / 1000, 2) + " m");
    r.pass = acc_ok && noisy_ok && range_ok;
    return r;
}

std::vector<CompareRow> compare_sensors(const std::vector<std::string>& files,
                                        const CompareThresholds& t) {
    t.validate();
    if (files.empty()) throw UsageError("sensor", "", "", "give at least one metrics.json");
    std::vector<CompareRow> rows;
    for (const auto& f : files) {
        std::ifstream in(f);
        if (!in) throw InputError("sensor", f, "", "cannot open file");
        nlohmann::json j;
        try {
            in >> j;
        } catch (const nlohmann::json::exception& e) {
            throw FormatError("sensor", f, "", std::string("bad JSON: ") + e.what());
        }
        rows.push_back(summarize_metrics(j, f, t));
    }
    auto failures = [](const CompareRow& r) {
        int n = 0;
        for (const auto& s : r.reasons) {
            n += s.rfind("accuracy:", 0) == 0 || s.rfind("noise:", 0) == 0 ||
                 s.rfind("range:", 0) == 0;
        }
        return n;
    };
    std::stable_sort(rows.begin(), rows.end(), [&](const CompareRow& a, const CompareRow& b) {
        if (a.pass != b.pass) return a.pass;
        if (failures(a) != failures(b)) return failures(a) < failures(b);
        double ua = std::isfinite(a.usable_range_mm) ? a.usable_range_mm : 0;
        double ub = std::isfinite(b.usable_range_mm) ? b.usable_range_mm : 0;
        if (ua != ub) return ua > ub;
        return a.mean_abs_offset_clean_pct < b.mean_abs_offset_clean_pct;
    });
    for (std::size_t i = 0; i < rows.size(); ++i) rows[i].rank = static_cast<int>(i + 1);
    return rows;
}

std::string compare_markdown(const std::vector<CompareRow>& rows, const CompareThresholds& t) {
    std::ostringstream out;
    out << "| rank | sensor | distances (mm) | zero px (%) | noisy px (%) | avg range (mm) | clean "
           "range (mm) "
           "| mean abs offset (%) | worst offset (%) | fill (%) | plane RMS (%) | sigma 1 m (mm) "
           "| sigma 3 m (mm) | usable to (m) | verdict |\n"
           "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& r : rows) {
        out << "| " << r.rank << " | " << r.sensor << " | " << fmt(r.min_distance_mm, 0) << "-"
            << fmt(r.max_distance_mm, 0) << " (" << r.distances << ") | " << fmt(r.mean_zero_pct)
            << " | " << fmt(r.mean_noisy_pct) << " | " << fmt(r.mean_range_mm) << " | "
            << fmt(r.mean_range_clean_mm) << " | " << fmt(r.mean_abs_offset_clean_pct, 2) << " | "
            << fmt(r.worst_offset_pct, 2) << " | " << fmt(r.mean_fill_pct) << " | "
            << fmt(r.mean_plane_rms_pct, 2) << " | " << fmt(r.sigma_at_1m_mm, 2) << " | "
            << fmt(r.sigma_at_3m_mm, 2) << " | " << fmt(r.usable_range_mm / 1000, 2) << " | "
            << (r.pass ? "PASS" : "FAIL") << " |\n";
    }
    out << "\nThresholds: accuracy within " << fmt(t.max_accuracy_pct)
        << " %, noisy pixels <= " << fmt(t.max_noisy_pct)
        << " %, usable range >= " << fmt(t.min_usable_range_mm / 1000, 2) << " m.\n\n";
    for (const auto& r : rows) {
        out << "- " << r.sensor << ": " << (r.pass ? "PASS" : "FAIL") << " - ";
        for (std::size_t i = 0; i < r.reasons.size(); ++i) out << (i ? "; " : "") << r.reasons[i];
        out << "\n";
    }
    return out.str();
}

nlohmann::json compare_json(const std::vector<CompareRow>& rows, const CompareThresholds& t) {
    nlohmann::json j;
    j["schema"] = "floorscan.sensor-compare/1";
    j["thresholds"] = {{"max_accuracy_pct", t.max_accuracy_pct},
                       {"max_noisy_pct", t.max_noisy_pct},
                       {"min_usable_range_mm", t.min_usable_range_mm}};
    j["sensors"] = nlohmann::json::array();
    auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); };
    for (const auto& r : rows) {
        j["sensors"].push_back({{"rank", r.rank},
                                {"sensor", r.sensor},
                                {"source", r.source},
                                {"pass", r.pass},
                                {"reasons", r.reasons},
                                {"mean_noisy_pct", num(r.mean_noisy_pct)},
                                {"worst_offset_pct", num(r.worst_offset_pct)},
                                {"mean_abs_offset_clean_pct", num(r.mean_abs_offset_clean_pct)},
                                {"usable_range_mm", num(r.usable_range_mm)},
                                {"sigma_at_1m_mm", num(r.sigma_at_1m_mm)},
                                {"sigma_at_3m_mm", num(r.sigma_at_3m_mm)}});
    }
    return j;
}

}  // namespace floorscan::sensor
