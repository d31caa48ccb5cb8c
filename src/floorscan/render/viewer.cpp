#include "floorscan/render/viewer.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <nlohmann/json.hpp>

#include "floorscan/core/base64.h"
#include "floorscan/core/version.h"
#include "floorscan/render/svg.h"
#include "floorscan/render/underlay.h"

namespace floorscan::render {

namespace resources {
// cmake/EmbedFiles.cmake writes these from libjs-three and render/viewer/.
extern const unsigned char kThreeJs[];
extern const std::size_t kThreeJsSize;
extern const unsigned char kOrbitControlsJs[];
extern const std::size_t kOrbitControlsJsSize;
extern const unsigned char kViewerHtml[];
extern const std::size_t kViewerHtmlSize;
extern const unsigned char kViewerCss[];
extern const std::size_t kViewerCssSize;
extern const unsigned char kViewerJs[];
extern const std::size_t kViewerJsSize;
}  // namespace resources

namespace {

std::string_view resource(const unsigned char* bytes, std::size_t size) {
    return {reinterpret_cast<const char*>(bytes), size};
}

std::string html_escape(const std::string& text) {
    std::string out;
    for (char c : text) {
        if (c == '&') {
            out += "&amp;";
        } else if (c == '<') {
            out += "&lt;";
        } else if (c == '>') {
            out += "&gt;";
        } else if (c == '"') {
            out += "&quot;";
        } else {
            out += c;
        }
    }
    return out;
}

// The thinned scan as little-endian int16 x, y, z triples, `scale` metres per unit from
// `offset`: a third of the size of floats, at 1 cm on any building up to 300 m across.
nlohmann::json points_json(const ScanUnderlay* underlay, int max_points) {
    nlohmann::json out = {{"count", 0}, {"scale", 0.01}, {"offset", {0, 0, 0}}, {"data", ""}};
    if (!underlay || underlay->points.empty() || max_points <= 0) return out;
    const auto& pts = underlay->points;
    std::size_t stride = std::max<std::size_t>(1, (pts.size() + max_points - 1) / max_points);
    Eigen::Vector3f lo = pts[0], hi = pts[0];
    for (const auto& p : pts) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    Eigen::Vector3f centre = 0.5f * (lo + hi);
    double scale = std::max(0.01, static_cast<double>((hi - lo).maxCoeff()) / 60000);
    std::string bytes;
    std::size_t count = 0;
    for (std::size_t i = 0; i < pts.size(); i += stride, ++count) {
        for (int k = 0; k < 3; ++k) {
            auto v = static_cast<std::int16_t>(std::lround((pts[i][k] - centre[k]) / scale));
            bytes += static_cast<char>(v & 0xff);
            bytes += static_cast<char>((v >> 8) & 0xff);
        }
    }
    out["count"] = count;
    out["scale"] = scale;
    out["offset"] = {centre.x(), centre.y(), centre.z()};
    out["data"] = base64_encode(bytes);
    return out;
}

std::string page_data(const PlanDrawing& drawing, const model::FloorPlan& plan,
                      const ScanUnderlay* underlay, const RenderOptions& options) {
    nlohmann::json all = model::to_json(plan);
    nlohmann::json levels = nlohmann::json::array();
    for (const auto& l : drawing.levels) {
        if (l.level >= plan.levels.size()) continue;
        nlohmann::json level = all["levels"][l.level];
        level["index"] = l.level;
        level["drawing_rotation_deg"] = l.drawing_rotation_deg;
        levels.push_back(level);
    }
    nlohmann::json data = {{"units", options.units},
                           {"default_wall_thickness_m", options.default_wall_thickness_m},
                           {"levels", levels},
                           {"points", points_json(underlay, options.viewer_max_points)}};
    std::string text = data.dump();
    // Inside <script> a "</" could end the element; JSON allows "<\/".
    for (std::size_t at = 0; (at = text.find("</", at)) != std::string::npos; at += 3) {
        text.replace(at, 2, "<\\/");
    }
    return text;
}

}  // namespace

std::string viewer_html(const PlanDrawing& drawing, const model::FloorPlan& plan,
                        const ScanUnderlay* underlay, const RenderOptions& options,
                        const std::string& svg) {
    std::string title = "floorscan plan";
    for (const auto& l : drawing.levels) title += " \u2013 " + l.title;
    const std::string data = page_data(drawing, plan, underlay, options);
    std::string_view page = resource(resources::kViewerHtml, resources::kViewerHtmlSize);
    std::string out;
    out.reserve(page.size() + svg.size() + data.size() + resources::kThreeJsSize + 100000);
    // One pass over the template: @NAME@ marks where a part goes.
    for (std::size_t at = 0; at < page.size();) {
        std::size_t start = page.find('@', at);
        std::size_t end = start == std::string_view::npos ? start : page.find('@', start + 1);
        if (end == std::string_view::npos) {
            out.append(page.substr(at));
            break;
        }
        std::string_view name = page.substr(start + 1, end - start - 1);
        out.append(page.substr(at, start - at));
        if (name == "TITLE") {
            out += html_escape(title);
        } else if (name == "GENERATOR") {
            out += std::string("floorscan ") + kVersion;
        } else if (name == "CSS") {
            out.append(resource(resources::kViewerCss, resources::kViewerCssSize));
        } else if (name == "SVG") {
            out += svg;
        } else if (name == "DATA") {
            out += data;
        } else if (name == "THREE") {
            out.append(resource(resources::kThreeJs, resources::kThreeJsSize));
        } else if (name == "ORBIT") {
            out.append(resource(resources::kOrbitControlsJs, resources::kOrbitControlsJsSize));
        } else if (name == "VIEWER") {
            out.append(resource(resources::kViewerJs, resources::kViewerJsSize));
        } else {
            out += '@';
            at = start + 1;
            continue;
        }
        at = end + 1;
    }
    return out;
}

}  // namespace floorscan::render
