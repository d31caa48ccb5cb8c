#include "floorscan/sensor/verdict.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "floorscan/core/error.h"
#include "floorscan/sensor/number_text.h"

namespace floorscan::sensor {

namespace {
// Fills measured/pass/miss of a test whose value and limit are set.
void score(TestResult& t) {
    t.measured = std::isfinite(t.value);
    if (!t.measured) return;
    t.pass = t.upper ? t.value <= t.limit + 1e-9 : t.value >= t.limit - 1e-9;
    if (t.pass) return;
    const double gap = std::abs(t.value - t.limit);
    t.miss = t.limit > 0 ? gap / t.limit : gap;
}

TestResult make(const char* key, const char* name, double value, double limit, bool upper,
                const char* unit) {
    TestResult t{key, name, value, limit, upper, unit, false, false, 0.0, ""};
    score(t);
    return t;
}

std::vector<TestResult> wall_tests(const DistanceFacts& d, const Thresholds& t) {
    return {make("noise", "noise (noisy pixels)", d.noisy_pct, t.max_noisy_pct, true, "%"),
            make("accuracy", "accuracy", std::abs(d.accuracy_pct), t.max_accuracy_pct, true, "%"),
            make("fill", "fill rate", d.fill_pct, t.min_fill_pct, false, "%"),
            make("plane_rms", "plane-fit RMS", d.plane_rms_pct, t.max_plane_rms_pct, true, "%")};
}

// The worst value of wall test `k` over the verdicts in the working range.
TestResult worst_of(const std::vector<const DistanceVerdict*>& range, std::size_t k) {
    TestResult worst;
    bool any = false;
    for (const DistanceVerdict* v : range) {
        const TestResult& t = v->tests[k];
        if (!t.measured) continue;
        bool worse = t.upper ? t.value > worst.value : t.value < worst.value;
        if (!any || worse) {
            worst = t;
            worst.detail = "worst at " + number_text(v->distance_mm, 0) + " mm";
            any = true;
        }
    }
    if (!any && !range.empty()) {
        worst = range.front()->tests[k];
        worst.detail = "no distance measured it";
    }
    return worst;
}

void usable_range(Summary& s) {
    double best_lo = 0, best_hi = 0, lo = 0;
    bool in_run = false;
    for (const auto& d : s.distances) {
        if (!d.pass) {
            in_run = false;
            continue;
        }
        if (!in_run) lo = d.distance_mm;
        in_run = true;
        if (best_hi == 0 || d.distance_mm - lo > best_hi - best_lo) {
            best_lo = lo;
            best_hi = d.distance_mm;
        }
    }
    s.usable_min_mm = best_lo;
    s.usable_max_mm = best_hi;
}

TestResult resolution_test(const std::optional<ResolutionFacts>& r, const Thresholds& t) {
    TestResult out = make("resolution", "distance resolution", r ? r->mean_abs_error_mm : NAN,
                          t.max_resolution_mm, true, "mm");
    if (!r) {
        out.detail = "not measured (no resolution scene)";
        return out;
    }
    out.measured = true;
    out.detail = "mean |error| of " + std::to_string(r->regions - r->missing) + " objects, " +
                 number_text(r->mean_abs_error_pct, 2) + " % of distance, wall at " +
                 number_text(r->distance_mm, 0) + " mm";
    if (r->missing > 0) {
        out.pass = false;
        out.miss += r->regions > 0 ? static_cast<double>(r->missing) / r->regions : 1.0;
        out.detail += "; " + std::to_string(r->missing) + " of " + std::to_string(r->regions) +
                      " objects not seen (NA)";
    }
    return out;
}

std::string explain(const Summary& s) {
    std::string fails, na;
    for (const auto& t : s.tests) {
        if (!t.measured) {
            na += (na.empty() ? "" : ", ") + t.name;
            continue;
        }
        if (t.pass) continue;
        const int dec = t.key == "usable_range" ? 0 : 1;
        fails += (fails.empty() ? "" : "; ") + t.name + " " + number_text(t.value, dec) + " " +
                 t.unit + (t.detail.empty() || t.key == "resolution" ? "" : " (" + t.detail + ")") +
                 (t.upper ? ", limit " : ", needs ") + number_text(t.limit, dec) + " " + t.unit +
                 ": misses by " + number_text(100 * t.miss, 0) + " %";
    }
    std::string out = fails.empty() ? "meets every threshold" : fails;
    if (!na.empty()) out += " (not measured: " + na + ")";
    return out;
}
}  // namespace

void Thresholds::validate() const {
    auto bad = [](const std::string& what) { throw UsageError("sensor", "", "", what); };
    if (!(max_noisy_pct >= 0 && max_noisy_pct <= 100)) bad("the noisy-pixel limit must be 0-100 %");
    if (!(max_accuracy_pct > 0)) bad("the accuracy limit must be positive");
    if (!(min_fill_pct >= 0 && min_fill_pct <= 100)) bad("the fill-rate limit must be 0-100 %");
    if (!(max_plane_rms_pct > 0)) bad("the plane-fit RMS limit must be positive");
    if (!(min_range_mm >= 0)) bad("the usable range needed must not be negative");
    if (!(max_resolution_mm > 0)) bad("the resolution limit must be positive");
    if (!(max_room_error_pct > 0)) bad("the room-error limit must be positive");
}

DistanceVerdict judge_distance(const DistanceFacts& d, const Thresholds& t) {
    DistanceVerdict v;
    v.distance_mm = d.distance_mm;
    v.tests = wall_tests(d, t);
    v.pass = std::all_of(v.tests.begin(), v.tests.end(),
                         [](const TestResult& r) { return r.measured && r.pass; });
    return v;
}

Summary summarize_sensor(const SensorFacts& f, const Thresholds& t) {
    Summary s;
    for (const auto& d : f.distances) s.distances.push_back(judge_distance(d, t));
    usable_range(s);
    std::vector<const DistanceVerdict*> range;
    for (const auto& v : s.distances) {
        if (v.distance_mm <= t.min_range_mm + 1e-6) range.push_back(&v);
    }
    if (range.empty()) {
        for (const auto& v : s.distances) range.push_back(&v);
    }
    for (std::size_t k = 0; k < 4 && !range.empty(); ++k) s.tests.push_back(worst_of(range, k));
    TestResult usable =
        make("usable_range", "usable range", s.usable_max_mm, t.min_range_mm, false, "mm");
    usable.detail = s.usable_max_mm > 0 ? "from " + number_text(s.usable_min_mm, 0) + " to " +
                                              number_text(s.usable_max_mm, 0) + " mm"
                                        : "no distance passes the four wall tests";
    s.tests.push_back(usable);
    s.tests.push_back(resolution_test(f.resolution, t));
    TestResult room = make("room", "room modelling", f.room ? f.room->max_abs_error_pct : NAN,
                           t.max_room_error_pct, true, "%");
    room.detail = f.room ? "largest |dimension error| " +
                               number_text(f.room->max_abs_error_m * 100, 1) + " cm (room " +
                               f.room->room + ")"
                         : "not measured (no room result)";
    s.tests.push_back(room);
    for (const auto& r : s.tests) {
        s.failed += r.measured && !r.pass;
        s.not_measured += !r.measured;
        s.total_miss += r.miss;
    }
    s.pass = s.failed == 0 && !s.distances.empty() && s.tests[0].measured;
    s.explanation = explain(s);
    return s;
}

}  // namespace floorscan::sensor
