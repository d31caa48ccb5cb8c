// The tables of a sensor report (report.md and report.html share them).
#include <cmath>
#include <cstdio>

#include "floorscan/sensor/number_text.h"
#include "floorscan/sensor/report_parts.h"

namespace floorscan::sensor {

namespace {
std::string how_measured(const TestResult& t, const SensorReport& r) {
    const bool diss = r.method == Method::kDissertation;
    const std::string upto =
        ", distances up to " + number_text(r.thresholds.min_range_mm, 0) + " mm";
    if (t.key == "noise") {
        return std::string(
                   "largest share of pixels whose per-pixel range exceeds the noisy "
                   "threshold (") +
               (diss ? "% of all pixels, zero samples as depth 0"
                     : "% of pixels with >= 2 samples") +
               ")" + upto;
    }
    if (t.key == "accuracy") {
        return std::string(diss ? "largest |offset of the mean depth without noisy pixels|"
                                : "largest |Z accuracy|") +
               " (% of the tape distance)" + upto;
    }
    if (t.key == "fill") return "lowest ROI fill rate (% of ROI pixels)" + upto;
    if (t.key == "plane_rms") return "largest plane-fit RMS (% of the tape distance)" + upto;
    if (t.key == "usable_range") {
        return "far end of the longest run of distances passing the four wall tests";
    }
    if (t.key == "resolution") return "mean |measured - true offset| of the scene's objects";
    return "largest |modelled - tape| room dimension (% of the tape)";
}

std::string value_text(const TestResult& t) {
    return number_text(t.value, t.key == "usable_range" ? 0 : 2) + " " + t.unit;
}

std::string limit_text(const TestResult& t) {
    return std::string(t.upper ? "<= " : ">= ") +
           number_text(t.limit, t.key == "usable_range" ? 0 : 1) + " " + t.unit;
}

std::string verdict_text(const TestResult& t) {
    return !t.measured ? "NA" : t.pass ? "PASS" : "FAIL";
}

doc::Table summary_table(const SensorReport& r) {
    doc::Table t{"verdict", {"test", "value", "threshold", "result", "detail", "measured as"}, {}};
    for (const auto& x : r.summary.tests) {
        t.rows.push_back({x.name, x.measured ? value_text(x) : "NA", limit_text(x), verdict_text(x),
                          x.detail, how_measured(x, r)});
    }
    t.rows.push_back({"sensor verdict", "", "all measured tests pass",
                      r.summary.pass ? "PASS" : "FAIL",
                      "total miss " + number_text(100 * r.summary.total_miss, 0) + " %", ""});
    return t;
}

doc::Table distance_verdicts(const SensorReport& r) {
    doc::Table t{"verdict-distances", {"distance (mm)"}, {}};
    if (!r.summary.distances.empty()) {
        for (const auto& x : r.summary.distances[0].tests) {
            t.head.push_back(x.name + " (" + x.unit + ", " + limit_text(x) + ")");
        }
    }
    t.head.push_back("verdict");
    for (const auto& v : r.summary.distances) {
        std::vector<std::string> row{number_text(v.distance_mm, 0)};
        for (const auto& x : v.tests)
            row.push_back(number_text(x.value, 2) + " " + verdict_text(x));
        row.push_back(v.pass ? "PASS" : "FAIL");
        t.rows.push_back(row);
    }
    return t;
}

std::string noise_model_text(const SensorReport& r) {
    const Polynomial& m = r.noise_model;
    auto at = [&](double z) {
        double ci = m.ci95(z);
        return number_text(m(z), 2) + (std::isfinite(ci) ? " +- " + number_text(ci, 2) : "") +
               " mm";
    };
    return "Noise model (random error, flying pixels left out): sigma(z) = " +
           number_text(m.c[0], 4) + " + " + number_text(m.c[1], 4) + " z + " +
           number_text(m.c[2], 4) + " z^2 mm, z in m; " + at(1.0) + " at 1 m, " + at(3.0) +
           " at 3 m" +
           (m.dof > 0
                ? " (95 % confidence interval, " + std::to_string(m.dof) + " degrees of freedom)"
                : " (no confidence interval: as many coefficients as distances)") +
           ". Bias model: " + number_text(r.bias_model.c[0], 4) + " + " +
           number_text(r.bias_model.c[1], 4) + " z + " + number_text(r.bias_model.c[2], 4) +
           " z^2 mm.";
}
}  // namespace

void add_summary_section(doc::Document& d, const SensorReport& r) {
    const bool diss = r.method == Method::kDissertation;
    d.section(diss ? "Table 5.12: summary of all tests" : "Verdict: summary of all tests");
    d.text(r.sensor + ": " + (r.summary.pass ? "PASS" : "FAIL") + " - " + r.summary.explanation +
           ".");
    d.table(summary_table(r));
    d.text(noise_model_text(r));
    d.subsection("Verdict per distance");
    d.text(
        "Each distance passes when its noise, accuracy, fill rate and plane-fit RMS all meet "
        "their thresholds; the usable range is the longest run of passing distances" +
        std::string(r.summary.usable_max_mm > 0
                        ? ": " + number_text(r.summary.usable_min_mm, 0) + " to " +
                              number_text(r.summary.usable_max_mm, 0) + " mm."
                        : ": none of the measured distances."));
    d.table(distance_verdicts(r));
}

void add_resolution_tables(doc::Document& d, const ResolutionRun& run, bool split) {
    const auto& res = run.result;
    d.text("Scene " + run.scene + " at " + number_text(run.distance_mm, 0) + " mm, " +
           std::to_string(run.frames) + " frames; wall reference " +
           number_text(res.wall_depth_mm, 1) + " mm (" +
           (res.wall_from_region ? "median of the wall region" : "tape distance") +
           "). Measured offset = wall reference - median of the region's per-pixel means; error "
           "= measured - true, also as % of the object's true distance (wall - offset). NA: no "
           "valid pixel in the region.");
    doc::Table offsets{"", {"object", "true offset (mm)", "measured offset (mm)", "valid (%)"}, {}};
    doc::Table errors{"", {"object", "error (mm)"}, {}};
    doc::Table pct{"", {"object", "true distance (mm)", "error (% of distance)"}, {}};
    doc::Table all{"",
                   {"object", "true offset (mm)", "measured offset (mm)", "error (mm)",
                    "error (% of distance)", "valid (%)"},
                   {}};
    for (const auto& x : res.regions) {
        offsets.rows.push_back({x.label, number_text(x.true_offset_mm, 1),
                                number_text(x.measured_offset_mm, 2), number_text(x.valid_pct, 1)});
        errors.rows.push_back({x.label, number_text(x.error_mm, 2)});
        pct.rows.push_back(
            {x.label, number_text(x.true_distance_mm, 0), number_text(x.error_pct, 3)});
        all.rows.push_back({x.label, number_text(x.true_offset_mm, 1),
                            number_text(x.measured_offset_mm, 2), number_text(x.error_mm, 2),
                            number_text(x.error_pct, 3), number_text(x.valid_pct, 1)});
    }
    const std::string mean = "average |error| " + number_text(res.mean_abs_error_mm, 2) + " mm (" +
                             number_text(res.mean_abs_error_pct, 3) + " % of distance) over " +
                             std::to_string(res.regions.size() - res.missing) + " of " +
                             std::to_string(res.regions.size()) + " objects";
    errors.rows.push_back({"average |error|", number_text(res.mean_abs_error_mm, 2)});
    pct.rows.push_back({"average |error|", "", number_text(res.mean_abs_error_pct, 3)});
    if (!split) {
        d.table(all);
        d.text("The " + mean + ".");
        return;
    }
    d.subsection("Table 5.7: measured offsets of the objects from the wall");
    d.table(offsets);
    d.subsection("Table 5.8: offset errors (mm)");
    d.table(errors);
    d.subsection("Table 5.9: offset errors (% of the object's distance)");
    d.table(pct);
}

void add_room_tables(doc::Document& d, const RoomResult& room, bool split) {
    d.text("Room " + room.room + (room.room_name.empty() ? "" : " (" + room.room_name + ")") +
           " of " + (room.plan.empty() ? room.cloud : room.plan) +
           ": width and length are the shorter and longer sides of the plan's room.");
    doc::Table dims{"", {"dimension", "modelled (m)", "tape (m)"}, {}};
    doc::Table errs{"", {"dimension", "error (m)", "error (% of tape)"}, {}};
    doc::Table all{
        "", {"dimension", "modelled (m)", "tape (m)", "error (m)", "error (% of tape)"}, {}};
    for (const auto& x : room.check.dims) {
        if (!x.compared) continue;
        dims.rows.push_back({x.name, number_text(x.modelled_m, 3), number_text(x.tape_m, 3)});
        errs.rows.push_back({x.name, number_text(x.error_m, 3), number_text(x.error_pct, 2)});
        all.rows.push_back({x.name, number_text(x.modelled_m, 3), number_text(x.tape_m, 3),
                            number_text(x.error_m, 3), number_text(x.error_pct, 2)});
    }
    if (!split) {
        d.table(all);
        return;
    }
    d.subsection("Modelled and tape-measured dimensions");
    d.table(dims);
    d.subsection("Dimension errors");
    d.table(errs);
}

}  // namespace floorscan::sensor
