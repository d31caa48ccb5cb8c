// The plots of a sensor report: SVG (inlined in report.html) and PNG (linked from report.md).
#include <cmath>
#include <cstdio>

#include "floorscan/sensor/number_text.h"
#include "floorscan/sensor/plot.h"
#include "floorscan/sensor/report_parts.h"

namespace floorscan::sensor {

namespace {
// Block-averages an image to at most 320 columns for heat maps (NaN-aware).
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

struct Columns {
    std::vector<double> x, range, range_clean, off, off_clean, zacc, sigma, bias, fill;
};

Columns columns(const SensorReport& r) {
    Columns c;
    const bool diss = r.method == Method::kDissertation;
    for (const auto& d : r.distances) {
        const DissertationSet& s = d.dissertation;
        c.x.push_back(d.distance_mm);
        c.range.push_back(diss ? s.avg_range_mm : d.avg_range_mm);
        c.range_clean.push_back(diss ? s.avg_range_clean_mm : d.avg_range_clean_mm);
        c.off.push_back(diss ? s.offset_pct : d.offset_pct);
        c.off_clean.push_back(diss ? s.offset_clean_pct : d.offset_clean_pct);
        c.zacc.push_back(d.z_accuracy_pct);
        c.sigma.push_back(d.random_error_mm);
        c.bias.push_back(d.systematic_error_mm);
        c.fill.push_back(d.fill_rate_pct);
    }
    return c;
}

void line_plots(const SensorReport& r, const AnalysisOptions& o, const std::string& dir,
                std::vector<Figure>& out) {
    const Columns c = columns(r);
    auto rc = plot::make_line_chart(r.sensor + ": per-pixel temporal range", "true distance (mm)",
                                    "average range max - min (mm)", true);
    rc.series.push_back(plot::make_series("all pixels", c.x, c.range));
    rc.series.push_back(
        plot::make_series("without noisy pixels (> " + number_text(o.noisy_range_mm, 0) + " mm)",
                          c.x, c.range_clean));
    out.push_back({"Average per-pixel range against distance",
                   plot::save(rc, dir + "range_vs_distance"), "range_vs_distance"});
    auto ac = plot::make_line_chart(r.sensor + ": accuracy offset", "true distance (mm)",
                                    "offset from true distance (% of distance)", false);
    ac.series.push_back(plot::make_series("mean depth, all pixels", c.x, c.off));
    ac.series.push_back(plot::make_series("mean depth, without noisy pixels", c.x, c.off_clean));
    ac.series.push_back(
        plot::make_series("Z accuracy (median, plane)", c.x, c.zacc, true, true, true));
    out.push_back({"Accuracy against distance with and without noisy pixels",
                   plot::save(ac, dir + "accuracy_vs_distance"), "accuracy_vs_distance"});
    auto fc = plot::make_line_chart(r.sensor + ": fill rate in the ROI", "true distance (mm)",
                                    "fill rate (% of ROI pixels)", true, 100.0);
    fc.series.push_back(plot::make_series("fill rate", c.x, c.fill));
    out.push_back({"Fill rate against distance", plot::save(fc, dir + "fill_rate"), "fill_rate"});
}

void model_plot(const SensorReport& r, const std::string& dir, std::vector<Figure>& out) {
    const Columns c = columns(r);
    auto nc = plot::make_line_chart(r.sensor + ": random and systematic error",
                                    "true distance (mm)", "error (mm)", false);
    std::vector<double> fx, fsig, lo, hi, fb;
    if (!c.x.empty()) {
        for (int i = 0; i <= 50; ++i) {
            double d = c.x.front() + (c.x.back() - c.x.front()) * i / 50.0;
            double ci = r.noise_model.ci95(d / 1000);
            fx.push_back(d);
            fsig.push_back(r.noise_model(d / 1000));
            lo.push_back(fsig.back() - ci);
            hi.push_back(fsig.back() + ci);
            fb.push_back(r.bias_model(d / 1000));
        }
    }
    const Polynomial& m = r.noise_model;
    nc.series.push_back(plot::make_series("random error (temporal std, flying pixels left out)",
                                          c.x, c.sigma, false, true, false, 0));
    nc.series.push_back(plot::make_series("fit " + number_text(m.c[0], 3) + " + " +
                                              number_text(m.c[1], 3) + " z + " +
                                              number_text(m.c[2], 3) + " z^2 (z in m)",
                                          fx, fsig, true, false, false, 0));
    if (m.dof > 0) {
        nc.series.push_back(
            plot::make_series("95 % confidence interval of the fit", fx, lo, true, false, true, 5));
        nc.series.push_back(plot::make_series("", fx, hi, true, false, true, 5));
    }
    nc.series.push_back(
        plot::make_series("systematic error (mean - true)", c.x, c.bias, false, true, false, 1));
    nc.series.push_back(plot::make_series("fit of systematic error", fx, fb, true, false, true, 1));
    out.push_back(
        {"Fitted noise and bias curves", plot::save(nc, dir + "noise_model"), "noise_model"});
}

void bins_plot(const SensorReport& r, const std::string& dir, std::vector<Figure>& out) {
    const auto& labels = range_bin_labels();
    const bool diss = r.method == Method::kDissertation;
    plot::BarChart bc;
    bc.title = r.sensor + ": per-pixel range histogram";
    bc.x_label = "per-pixel range bin (mm)";
    bc.y_label = diss ? "pixels (% of all pixels)" : "pixels (% of pixels with >= 2 samples)";
    bc.categories.assign(labels.begin(), labels.end());
    bc.y_cap = 100.0;
    const auto colors = plot::sequential_colors(r.distances.size());
    for (std::size_t i = 0; i < r.distances.size(); ++i) {
        const auto& d = r.distances[i];
        plot::Series s;
        s.name = number_text(d.distance_mm, 0) + " mm";
        const auto& bins = diss ? d.dissertation.range_bins_pct : d.range_bins_pct;
        s.y.assign(bins.begin(), bins.end());
        s.rgb = colors[i];
        bc.series.push_back(s);
    }
    out.push_back({"Range bins per distance", plot::save(bc, dir + "range_bins"), "range_bins"});
}

void heat_maps(const SensorReport& r, const std::string& dir, std::vector<Figure>& out) {
    const std::size_t n = r.distances.size();
    for (std::size_t i = 0; i < n; ++i) {
        const auto& d = r.distances[i];
        if (d.mean_image.empty()) continue;
        const std::string tag = number_text(d.distance_mm, 0);
        const std::string at = r.sensor + " at " + tag + " mm: ";
        // Heat maps of every distance go to files; the page shows up to four of them.
        const bool show = n <= 4 || i == 0 || i == n - 1 || i == n / 3 || i == 2 * n / 3;
        auto h1 = heat(d.mean_image, d.width, d.height, at + "mean depth", "mean depth (mm)");
        auto h2 = heat(d.range_image, d.width, d.height, at + "range", "range max - min (mm)");
        auto h3 = heat(d.valid_image, d.width, d.height, at + "validity",
                       "valid frames (% of frames)", 0, 100);
        Figure f1{"Mean depth at " + tag + " mm", plot::save(h1, dir + "heatmap_mean_" + tag),
                  "heatmap_mean_" + tag};
        Figure f2{"Range at " + tag + " mm", plot::save(h2, dir + "heatmap_range_" + tag),
                  "heatmap_range_" + tag};
        Figure f3{"Validity at " + tag + " mm", plot::save(h3, dir + "heatmap_valid_" + tag),
                  "heatmap_valid_" + tag};
        if (show) out.insert(out.end(), {f1, f2, f3});
    }
}
}  // namespace

std::vector<Figure> write_plots(const SensorReport& r, const AnalysisOptions& o,
                                const std::string& plots_dir) {
    std::vector<Figure> out;
    const std::string dir = plots_dir + "/";
    line_plots(r, o, dir, out);
    bins_plot(r, dir, out);
    model_plot(r, dir, out);
    heat_maps(r, dir, out);
    return out;
}

}  // namespace floorscan::sensor
