#include "floorscan/sensor/report.h"

#include <filesystem>
#include <sstream>

#include "floorscan/core/atomic_file.h"
#include "floorscan/sensor/number_text.h"
#include "floorscan/sensor/report_parts.h"

namespace floorscan::sensor {

void write_csv_tables(const SensorReport& r, const std::string& out_dir) {
    std::ostringstream acc, noise, bins;
    acc << "distance_mm,mean_depth_mm,mean_depth_clean_mm,offset_pct,offset_clean_pct,"
           "systematic_error_mm,z_accuracy_mm,z_accuracy_pct,dqt_z_accuracy_pct,fill_rate_pct,"
           "zero_pixels_pct,tilt_deg,depth_unit_mm\n";
    noise << "distance_mm,avg_range_mm,avg_range_clean_mm,noisy_pixels_pct,temporal_std_mm,"
             "temporal_std_all_mm,flying_pixels_pct,random_error_mm,temporal_noise_pct,"
             "plane_fit_rms_mm,plane_fit_rms_pct,dqt_plane_fit_rms_mm,subpixel_rms_px,"
             "dqt_subpixel_rms_px,quantization_step_mm,fitted_sigma_mm,fitted_sigma_ci95_mm\n";
    bins << "distance_mm";
    for (const char* l : range_bin_labels()) bins << "," << l;
    bins << "\n";
    const bool diss = r.method == Method::kDissertation;
    auto px = [](double v) { return v >= 0 ? number_text(v, 4) : std::string("NA"); };
    for (const auto& d : r.distances) {
        const double z = d.distance_mm / 1000;
        acc << d.distance_mm << "," << number_text(d.mean_depth_mm, 3) << ","
            << number_text(d.mean_depth_clean_mm, 3) << "," << number_text(d.offset_pct, 4) << ","
            << number_text(d.offset_clean_pct, 4) << "," << number_text(d.systematic_error_mm, 3)
            << "," << number_text(d.z_accuracy_mm, 3) << "," << number_text(d.z_accuracy_pct, 4)
            << "," << number_text(d.dqt.z_accuracy_pct, 4) << "," << number_text(d.fill_rate_pct, 3)
            << "," << number_text(d.zero_pixels_pct, 3) << "," << number_text(d.tilt_deg, 3) << ","
            << number_text(d.depth_unit_mm, 3) << "\n";
        noise << d.distance_mm << "," << number_text(d.avg_range_mm, 3) << ","
              << number_text(d.avg_range_clean_mm, 3) << "," << number_text(d.noisy_pixels_pct, 3)
              << "," << number_text(d.temporal_std_mm, 3) << ","
              << number_text(d.temporal_std_all_mm, 3) << "," << number_text(d.flying_pixels_pct, 3)
              << "," << number_text(d.random_error_mm, 3) << ","
              << number_text(d.temporal_noise_pct, 4) << "," << number_text(d.plane_fit_rms_mm, 3)
              << "," << number_text(d.plane_fit_rms_pct, 4) << ","
              << number_text(d.dqt.plane_fit_rms_mm, 3) << "," << px(d.subpixel_rms_px) << ","
              << px(d.dqt.subpixel_rms_px) << "," << number_text(d.quantization_step_mm, 3) << ","
              << number_text(r.noise_model(z), 3) << "," << number_text(r.noise_model.ci95(z), 3)
              << "\n";
        bins << d.distance_mm;
        for (double b : diss ? d.dissertation.range_bins_pct : d.range_bins_pct) {
            bins << "," << number_text(b, 3);
        }
        bins << "\n";
    }
    write_file_atomic(out_dir + "/accuracy.csv", acc.str());
    write_file_atomic(out_dir + "/noise.csv", noise.str());
    write_file_atomic(out_dir + "/bins.csv", bins.str());
}

void write_report(const SensorReport& r, const AnalysisOptions& o, const std::string& out_dir) {
    std::filesystem::create_directories(out_dir + "/plots");
    write_file_atomic(out_dir + "/metrics.json", report_json(r, o).dump(2) + "\n");
    write_csv_tables(r, out_dir);
    const std::vector<Figure> figures = write_plots(r, o, out_dir + "/plots");
    const bool diss = r.method == Method::kDissertation;
    doc::Document d;
    d.title("Depth sensor report: " + r.sensor);
    d.text(std::to_string(r.distances.size()) + " distances" +
           (r.distances.empty() ? ""
                                : ", " + number_text(r.distances.front().distance_mm, 0) + " to " +
                                      number_text(r.distances.back().distance_mm, 0) + " mm") +
           "; method " + method_name(r.method) +
           (diss ? " (the dissertation's definitions, its Tables 5.3-5.12)" : "") + ".");
    d.list(r.warnings, true);
    if (diss) {
        add_dissertation_tables(d, r, o);
    } else {
        add_summary_section(d, r);
        add_default_tables(d, r, o);
    }
    add_definitions(d, r, o);
    d.section("Plots");
    for (const auto& f : figures) d.figure(f.caption, f.svg, "plots/" + f.name + ".png");
    d.text("Heat maps of every distance: plots/heatmap_{mean,range,valid}_<distance>.png.");
    write_file_atomic(out_dir + "/report.md", d.markdown());
    write_file_atomic(out_dir + "/report.html", d.html("Depth sensor report: " + r.sensor));
}

}  // namespace floorscan::sensor
