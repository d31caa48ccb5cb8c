#include "floorscan/sensor/report.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "floorscan/core/atomic_file.h"
#include "floorscan/core/version.h"
#include "floorscan/sensor/plot.h"

namespace floorscan::sensor {

namespace {
nlohmann::json num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

std::string fmt(double v, int decimals = 2) {
    if (!std::isfinite(v)) return "-";
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
    return buf;
}

nlohmann::json poly_json(const Polynomial& p, const char* units) {
    return {{"a", num(p.c[0])},   {"b", num(p.c[1])},     {"c", num(p.c[2])},
            {"degree", p.degree}, {"rms_mm", num(p.rms)}, {"units", units}};
}

// Block-averages an image to at most `max_width` columns for heat maps (NaN-aware).
plot::HeatMap heat(const std::vector<float>& img, int w, int h, const std::string& title,
                   const std::string& label, double lo = 0, double hi = 0) {
    plot::HeatMap m;
    m.title = title;
    m.bar_label = label;
    m.lo = lo;
    m.hi = hi;
    int f = std::max(1, (w + 319) / 320);
    m.width = w / f;
    m.height = h / f;
    m.values.assign(static_cast<std::size_t>(m.width) * m.height, NAN);
    m.note = std::to_string(w) + " x " + std::to_string(h) + " px" +
             (f > 1 ? ", shown as " + std::to_string(f) + " x " + std::to_string(f) + " block means"
                    : "");
    for (int y = 0; y < m.height; ++y) {
        for (int x = 0; x < m.width; ++x) {
            double s = 0;
            int n = 0;
            for (int dy = 0; dy < f; ++dy) {
                for (int dx = 0; dx < f; ++dx) {
                    float v = img[static_cast<std::size_t>(y * f + dy) * w + x * f + dx];
                    if (std::isfinite(v)) s += v, ++n;
                }
            }
            if (n) m.values[static_cast<std::size_t>(y) * m.width + x] = static_cast<float>(s / n);
        }
    }
    return m;
}
}  // namespace

nlohmann::json report_json(const SensorReport& r, const AnalysisOptions& o) {
    nlohmann::json j;
    j["schema"] = "floorscan.sensor/1";
    j["floorscan_version"] = kVersion;
    j["sensor"] = r.sensor;
    j["intrinsics"] = {
        {"fx", r.intrinsics.fx},
        {"fy", r.intrinsics.fy},
        {"cx", r.intrinsics.cx},
        {"cy", r.intrinsics.cy},
        {"baseline_mm", num(r.intrinsics.baseline_mm > 0 ? r.intrinsics.baseline_mm : NAN)},
        {"source", r.intrinsics_source}};
    j["options"] = {
        {"noisy_range_mm", o.noisy_range_mm},   {"roi_fraction", o.roi_fraction},
        {"trim_fraction", o.trim_fraction},     {"tilt_warn_deg", o.tilt_warn_deg},
        {"usable_fill_pct", o.usable_fill_pct}, {"usable_accuracy_pct", o.usable_accuracy_pct}};
    j["distances"] = nlohmann::json::array();
    const auto& labels = range_bin_labels();
    for (const auto& d : r.distances) {
        nlohmann::json bins;
        for (int b = 0; b < kRangeBins; ++b) bins[labels[b]] = num(d.range_bins_pct[b]);
        j["distances"].push_back({
            {"distance_mm", d.distance_mm},
            {"frames", d.frames},
            {"width", d.width},
            {"height", d.height},
            {"zero_pixels_pct", num(d.zero_pixels_pct)},
            {"never_valid_pct", num(d.never_valid_pct)},
            {"noisy_pixels_pct", num(d.noisy_pixels_pct)},
            {"mean_depth_mm", num(d.mean_depth_mm)},
            {"mean_depth_clean_mm", num(d.mean_depth_clean_mm)},
            {"offset_pct", num(d.offset_pct)},
            {"offset_clean_pct", num(d.offset_clean_pct)},
            {"avg_range_mm", num(d.avg_range_mm)},
            {"avg_range_clean_mm", num(d.avg_range_clean_mm)},
            {"range_bins_pct", bins},
            {"temporal_std_mm", num(d.temporal_std_mm)},
            {"temporal_std_median_mm", num(d.temporal_std_median_mm)},
            {"random_error_mm", num(d.random_error_mm)},
            {"systematic_error_mm", num(d.systematic_error_mm)},
            {"temporal_noise_pct", num(d.temporal_noise_pct)},
            {"fill_rate_pct", num(d.fill_rate_pct)},
            {"plane_fit_rms_mm", num(d.plane_fit_rms_mm)},
            {"plane_fit_rms_pct", num(d.plane_fit_rms_pct)},
            {"z_accuracy_pct", num(d.z_accuracy_pct)},
            {"z_accuracy_mm", num(d.z_accuracy_mm)},
            {"subpixel_rms_px", d.subpixel_rms_px >= 0 ? num(d.subpixel_rms_px) : nlohmann::json()},
            {"quantization_step_mm", num(d.quantization_step_mm)},
            {"tilt_deg", num(d.tilt_deg)},
        });
    }
    j["noise_model"] = poly_json(r.noise_model, "random_error_mm = a + b*z_m + c*z_m^2");
    j["bias_model"] = poly_json(r.bias_model, "systematic_error_mm = a + b*z_m + c*z_m^2");
    j["usable_range_mm"] = r.usable_range_mm;
    j["usable_min_mm"] = r.usable_min_mm;
    j["warnings"] = r.warnings;
    j["analysis_seconds"] = r.seconds;
    return j;
}

void write_report(const SensorReport& r, const AnalysisOptions& o, const std::string& out_dir) {
    namespace fs = std::filesystem;
    fs::create_directories(out_dir + "/plots");
    write_file_atomic(out_dir + "/metrics.json", report_json(r, o).dump(2) + "\n");
    const auto& labels = range_bin_labels();

    // CSV tables.
    std::ostringstream acc, noise, bins;
    acc << "distance_mm,mean_depth_mm,mean_depth_clean_mm,offset_pct,offset_clean_pct,"
           "systematic_error_mm,z_accuracy_mm,z_accuracy_pct,fill_rate_pct,zero_pixels_pct,tilt_"
           "deg\n";
    noise
        << "distance_mm,avg_range_mm,avg_range_clean_mm,noisy_pixels_pct,temporal_std_mm,"
           "random_error_mm,temporal_noise_pct,plane_fit_rms_mm,plane_fit_rms_pct,subpixel_rms_px,"
           "quantization_step_mm,fitted_sigma_mm\n";
    bins << "distance_mm";
    for (const char* l : labels) bins << "," << l;
    bins << "\n";
    for (const auto& d : r.distances) {
        double z = d.distance_mm / 1000;
        acc << d.distance_mm << "," << fmt(d.mean_depth_mm, 3) << ","
            << fmt(d.mean_depth_clean_mm, 3) << "," << fmt(d.offset_pct, 4) << ","
            << fmt(d.offset_clean_pct, 4) << "," << fmt(d.systematic_error_mm, 3) << ","
            << fmt(d.z_accuracy_mm, 3) << "," << fmt(d.z_accuracy_pct, 4) << ","
            << fmt(d.fill_rate_pct, 3) << "," << fmt(d.zero_pixels_pct, 3) << ","
            << fmt(d.tilt_deg, 3) << "\n";
        noise << d.distance_mm << "," << fmt(d.avg_range_mm, 3) << ","
              << fmt(d.avg_range_clean_mm, 3) << "," << fmt(d.noisy_pixels_pct, 3) << ","
              << fmt(d.temporal_std_mm, 3) << "," << fmt(d.random_error_mm, 3) << ","
              << fmt(d.temporal_noise_pct, 4) << "," << fmt(d.plane_fit_rms_mm, 3) << ","
              << fmt(d.plane_fit_rms_pct, 4) << ","
              << (d.subpixel_rms_px >= 0 ? fmt(d.subpixel_rms_px, 4) : "-") << ","
              << fmt(d.quantization_step_mm, 3) << "," << fmt(r.noise_model(z), 3) << "\n";
        bins << d.distance_mm;
        for (double b : d.range_bins_pct) bins << "," << fmt(b, 3);
        bins << "\n";
    }
    write_file_atomic(out_dir + "/accuracy.csv", acc.str());
    write_file_atomic(out_dir + "/noise.csv", noise.str());
    write_file_atomic(out_dir + "/bins.csv", bins.str());

    // Plots.
    std::vector<double> x, range, range_clean, off, off_clean, zacc, sigma, bias, fill;
    for (const auto& d : r.distances) {
        x.push_back(d.distance_mm);
        range.push_back(d.avg_range_mm);
        range_clean.push_back(d.avg_range_clean_mm);
        off.push_back(d.offset_pct);
        off_clean.push_back(d.offset_clean_pct);
        zacc.push_back(d.z_accuracy_pct);
        sigma.push_back(d.random_error_mm);
        bias.push_back(d.systematic_error_mm);
        fill.push_back(d.fill_rate_pct);
    }
    std::vector<std::pair<std::string, std::string>> figures;  // caption, inline SVG
    auto add = [&](const std::string& caption, const std::string& svg) {
        figures.emplace_back(caption, svg);
    };
    const std::string p = out_dir + "/plots/";
    plot::LineChart rc{r.sensor + ": per-pixel temporal range",
                       "true distance (mm)",
                       "average range max - min (mm)",
                       {},
                       true};
    rc.series.push_back({"all pixels", x, range});
    rc.series.push_back(
        {"without noisy pixels (> " + fmt(o.noisy_range_mm, 0) + " mm)", x, range_clean});
    add("Average per-pixel range against distance", plot::save(rc, p + "range_vs_distance"));
    plot::LineChart ac{r.sensor + ": accuracy offset",
                       "true distance (mm)",
                       "offset from true distance (%)",
                       {},
                       false};
    ac.series.push_back({"mean depth, all pixels", x, off});
    ac.series.push_back({"mean depth, without noisy pixels", x, off_clean});
    ac.series.push_back({"Z accuracy (median, plane)", x, zacc, true, true, true});
    add("Accuracy against distance with and without noisy pixels",
        plot::save(ac, p + "accuracy_vs_distance"));
    plot::BarChart bc{r.sensor + ": per-pixel range histogram",
                      "per-pixel range bin (mm)",
                      "pixels (%)",
                      {labels.begin(), labels.end()},
                      {}};
    for (const auto& d : r.distances) {
        plot::Series s;
        s.name = fmt(d.distance_mm, 0) + " mm";
        s.y.assign(d.range_bins_pct.begin(), d.range_bins_pct.end());
        bc.series.push_back(s);
    }
    add("Range bins per distance", plot::save(bc, p + "range_bins"));
    plot::LineChart nc{
        r.sensor + ": random and systematic error", "true distance (mm)", "error (mm)", {}, false};
    std::vector<double> fx, fsig, fb;
    if (!x.empty()) {
        for (int i = 0; i <= 50; ++i) {
            double d = x.front() + (x.back() - x.front()) * i / 50.0;
            fx.push_back(d);
            fsig.push_back(r.noise_model(d / 1000));
            fb.push_back(r.bias_model(d / 1000));
        }
    }
    nc.series.push_back({"random error (temporal std)", x, sigma, false, true, false, 0});
    nc.series.push_back({"fit " + fmt(r.noise_model.c[0], 3) + " + " + fmt(r.noise_model.c[1], 3) +
                             " z + " + fmt(r.noise_model.c[2], 3) + " z^2 (z in m)",
                         fx, fsig, true, false, false, 0});
    nc.series.push_back({"systematic error (mean - true)", x, bias, false, true, false, 1});
    nc.series.push_back({"fit of systematic error", fx, fb, true, false, true, 1});
    add("Fitted noise and bias curves", plot::save(nc, p + "noise_model"));
    plot::LineChart fc{
        r.sensor + ": fill rate in the ROI", "true distance (mm)", "fill rate (%)", {}, true};
    fc.series.push_back({"fill rate", x, fill});
    add("Fill rate against distance", plot::save(fc, p + "fill_rate"));
    std::size_t n = r.distances.size();
    for (std::size_t i = 0; i < n; ++i) {
        const auto& d = r.distances[i];
        if (d.mean_image.empty()) continue;
        std::string tag = fmt(d.distance_mm, 0);
        // Heat maps of every distance go to files; the page shows up to four of them.
        bool show = n <= 4 || i == 0 || i == n - 1 || i == n / 3 || i == 2 * n / 3;
        auto h1 = heat(d.mean_image, d.width, d.height, r.sensor + " at " + tag + " mm: mean depth",
                       "mean depth (mm)");
        auto h2 = heat(d.range_image, d.width, d.height, r.sensor + " at " + tag + " mm: range",
                       "range max - min (mm)");
        auto h3 = heat(d.valid_image, d.width, d.height, r.sensor + " at " + tag + " mm: validity",
                       "valid frames (%)", 0, 100);
        std::string s1 = plot::save(h1, p + "heatmap_mean_" + tag);
        std::string s2 = plot::save(h2, p + "heatmap_range_" + tag);
        std::string s3 = plot::save(h3, p + "heatmap_valid_" + tag);
        if (show) {
            add("Mean depth at " + tag + " mm", s1);
            add("Range at " + tag + " mm", s2);
            add("Validity at " + tag + " mm", s3);
        }
    }

    // report.md and report.html share the tables.
    std::ostringstream md, table;
    md << "# Depth sensor report: " << r.sensor << "\n\n";
    md << "Intrinsics: fx " << fmt(r.intrinsics.fx, 1) << ", fy " << fmt(r.intrinsics.fy, 1)
       << ", cx " << fmt(r.intrinsics.cx, 1) << ", cy " << fmt(r.intrinsics.cy, 1) << " px";
    if (r.intrinsics.baseline_mm > 0)
        md << ", baseline " << fmt(r.intrinsics.baseline_mm, 2) << " mm";
    md << " (" << r.intrinsics_source << ").\n\n";
    md << "Usable range (fill rate >= " << fmt(o.usable_fill_pct, 0)
       << " %, |Z accuracy| <= " << fmt(o.usable_accuracy_pct, 1) << " %): ";
    if (r.usable_range_mm > 0) {
        md << fmt(r.usable_min_mm, 0) << " to " << fmt(r.usable_range_mm, 0) << " mm.\n\n";
    } else {
        md << "none of the measured distances.\n\n";
    }
    md << "Noise model: random error = " << fmt(r.noise_model.c[0], 4) << " + "
       << fmt(r.noise_model.c[1], 4) << " z + " << fmt(r.noise_model.c[2], 4)
       << " z^2 mm (z in m, residual RMS " << fmt(r.noise_model.rms, 3)
       << " mm). Bias model: " << fmt(r.bias_model.c[0], 4) << " + " << fmt(r.bias_model.c[1], 4)
       << " z + " << fmt(r.bias_model.c[2], 4) << " z^2 mm.\n\n";
    for (const auto& w : r.warnings) md << "- Warning: " << w << "\n";
    if (!r.warnings.empty()) md << "\n";
    table << "| distance (mm) | frames | zero px (%) | noisy px (%) | mean depth (mm) | clean mean "
             "(mm) "
             "| offset (%) | clean offset (%) | avg range (mm) | clean range (mm) | temporal std "
             "(mm) "
             "| fill (%) | plane RMS (mm) | Z accuracy (%) | subpixel RMS (px) | step (mm) | tilt "
             "(deg) |\n"
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& d : r.distances) {
        table << "| " << fmt(d.distance_mm, 0) << " | " << d.frames << " | "
              << fmt(d.zero_pixels_pct) << " | " << fmt(d.noisy_pixels_pct) << " | "
              << fmt(d.mean_depth_mm, 1) << " | " << fmt(d.mean_depth_clean_mm, 1) << " | "
              << fmt(d.offset_pct, 3) << " | " << fmt(d.offset_clean_pct, 3) << " | "
              << fmt(d.avg_range_mm) << " | " << fmt(d.avg_range_clean_mm) << " | "
              << fmt(d.temporal_std_mm) << " | " << fmt(d.fill_rate_pct, 1) << " | "
              << fmt(d.plane_fit_rms_mm) << " | " << fmt(d.z_accuracy_pct, 3) << " | "
              << (d.subpixel_rms_px >= 0 ? fmt(d.subpixel_rms_px, 3) : "-") << " | "
              << fmt(d.quantization_step_mm) << " | " << fmt(d.tilt_deg) << " |\n";
    }
    std::ostringstream bins_table;
    bins_table << "| distance (mm) |";
    for (const char* l : labels) bins_table << " " << l << " |";
    bins_table << "\n|---|";
    for (int b = 0; b < kRangeBins; ++b) bins_table << "---|";
    bins_table << "\n";
    for (const auto& d : r.distances) {
        bins_table << "| " << fmt(d.distance_mm, 0) << " |";
        for (double b : d.range_bins_pct) bins_table << " " << fmt(b) << " |";
        bins_table << "\n";
    }
    md << "## Metrics per distance\n\n"
       << table.str() << "\n## Per-pixel range bins (% of pixels)\n\n"
       << bins_table.str() << "\n## Plots\n\n";
    for (const char* f :
         {"range_vs_distance", "accuracy_vs_distance", "range_bins", "noise_model", "fill_rate"}) {
        md << "![" << f << "](plots/" << f << ".png)\n\n";
    }
    md << "Heat maps: plots/heatmap_{mean,range,valid}_<distance>.png. Metric definitions: "
          "docs/sensor-metrics.md.\n";
    write_file_atomic(out_dir + "/report.md", md.str());

    // HTML: the markdown tables rendered as HTML tables, and every figure inline.
    auto md_table_to_html = [](const std::string& t) {
        std::istringstream in(t);
        std::string line, html = "<table>\n";
        int row = 0;
        while (std::getline(in, line)) {
            if (line.rfind("|---", 0) == 0) continue;
            html += "<tr>";
            std::stringstream cells(line.substr(1));
            std::string cell;
            while (std::getline(cells, cell, '|')) {
                auto b = cell.find_first_not_of(' '), e = cell.find_last_not_of(' ');
                std::string v = b == std::string::npos ? "" : cell.substr(b, e - b + 1);
                html += row == 0 ? "<th>" + v + "</th>" : "<td>" + v + "</td>";
            }
            html += "</tr>\n";
            ++row;
        }
        return html + "</table>\n";
    };
    std::ostringstream html;
    html << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>Depth sensor "
            "report: "
         << r.sensor
         << "</title>\n<style>body{font-family:DejaVu Sans,Arial,sans-serif;margin:2em;max-width:"
            "1400px}table{border-collapse:collapse;font-size:13px;margin:1em 0}td,th{border:1px "
            "solid #bbb;padding:3px 6px;text-align:right}th{background:#eee}figure{display:inline-"
            "block;margin:8px}figcaption{font-size:13px;color:#444}.warn{color:#a40}</style>"
            "</head>\n<body>\n<h1>Depth sensor report: "
         << r.sensor << "</h1>\n";
    std::istringstream intro(md.str());
    std::string line;
    std::getline(intro, line);
    for (int k = 0; k < 3 && std::getline(intro, line);) {
        if (line.empty()) continue;
        html << "<p>" << line << "</p>\n";
        ++k;
    }
    for (const auto& w : r.warnings) html << "<p class=\"warn\">Warning: " << w << "</p>\n";
    html << "<h2>Metrics per distance</h2>\n"
         << md_table_to_html(table.str()) << "<h2>Per-pixel range bins (% of pixels)</h2>\n"
         << md_table_to_html(bins_table.str()) << "<h2>Plots</h2>\n";
    for (const auto& [caption, svg] : figures) {
        html << "<figure>" << svg << "<figcaption>" << caption << "</figcaption></figure>\n";
    }
    html << "</body></html>\n";
    write_file_atomic(out_dir + "/report.html", html.str());
}

}  // namespace floorscan::sensor
