// The per-distance tables: ours (default method) or the dissertation's Tables 5.3-5.11.
#include <cmath>

#include "floorscan/sensor/number_text.h"
#include "floorscan/sensor/report_parts.h"

namespace floorscan::sensor {

namespace {
std::string unit_cell(double u) { return u > 0 ? number_text(u, 3) : "continuous"; }

doc::Table bins_table(const SensorReport& r, bool diss) {
    doc::Table t{"bins", {"distance (mm)"}, {}};
    for (const char* l : range_bin_labels()) t.head.push_back(std::string(l) + " mm");
    for (const auto& d : r.distances) {
        std::vector<std::string> row{number_text(d.distance_mm, 0)};
        const auto& bins = diss ? d.dissertation.range_bins_pct : d.range_bins_pct;
        for (double b : bins) row.push_back(number_text(b, 2));
        t.rows.push_back(row);
    }
    return t;
}

doc::Table set_table(const SensorReport& r) {
    doc::Table t{"metrics",
                 {"distance (mm)", "frames", "depth unit (mm)", "zero px (% of samples)",
                  "never valid (% of pixels)", "noisy px (%)", "mean depth (mm)", "clean mean (mm)",
                  "offset (%)", "clean offset (%)", "avg range (mm)", "clean range (mm)"},
                 {}};
    for (const auto& d : r.distances) {
        t.rows.push_back({number_text(d.distance_mm, 0), std::to_string(d.frames),
                          unit_cell(d.depth_unit_mm), number_text(d.zero_pixels_pct, 2),
                          number_text(d.never_valid_pct, 2), number_text(d.noisy_pixels_pct, 2),
                          number_text(d.mean_depth_mm, 1), number_text(d.mean_depth_clean_mm, 1),
                          number_text(d.offset_pct, 3), number_text(d.offset_clean_pct, 3),
                          number_text(d.avg_range_mm, 2), number_text(d.avg_range_clean_mm, 2)});
    }
    return t;
}

doc::Table noise_table(const SensorReport& r) {
    doc::Table t{
        "noise",
        {"distance (mm)", "random error (mm)", "with flying px (mm)", "median std (mm)",
         "flying px (% of ROI)", "temporal noise (%)", "systematic error (mm)", "step (mm)",
         "fill (%)", "plane RMS (mm)", "Z accuracy (%)", "subpixel RMS (px)", "tilt (deg)"},
        {}};
    for (const auto& d : r.distances) {
        t.rows.push_back({number_text(d.distance_mm, 0), number_text(d.random_error_mm, 3),
                          number_text(d.temporal_std_all_mm, 3),
                          number_text(d.temporal_std_median_mm, 3),
                          number_text(d.flying_pixels_pct, 2), number_text(d.temporal_noise_pct, 3),
                          number_text(d.systematic_error_mm, 2),
                          number_text(d.quantization_step_mm, 2), number_text(d.fill_rate_pct, 1),
                          number_text(d.plane_fit_rms_mm, 2), number_text(d.z_accuracy_pct, 3),
                          d.subpixel_rms_px >= 0 ? number_text(d.subpixel_rms_px, 4) : "NA",
                          number_text(d.tilt_deg, 2)});
    }
    return t;
}

doc::Table dqt_table(const SensorReport& r) {
    doc::Table t{
        "dqt",
        {"distance (mm)", "Z accuracy, ours (%)", "Z accuracy, DQT (%)", "plane RMS, ours (mm)",
         "plane RMS, DQT (mm)", "plane RMS, ours (% of GT)", "plane RMS, DQT (% of plane distance)",
         "subpixel RMS, ours (px)", "subpixel RMS, DQT (px)"},
        {}};
    for (const auto& d : r.distances) {
        auto px = [](double v) { return v >= 0 ? number_text(v, 4) : std::string("NA"); };
        t.rows.push_back({number_text(d.distance_mm, 0), number_text(d.z_accuracy_pct, 3),
                          number_text(d.dqt.z_accuracy_pct, 3), number_text(d.plane_fit_rms_mm, 3),
                          number_text(d.dqt.plane_fit_rms_mm, 3),
                          number_text(d.plane_fit_rms_pct, 4),
                          number_text(d.dqt.plane_fit_rms_pct, 4), px(d.subpixel_rms_px),
                          px(d.dqt.subpixel_rms_px)});
    }
    return t;
}

void wall_tests_dissertation(doc::Document& d, const SensorReport& r, const AnalysisOptions& o) {
    const std::string noisy = number_text(o.noisy_range_mm, 0);
    d.section("Tables 5.3-5.6: the wall tests per distance");
    d.text(
        "The dissertation's definitions: every frame's zero samples enter the per-pixel mean "
        "and range as depth 0, shares are % of all pixels, offsets are |mean - GT| / GT.");
    d.subsection("Zero pixels");
    doc::Table zero{
        "", {"distance (mm)", "frames", "zero px (% of samples)", "never valid (% of pixels)"}, {}};
    doc::Table noise{"",
                     {"distance (mm)", "noisy px (% of all pixels, range > " + noisy + " mm)",
                      "avg range (mm)", "avg range without noisy px (mm)"},
                     {}};
    doc::Table off{"",
                   {"distance (mm)", "mean depth (mm)", "offset (%)", "mean without noisy px (mm)",
                    "offset without noisy px (%)"},
                   {}};
    for (const auto& x : r.distances) {
        const DissertationSet& s = x.dissertation;
        zero.rows.push_back({number_text(x.distance_mm, 0), std::to_string(x.frames),
                             number_text(x.zero_pixels_pct, 2), number_text(x.never_valid_pct, 2)});
        noise.rows.push_back({number_text(x.distance_mm, 0), number_text(s.noisy_pixels_pct, 2),
                              number_text(s.avg_range_mm, 2),
                              number_text(s.avg_range_clean_mm, 2)});
        off.rows.push_back({number_text(x.distance_mm, 0), number_text(s.mean_depth_mm, 1),
                            number_text(s.offset_pct, 3), number_text(s.mean_depth_clean_mm, 1),
                            number_text(s.offset_clean_pct, 3)});
    }
    d.table(zero);
    d.subsection("Per-pixel range bins (% of all pixels)");
    d.table(bins_table(r, true));
    d.subsection("Noisy pixels and average range");
    d.table(noise);
    d.subsection("Mean depth and accuracy offset");
    d.table(off);
}
}  // namespace

void add_default_tables(doc::Document& d, const SensorReport& r, const AnalysisOptions& o) {
    d.section("Metrics per distance");
    d.text(
        "The dissertation's set over the whole image, zero samples left out: per-pixel means "
        "over valid samples, ranges (max - min) over pixels with >= 2 valid samples; noisy: "
        "range > " +
        number_text(o.noisy_range_mm, 0) +
        " mm, % of pixels with >= 2 samples; clean: "
        "without noisy pixels; offset = (mean depth - GT) / GT.");
    d.table(set_table(r));
    d.section("Per-pixel range bins (% of pixels with >= 2 valid samples)");
    d.table(bins_table(r, false));
    d.section("Noise and accuracy in the ROI");
    d.text("ROI " + std::to_string(r.distances.empty() ? 0 : r.distances[0].roi.x0) + "," +
           std::to_string(r.distances.empty() ? 0 : r.distances[0].roi.y0) + " to " +
           std::to_string(r.distances.empty() ? 0 : r.distances[0].roi.x1) + "," +
           std::to_string(r.distances.empty() ? 0 : r.distances[0].roi.y1) +
           " px (x1, y1 exclusive). Random error: RMS of the per-pixel temporal std over ROI "
           "pixels, flying pixels left out (their share beside it).");
    d.table(noise_table(r));
    d.section("Intel Depth Quality Tool definitions beside ours");
    d.text(
        "Ours fits the plane after trimming and measures Z accuracy along z and the subpixel "
        "error along the ray; the DQT fits every ROI point, trims 1/200 at each end, and "
        "measures perpendicular to the plane (Z accuracy = the plane's z on the optical axis "
        "- GT + the point's signed plane distance; subpixel: fB/|p| - fB/|p projected onto "
        "the plane|).");
    d.table(dqt_table(r));
    if (r.resolution) {
        d.section("Distance resolution");
        add_resolution_tables(d, *r.resolution, false);
    }
    if (r.room) {
        d.section("Room modelling");
        add_room_tables(d, *r.room, false);
    }
}

void add_dissertation_tables(doc::Document& d, const SensorReport& r, const AnalysisOptions& o) {
    wall_tests_dissertation(d, r, o);
    d.section("Tables 5.7-5.9: distance resolution");
    if (r.resolution) {
        add_resolution_tables(d, *r.resolution, true);
    } else {
        d.text("NA: no resolution scene (give --scene, or keep scene/ beside the frames).");
    }
    d.section("Tables 5.10-5.11: room modelling");
    if (r.room) {
        add_room_tables(d, *r.room, true);
    } else {
        d.text("NA: no room result (give --room FILE from sensor room -o, or --room-cloud).");
    }
    add_summary_section(d, r);
    d.section("Noise and accuracy in the ROI (Intel DQT, both definitions)");
    d.table(noise_table(r));
    d.table(dqt_table(r));
}

}  // namespace floorscan::sensor
