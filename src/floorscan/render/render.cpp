#include "floorscan/render/render.h"

#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "floorscan/core/atomic_file.h"
#include "floorscan/core/error.h"
#include "floorscan/core/log.h"
#include "floorscan/core/version.h"
#include "floorscan/render/draw.h"
#include "floorscan/render/layout.h"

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
extern "C" const char* __lsan_default_suppressions() { return "leak:libfontconfig.so\n"; }
#endif

namespace floorscan::render {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kLevelGapPt = 24;

void require(bool ok, const std::string& field, const std::string& what) {
    if (!ok) throw UsageError("render", "", "", "option " + field + " " + what);
}

void check_cairo(cairo_status_t status, const std::string& path) {
    if (status != CAIRO_STATUS_SUCCESS) {
        throw OutputError("render", path, "", cairo_status_to_string(status));
    }
}

struct Sheet {
    std::vector<Vec2> origins;  // of each level on the combined SVG/PNG page
    double width = 0;
    double height = 0;
};

// Levels side by side, in rows of up to three, each row as tall as its tallest level.
Sheet arrange(const std::vector<LevelLayout>& layouts) {
    Sheet sheet;
    std::size_t columns = std::min<std::size_t>(3, layouts.size());
    double y = 0;
    for (std::size_t row_start = 0; row_start < layouts.size(); row_start += columns) {
        double x = 0, row_height = 0;
        for (std::size_t i = row_start; i < std::min(layouts.size(), row_start + columns); ++i) {
            sheet.origins.push_back(Vec2(x, y));
            x += layouts[i].width + kLevelGapPt;
            row_height = std::max(row_height, layouts[i].height);
        }
        sheet.width = std::max(sheet.width, x - kLevelGapPt);
        y += row_height + kLevelGapPt;
    }
    sheet.height = y - kLevelGapPt;
    return sheet;
}

void draw_sheet(cairo_t* cr, const std::vector<LevelLayout>& layouts, const Sheet& sheet,
                std::vector<DrawnText>* texts) {
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_paint(cr);
    for (std::size_t i = 0; i < layouts.size(); ++i) {
        draw_level(cr, layouts[i], sheet.origins[i], texts);
    }
}

std::string xml_escape(const std::string& text) {
    std::string out;
    for (char c : text) {
        switch (c) {
            case '&':
                out += "&amp;";
                break;
            case '<':
                out += "&lt;";
                break;
            case '>':
                out += "&gt;";
                break;
            case '"':
                out += "&quot;";
                break;
            default:
                out += c;
        }
    }
    return out;
}

// cairo draws SVG text as glyph outlines; transparent <text> over them keeps the drawing
// searchable and selectable, the way the PDF's text is.
std::string text_layer(const std::vector<DrawnText>& texts) {
    std::string out =
        "<g id=\"floorscan-text\" fill=\"#000\" fill-opacity=\"0\" "
        "font-family=\"DejaVu Sans\" text-anchor=\"middle\" "
        "dominant-baseline=\"central\">\n";
    for (const auto& t : texts) {
        out +=
            log::str("<text transform=\"translate(", t.center.x(), " ", t.center.y(), ") rotate(",
                     t.angle * 180 / kPi, ")\" font-size=\"", t.size_pt, "\"",
                     t.bold ? " font-weight=\"bold\"" : "", ">", xml_escape(t.text), "</text>\n");
    }
    return out + "</g>\n";
}

void write_svg(const std::vector<LevelLayout>& layouts, const std::string& path) {
    Sheet sheet = arrange(layouts);
    AtomicPath file(path);
    std::vector<DrawnText> texts;
    cairo_surface_t* surface =
        cairo_svg_surface_create(file.temp_path().c_str(), sheet.width, sheet.height);
    cairo_t* cr = cairo_create(surface);
    draw_sheet(cr, layouts, sheet, &texts);
    cairo_status_t status = cairo_status(cr);
    cairo_destroy(cr);
    cairo_surface_finish(surface);
    if (status == CAIRO_STATUS_SUCCESS) status = cairo_surface_status(surface);
    cairo_surface_destroy(surface);
    check_cairo(status, path);

    std::string svg;
    {
        std::ifstream in(file.temp_path(), std::ios::binary);
        svg.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }
    auto end = svg.rfind("</svg>");
    if (end == std::string::npos) throw OutputError("render", path, "", "cairo wrote no SVG");
    std::string title = "<title>floorscan plan";
    for (const auto& l : layouts) title += " \u2013 " + xml_escape(l.title);
    title += "</title>\n";
    svg.insert(end, text_layer(texts));
    auto root = svg.find("<svg");
    auto root_end = root == std::string::npos ? root : svg.find('>', root);
    if (root_end != std::string::npos) svg.insert(root_end + 1, "\n" + title);
    {
        std::ofstream out(file.temp_path(), std::ios::binary | std::ios::trunc);
        out << svg;
        if (!out.flush()) throw OutputError("render", path, "", "cannot write");
    }
    file.commit();
}

void write_png(const std::vector<LevelLayout>& layouts, const std::string& path,
               const RenderOptions& options) {
    Sheet sheet = arrange(layouts);
    double scale = 1;
    for (const auto& l : layouts) {
        if (l.points_per_metre > 0) {
            scale = std::max(scale, options.png_pixels_per_metre / l.points_per_metre);
        }
    }
    double capped = std::min(
        {scale, options.png_max_side_px / sheet.width, options.png_max_side_px / sheet.height,
         std::sqrt(options.png_max_megapixels * 1e6 / (sheet.width * sheet.height))});
    if (capped < scale) {
        log::warn(log::str(
            "render: plan.png at ", std::lround(options.png_pixels_per_metre * capped / scale),
            " px per metre instead of ", options.png_pixels_per_metre, " to stay within ",
            options.png_max_side_px, " px a side and ", options.png_max_megapixels, " Mpx"));
    }
    int width = std::max(1, static_cast<int>(sheet.width * capped));
    int height = std::max(1, static_cast<int>(sheet.height * capped));
    AtomicPath file(path);
    cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height);
    cairo_t* cr = cairo_create(surface);
    cairo_scale(cr, capped, capped);
    draw_sheet(cr, layouts, sheet, nullptr);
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
    for (const auto& l : layouts) {
        cairo_pdf_surface_set_size(surface, l.width, l.height);
        cairo_set_source_rgb(cr, 1, 1, 1);
        cairo_paint(cr);
        draw_level(cr, l, Vec2::Zero(), nullptr);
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
}

void render_plan(const model::FloorPlan& plan, const std::string& out_dir,
                 const RenderOptions& options) {
    options.validate();
    if (options.level >= static_cast<int>(plan.levels.size()) && !plan.levels.empty()) {
        throw UsageError(
            "render", "", "",
            log::str("level ", options.level, " asked for, the plan has ", plan.levels.size()));
    }
    std::vector<model::Level> levels;
    std::string empty_note = "Nothing to draw: no walls or rooms were found on this level.";
    if (plan.levels.empty()) {
        empty_note = "Nothing to draw: the plan has no levels.";
        model::Level empty;
        empty.name = "Empty plan";
        levels.push_back(empty);
        log::warn("render: the plan has no levels; drawing an empty page");
    } else if (options.level >= 0) {
        levels.push_back(finite_level(plan.levels[options.level]));
    } else {
        for (const auto& level : plan.levels) levels.push_back(finite_level(level));
    }
    TextMeasure measure = cairo_text_measure();
    std::vector<LevelLayout> layouts;
    for (const auto& level : levels) {
        layouts.push_back(layout_level(level, options, measure, empty_note));
    }

    std::error_code ec;
    std::filesystem::create_directories(out_dir, ec);
    if (ec) throw OutputError("render", out_dir, "", "cannot create the folder: " + ec.message());
    std::string base = (std::filesystem::path(out_dir) / "plan").string();
    if (options.write_svg) write_svg(layouts, base + ".svg");
    if (options.write_png) write_png(layouts, base + ".png", options);
    if (options.write_pdf) write_pdf(layouts, base + ".pdf");
    log::verbose(log::str("render: wrote ", base, ".svg/.png/.pdf, ", layouts.size(), " level(s)"));
}

}  // namespace floorscan::render
