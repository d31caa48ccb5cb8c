#include "floorscan/render/render.h"

#include <cairo-pdf.h>
#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "floorscan/core/atomic_file.h"
#include "floorscan/core/error.h"
#include "floorscan/core/log.h"
#include "floorscan/core/version.h"
#include "floorscan/model/drawing_frame.h"
#include "floorscan/render/draw.h"
#include "floorscan/render/layout.h"
#include "floorscan/render/svg.h"
#include "floorscan/render/underlay.h"
#include "floorscan/render/viewer.h"

#if defined(__SANITIZE_ADDRESS__)
#define FLOORSCAN_RENDER_LSAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define FLOORSCAN_RENDER_LSAN 1
#endif
#endif

#ifdef FLOORSCAN_RENDER_LSAN
// fontconfig, which cairo's font API initialises, keeps its configuration for the life of the
// process and never frees it; LeakSanitizer would fail every sanitized run that draws text. The
// runtime asks every binary for these suppressions; defining them here covers the app and the
// tests alike, and only fontconfig's own allocations are excused.
// NOLINTNEXTLINE(bugprone-reserved-identifier,readability-identifier-naming): the runtime's name
extern "C" const char* __lsan_default_suppressions() { return "leak:libfontconfig.so\n"; }
#endif

namespace floorscan::render {

namespace {

void require(bool ok, const std::string& field, const std::string& what) {
    if (!ok) throw UsageError("render", "", "", "option " + field + " " + what);
}

void check_cairo(cairo_status_t status, const std::string& path) {
    if (status != CAIRO_STATUS_SUCCESS) {
        throw OutputError("render", path, "", cairo_status_to_string(status));
    }
}

const DensityRaster* density_of(const LevelLayout& l, const ScanUnderlay* underlay) {
    if (!underlay || l.level >= underlay->levels.size()) return nullptr;
    return underlay->levels[l.level].empty() ? nullptr : &underlay->levels[l.level];
}

// The PNG resolution: png_pixels_per_metre or 1 px per point, whichever is finer, lowered (with
// a warning) to keep within the size limits.
double png_scale(const std::vector<const LevelLayout*>& layouts, const Sheet& sheet,
                 const RenderOptions& options, const std::string& path) {
    double scale = 1;
    for (const auto* l : layouts) {
        if (l->points_per_metre > 0) {
            scale = std::max(scale, options.png_pixels_per_metre / l->points_per_metre);
        }
    }
    double capped = std::min(
        {scale, options.png_max_side_px / sheet.width, options.png_max_side_px / sheet.height,
         std::sqrt(options.png_max_megapixels * 1e6 / (sheet.width * sheet.height))});
    if (capped < scale) {
        log::warn(log::str("render: ", std::filesystem::path(path).filename().string(), " at ",
                           std::lround(options.png_pixels_per_metre * capped / scale),
                           " px per metre instead of ", options.png_pixels_per_metre,
                           " to stay within ", options.png_max_side_px, " px a side and ",
                           options.png_max_megapixels, " Mpx"));
    }
    return capped;
}

// A PNG of the given levels side by side, drawn with `layers`.
void write_png(const std::vector<const LevelLayout*>& layouts, const std::string& path,
               const RenderOptions& options, const DrawLayers& layers,
               const ScanUnderlay* underlay) {
    std::vector<LevelLayout> copies;
    copies.reserve(layouts.size());
    for (const auto* l : layouts) copies.push_back(*l);
    Sheet sheet = arrange(copies);
    double scale = png_scale(layouts, sheet, options, path);
    int width = std::max(1, static_cast<int>(sheet.width * scale));
    int height = std::max(1, static_cast<int>(sheet.height * scale));
    AtomicPath file(path);
    cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height);
    cairo_t* cr = cairo_create(surface);
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_paint(cr);
    cairo_scale(cr, scale, scale);
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_MITER);
    CairoCanvas canvas(cr);
    for (std::size_t i = 0; i < layouts.size(); ++i) {
        draw_level(canvas, *layouts[i], sheet.origins[i], layers,
                   density_of(*layouts[i], underlay));
    }
    cairo_status_t status = cairo_status(cr);
    cairo_destroy(cr);
    if (status == CAIRO_STATUS_SUCCESS) {
        status = cairo_surface_write_to_png(surface, file.temp_path().c_str());
    }
    cairo_surface_destroy(surface);
    check_cairo(status, path);
    file.commit();
}

void write_pdf(const std::vector<LevelLayout>& layouts, const std::string& path) {
    AtomicPath file(path);
    cairo_surface_t* surface =
        cairo_pdf_surface_create(file.temp_path().c_str(), layouts[0].width, layouts[0].height);
    cairo_pdf_surface_set_metadata(surface, CAIRO_PDF_METADATA_TITLE, "floorscan plan");
    cairo_pdf_surface_set_metadata(surface, CAIRO_PDF_METADATA_CREATOR,
                                   (std::string("floorscan ") + kVersion).c_str());
    cairo_t* cr = cairo_create(surface);
    CairoCanvas canvas(cr);
    for (const auto& l : layouts) {
        cairo_pdf_surface_set_size(surface, l.width, l.height);
        cairo_set_source_rgb(cr, 1, 1, 1);
        cairo_paint(cr);
        draw_level(canvas, l, Vec2::Zero(), plan_layers());
        cairo_show_page(cr);
    }
    cairo_status_t status = cairo_status(cr);
    cairo_destroy(cr);
    cairo_surface_finish(surface);
    if (status == CAIRO_STATUS_SUCCESS) status = cairo_surface_status(surface);
    cairo_surface_destroy(surface);
    check_cairo(status, path);
    file.commit();
}

}  // namespace

void RenderOptions::validate() const {
    require(units == "m" || units == "cm", "units",
            "must be \"m\" or \"cm\", not \"" + units + "\"");
    require(level >= -1, "level", "must be a level index or -1 for all");
    require(orientation == "plan" || model::valid_orientation(orientation), "orientation",
            "must be \"plan\", \"building\" or \"scan\", not \"" + orientation + "\"");
    require(std::isfinite(scale_denominator) && scale_denominator >= 0, "scale_denominator",
            "must be 0 (automatic) or a positive 1:N scale");
    require(std::isfinite(max_drawing_mm) && max_drawing_mm >= 50, "max_drawing_mm",
            "must be at least 50 mm");
    require(std::isfinite(margin_mm) && margin_mm >= 0 && margin_mm <= 100, "margin_mm",
            "must be within 0-100 mm");
    require(std::isfinite(text_pt) && text_pt >= 4 && text_pt <= 48, "text_pt",
            "must be within 4-48 pt");
    require(std::isfinite(min_text_pt) && min_text_pt >= 4 && min_text_pt <= text_pt, "min_text_pt",
            "must be within 4 pt and text_pt");
    require(std::isfinite(default_wall_thickness_m) && default_wall_thickness_m > 0 &&
                default_wall_thickness_m <= 2,
            "default_wall_thickness_m", "must be within 0-2 m");
    require(std::isfinite(png_pixels_per_metre) && png_pixels_per_metre >= 1 &&
                png_pixels_per_metre <= 10000,
            "png_pixels_per_metre", "must be within 1-10000");
    require(png_max_side_px >= 64 && png_max_side_px <= 32767, "png_max_side_px",
            "must be within 64-32767 (cairo's limit)");
    require(std::isfinite(png_max_megapixels) && png_max_megapixels >= 0.01 &&
                png_max_megapixels <= 500,
            "png_max_megapixels", "must be within 0.01-500");
    require(viewer_max_points >= 0 && viewer_max_points <= 2000000, "viewer_max_points",
            "must be within 0-2000000");
}

void write_drawings(const PlanDrawing& drawing, const model::FloorPlan& plan,
                    const std::string& out_dir, const RenderOptions& options,
                    const ScanUnderlay* underlay) {
    options.validate();
    std::error_code ec;
    std::filesystem::create_directories(out_dir, ec);
    if (ec) throw OutputError("render", out_dir, "", "cannot create the folder: " + ec.message());
    const std::string base = (std::filesystem::path(out_dir) / "plan").string();
    const auto& levels = drawing.levels;
    std::vector<const LevelLayout*> all;
    all.reserve(levels.size());
    for (const auto& l : levels) all.push_back(&l);
    const std::string svg =
        options.write_svg || options.write_viewer ? svg_document(drawing, underlay) : "";
    if (options.write_svg) write_file_atomic(base + ".svg", svg);
    if (options.write_png) {
        write_png(all, base + ".png", options, plan_layers(), nullptr);
        for (std::size_t i = 0; levels.size() > 1 && i < levels.size(); ++i) {
            write_png({&levels[i]}, log::str(base, "-level", levels[i].level + 1, ".png"), options,
                      plan_layers(), nullptr);
        }
    }
    if (options.write_pdf) write_pdf(levels, base + ".pdf");
    if (options.write_plan_over_scan && underlay) {
        write_png(all, base + "-over-scan.png", options, plan_over_scan_layers(), underlay);
    }
    if (options.write_viewer) {
        write_file_atomic(base + ".html", viewer_html(drawing, plan, underlay, options, svg));
    }
    log::verbose(
        log::str("render: wrote the drawings of ", levels.size(), " level(s) to ", out_dir));
}

void render_plan(const model::FloorPlan& plan, const std::string& out_dir,
                 const RenderOptions& options, const ScanUnderlay* underlay) {
    write_drawings(lay_out_plan(plan, options), plan, out_dir, options, underlay);
}

}  // namespace floorscan::render
