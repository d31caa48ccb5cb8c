#include "floorscan/export/dxf.h"

#include <Eigen/Geometry>
#include <cmath>

#include "floorscan/core/atomic_file.h"
#include "floorscan/core/error.h"
#include "floorscan/core/log.h"
#include "floorscan/export/dxf_entities.h"

namespace floorscan::exporter {

namespace {

constexpr double kPi = 3.14159265358979323846;
// CAD text heights are the height of capitals: DejaVu Sans' are 0.73 of its size.
constexpr double kCapHeightPerPt = 0.73;

// Page points back to metres: the level's drawing frame turned by `turn_deg` (minus the
// level's drawing rotation gives the plan frame).
struct PageToMetres {
    PageToMetres(const render::LevelLayout& l, double turn_deg)
        : l_(l),
          turn_deg_(turn_deg),
          turn_(Eigen::Rotation2Dd(turn_deg * kPi / 180).toRotationMatrix()) {}
    Vec2 operator()(const Vec2& page) const { return turn_ * l_.transform.to_drawing(page); }
    // The angle in degrees of a page direction (page y runs down).
    double degrees(double page_angle) const {
        double d = -page_angle * 180 / kPi + turn_deg_;
        return std::abs(d) < 1e-9 ? 0.0 : d;
    }
    const render::LevelLayout& l_;
    double turn_deg_;
    Eigen::Matrix2d turn_;
};

// The turn from a level's drawing frame to the file's: back to the plan frame for a
// georeferenced scan in site coordinates (its input's own orientation), else none (the page's).
double file_turn_deg(const render::LevelLayout& l, const Vec2& site) {
    return site.isZero() ? 0.0 : -l.drawing_rotation_deg;
}

// One level's laid-out drawing in metres.
class LevelWriter {
public:
    LevelWriter(const render::LevelLayout& l, double turn_deg, DxfEntities& out)
        : l_(l), out_(out), to_m_(l, turn_deg) {}
    void walls();
    void openings();
    void rooms();
    void labels();
    void dimensions();

private:
    Vec2 at(const Vec2& page) const { return to_m_(page); }
    double height(double size_pt) const { return size_pt * kCapHeightPerPt / l_.points_per_metre; }
    double degrees(double page_angle) const { return to_m_.degrees(page_angle); }
    std::vector<Vec2> polygon(const render::Polygon& page) const {
        std::vector<Vec2> out;
        for (const auto& p : page) out.push_back(at(p));
        return out;
    }
    void text_block(const char* layer, const render::TextBlock& block) {
        for (std::size_t i = 0; i < block.lines.size(); ++i) {
            out_.text(layer, at(block.line_center(i)), height(block.lines[i].size_pt),
                      block.lines[i].text, degrees(block.angle));
        }
    }

    const render::LevelLayout& l_;
    DxfEntities& out_;
    PageToMetres to_m_;
};

void LevelWriter::walls() {
    for (const auto& w : l_.walls) {
        out_.polyline("WALLS", polygon(w.outline), true, w.assumed_thickness ? "DASHED" : nullptr);
    }
}

void LevelWriter::openings() {
    for (const auto& o : l_.openings) {
        Vec2 ai = at(o.jamb_a_in), ao = at(o.jamb_a_out), bi = at(o.jamb_b_in),
             bo = at(o.jamb_b_out);
        switch (o.type) {
            case model::OpeningType::kDoor: {
                Vec2 hinge = at(o.hinge);
                Vec2 open = at(o.leaf_end) - hinge, closed = at(o.closed_end) - hinge;
                out_.line("DOORS", hinge, hinge + open);
                double a_open = std::atan2(open.y(), open.x()) * 180 / kPi;
                double a_closed = std::atan2(closed.y(), closed.x()) * 180 / kPi;
                // ARC runs counter-clockwise from 50 to 51.
                bool ccw = open.x() * closed.y() - open.y() * closed.x() > 0;
                out_.arc("DOORS", hinge, open.norm(), ccw ? a_open : a_closed,
                         ccw ? a_closed : a_open);
                break;
            }
            case model::OpeningType::kWindow:
                out_.line("WINDOWS", ai, bi);
                out_.line("WINDOWS", 0.5 * (ai + ao), 0.5 * (bi + bo));
                out_.line("WINDOWS", ao, bo);
                break;
            case model::OpeningType::kOpening:
                out_.line("DOORS", ai, bi, "DASHED");
                out_.line("DOORS", ao, bo, "DASHED");
                break;
        }
    }
}

void LevelWriter::rooms() {
    for (const auto& r : l_.rooms) out_.polyline("ROOMS", polygon(r.polygon), true);
}

void LevelWriter::labels() {
    for (const auto& label : l_.room_labels) text_block("TEXT", label);
    if (!l_.note.lines.empty()) text_block("TEXT", l_.note);
}

void LevelWriter::dimensions() {
    for (const auto& d : l_.dimensions) {
        std::vector<std::pair<Vec2, Vec2>> lines;
        for (const auto& e : render::extension_lines(d)) lines.push_back({at(e.a), at(e.b)});
        render::Segment s = render::dimension_line(d);
        lines.push_back({at(s.a), at(s.b)});
        for (const auto& t : render::tick_marks(d)) lines.push_back({at(t.a), at(t.b)});
        const std::string value = d.text.lines.empty() ? "" : d.text.lines[0].text;
        double size = d.text.lines.empty() ? l_.text_pt : d.text.lines[0].size_pt;
        Vec2 along = at(d.line_to) - at(d.line_from);
        double line_degrees = std::atan2(along.y(), along.x()) * 180 / kPi;
        out_.dimension("DIMENSIONS", at(d.measured_from), at(d.measured_to), at(d.line_to),
                       line_degrees, at(d.text.center), height(size), degrees(d.text.angle), value,
                       lines);
    }
}

// Extent of a level's drawing in the file's frame, for laying levels side by side.
bool level_extent(const render::LevelLayout& l, double turn_deg, Vec2& lo, Vec2& hi) {
    lo = Vec2::Constant(1e300);
    hi = Vec2::Constant(-1e300);
    const PageToMetres to_m(l, turn_deg);
    auto add = [&](const Vec2& page) {
        Vec2 p = to_m(page);
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
    };
    for (const auto& w : l.walls) {
        for (const auto& p : w.outline) add(p);
    }
    for (const auto& r : l.rooms) {
        for (const auto& p : r.polygon) add(p);
    }
    return lo.x() <= hi.x();
}

void require(bool ok, const std::string& field, const std::string& what) {
    if (!ok) throw UsageError("dxf", "", "", "option " + field + " " + what);
}

}  // namespace

void DxfOptions::validate() const {
    require(units == "m" || units == "cm", "units",
            "must be \"m\" or \"cm\", not \"" + units + "\"");
    require(level >= -1, "level", "must be a level index or -1 for all");
    require(std::isfinite(level_spacing_m) && level_spacing_m >= 0 && level_spacing_m <= 1000,
            "level_spacing_m", "must be within 0-1000 m");
    require(std::isfinite(default_wall_thickness_m) && default_wall_thickness_m > 0 &&
                default_wall_thickness_m <= 2,
            "default_wall_thickness_m", "must be within 0-2 m");
}

void write_dxf(const render::PlanDrawing& drawing, const std::string& path,
               const DxfOptions& options) {
    options.validate();
    DxfEntities entities;
    DimensionStyle style;
    const Vec2 site =
        options.local ? Vec2(Vec2::Zero()) : Vec2(model::site_offset_m(drawing.frame).head<2>());
    double next_x = 0;
    bool drew = false;
    for (const auto& l : drawing.levels) {
        if (options.level >= 0 && static_cast<int>(l.level) != options.level) continue;
        Vec2 lo, hi;
        const double turn_deg = file_turn_deg(l, site);
        if (!level_extent(l, turn_deg, lo, hi)) continue;
        if (!drew && l.points_per_metre > 0) {
            double ppm = l.points_per_metre;
            style.text_height_m = l.text_pt * kCapHeightPerPt / ppm;
            style.tick_m = 3 / ppm;
            style.extension_offset_m = 2 / ppm;
            style.extension_beyond_m = render::kDimensionOvershootPt / ppm;
            style.text_gap_m = 1.5 / ppm;
        }
        // Levels side by side along x, each titled above its drawing; the first in site
        // coordinates.
        entities.set_offset(drew ? Vec2(next_x - lo.x(), site.y()) : site);
        LevelWriter writer(l, turn_deg, entities);
        writer.walls();
        writer.openings();
        writer.rooms();
        if (options.room_labels) writer.labels();
        if (options.dimensions) writer.dimensions();
        double top = entities.hi().y();
        double h = l.heading.lines.empty()
                       ? 0.3
                       : l.heading.lines[0].size_pt * kCapHeightPerPt / l.points_per_metre;
        entities.text("TEXT", Vec2(0.5 * (lo.x() + hi.x()), top + 2 * h), h, l.title);
        next_x = entities.hi().x() + options.level_spacing_m;
        drew = true;
    }
    if (!drew) {
        entities.set_offset(site);
        entities.text("TEXT", Vec2(0, 0), 0.3, "floorscan: no walls or rooms to draw");
        log::warn("dxf: the plan has no walls or rooms; plan.dxf holds only a note");
    }
    AtomicFile file(path);
    file.stream() << dxf_document(entities, style, site);
    file.commit();
}

void write_dxf(const model::FloorPlan& plan, const std::string& path, const DxfOptions& options) {
    options.validate();
    render::RenderOptions render;
    render.units = options.units;
    render.level = options.level;
    render.default_wall_thickness_m = options.default_wall_thickness_m;
    render.show_dimensions = options.dimensions;
    render.show_room_labels = options.room_labels;
    if (options.level >= static_cast<int>(plan.levels.size()) && !plan.levels.empty()) {
        throw UsageError(
            "dxf", "", "",
            log::str("level ", options.level, " asked for, the plan has ", plan.levels.size()));
    }
    write_dxf(render::lay_out_plan(plan, render), path, options);
}

}  // namespace floorscan::exporter
