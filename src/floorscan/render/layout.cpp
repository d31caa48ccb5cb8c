#include "floorscan/render/layout.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "floorscan/core/error.h"
#include "floorscan/core/log.h"
#include "floorscan/core/version.h"
#include "floorscan/model/drawing_frame.h"
#include "floorscan/render/drawing_check.h"
#include "floorscan/render/layouter.h"

namespace floorscan::render {

namespace {

constexpr double kPointsPerMetreFullSize = 72.0 / 0.0254;
constexpr double kPointsPerMm = 72.0 / 25.4;

using model::drawable;

double choose_scale(double long_side_m, const RenderOptions& options) {
    if (options.scale_denominator > 0) return options.scale_denominator;
    for (double decade = 10; decade < 1e12; decade *= 10) {
        for (double mantissa : {1.0, 2.0, 2.5, 5.0}) {
            double denominator = decade * mantissa;
            if (denominator < 50) continue;
            if (long_side_m * 1000 / denominator <= options.max_drawing_mm) return denominator;
        }
    }
    return 1e12;
}

double rotation_for(const model::Level& level, const RenderOptions& options) {
    if (options.orientation == "scan") return 0;
    if (options.orientation == "building") return model::building_rotation_deg(level);
    return std::isfinite(level.drawing_rotation_deg) ? level.drawing_rotation_deg : 0.0;
}

// The drawing check of every laid-out level, in the log: a collision is a defect of the layout.
void report_check(const LevelLayout& layout) {
    DrawingCheck check = check_drawing(layout);
    log::verbose(log::str("render: ", layout.title, ": drawing check: ", check.count(),
                          " collisions among ", check.texts, " texts, ", check.dimensions,
                          " dimensions, ", check.swings, " door swings and ", check.walls,
                          " wall pieces; ", layout.dropped.size(), " left out"));
    for (std::size_t i = 0; i < check.collisions.size() && i < 5; ++i) {
        log::warn("render: " + layout.title + ": drawing check: " + check.collisions[i]);
    }
}

}  // namespace

// Within [-90°, 90°) in the page's frame (y down): a vertical text reads from bottom to top, so
// from the right of the sheet (ISO 129-1).
double readable_angle(const Vec2& page_direction) {
    double angle = std::atan2(page_direction.y(), page_direction.x());
    if (angle > kPi / 2 - 1e-9) angle -= kPi;
    if (angle < -kPi / 2 - 1e-9) angle += kPi;
    return angle;
}

Polygon padded_box(const TextBlock& block) {
    Vec2 along(std::cos(block.angle), std::sin(block.angle));
    return oriented_rect(block.center, along, block.width + 2 * kTextPadPt,
                         block.height + 2 * kTextPadPt);
}

std::vector<Segment> extension_lines(const DimensionShape& d) {
    Vec2 out = d.line_from - d.from;
    double reach = out.norm();
    if (!(reach > 0)) return {};
    out /= reach;
    return {{d.from, d.line_from + out * kDimensionOvershootPt},
            {d.to, d.line_to + out * kDimensionOvershootPt}};
}

Segment dimension_line(const DimensionShape& d) {
    Vec2 along = d.line_to - d.line_from;
    double length = along.norm();
    if (!(length > 0) || !d.overshoot) return {d.line_from, d.line_to};
    along /= length;
    return {d.line_from - along * kDimensionOvershootPt, d.line_to + along * kDimensionOvershootPt};
}

std::vector<Segment> tick_marks(const DimensionShape& d) {
    Vec2 along = d.line_to - d.line_from;
    if (!(along.norm() > 0)) return {};
    along.normalize();
    Vec2 out = d.line_from - d.from;
    out = out.norm() > 0 ? Vec2(out.normalized()) : Vec2(-along.y(), along.x());
    Vec2 tick = (along + out).normalized() * 3;
    return {{d.line_from - tick, d.line_from + tick}, {d.line_to - tick, d.line_to + tick}};
}

Vec2 LevelLayout::plan_to_page(const Vec2& point_in_plan) const {
    return transform.to_page(model::rotate_deg(point_in_plan, drawing_rotation_deg));
}

void LevelLayouter::collect_walls() {
    outlines_ = model::wall_outlines(level_, options_.default_wall_thickness_m);
    for (std::size_t k : outlines_.unplaced_openings) {
        log::warn(log::str("render: opening ", level_.openings[k].id, " is on no wall; not drawn"));
    }
}

const model::Room* LevelLayouter::room_at(const Vec2& p) const {
    for (const auto& room : level_.rooms) {
        if (point_in_polygon(p, room.polygon)) return &room;
    }
    return nullptr;
}

bool LevelLayouter::inside_any_room(const Vec2& p) const { return room_at(p) != nullptr; }

bool LevelLayouter::faces_room(const model::WallOutline& wall, int side) const {
    return model::wall_side_faces(wall, side, [this](const Vec2& p) { return inside_any_room(p); });
}

void LevelLayouter::build_wall_and_room_shapes() {
    for (const auto& piece : model::wall_pieces(outlines_)) {
        WallShape shape;
        for (const auto& p : piece.polygon) shape.outline.push_back(page(p));
        shape.assumed_thickness = piece.assumed;
        shape.wall = outlines_.walls[piece.outline].wall;
        shape.observed_fraction = level_.walls[shape.wall].observed_fraction;
        solid_.add(shape.outline);
        out_.walls.push_back(std::move(shape));
    }
    int colour = 0;
    for (std::size_t k = 0; k < level_.rooms.size(); ++k) {
        const auto& room = level_.rooms[k];
        if (room.polygon.size() < 3) continue;
        RoomShape shape;
        shape.room = k;
        shape.colour = colour++;
        for (const auto& p : room.polygon) shape.polygon.push_back(page(p));
        out_.rooms.push_back(std::move(shape));
    }
}

void LevelLayouter::set_scale_bar() {
    double ppm = out_.points_per_metre;
    double bar_m = 1;
    bool done = false;
    for (double decade = 1e-3; decade < 1e12 && !done; decade *= 10) {
        for (double mantissa : {1.0, 2.0, 5.0}) {
            if (decade * mantissa * ppm >= 70) {
                bar_m = decade * mantissa;
                done = true;
                break;
            }
        }
    }
    out_.scale_bar_metres = bar_m;
    double mantissa = bar_m / std::pow(10, std::floor(std::log10(bar_m) + 1e-9));
    out_.scale_bar_segments = mantissa < 1.5 ? 5 : (mantissa < 3 ? 4 : 5);
}

void LevelLayouter::set_title_lines() {
    const std::string& units = options_.units;
    std::string scale =
        log::str("Scale 1:", std::llround(out_.scale_denominator), " (PDF at 100 %)");
    out_.title_lines = {{out_.title, options_.text_pt + 1, true}, {scale, options_.text_pt, false}};
    out_.title_lines.push_back({"Lengths in " + units + ", areas in m\u00b2", options_.text_pt});
    if (level_.ceiling_z > level_.floor_z) {
        out_.title_lines.push_back(
            {"Floor z " + format_length(level_.floor_z, units) + units_suffix(units) +
                 ", ceiling z " + format_length(level_.ceiling_z, units) + units_suffix(units),
             options_.text_pt});
    }
    int assumed = 0;
    for (const auto& w : outlines_.walls) assumed += w.assumed;
    if (assumed > 0) {
        out_.title_lines.push_back({"Grey dashed walls: thickness assumed " +
                                        format_length(options_.default_wall_thickness_m, units) +
                                        units_suffix(units),
                                    options_.text_pt});
    }
    if (std::abs(out_.drawing_rotation_deg) >= 0.05) {
        char turn[64];
        std::snprintf(turn, sizeof turn, "Turned %.1f\u00b0 from the plan frame",
                      out_.drawing_rotation_deg);
        out_.title_lines.push_back({turn, options_.text_pt});
    }
    out_.title_lines.push_back({std::string("floorscan ") + kVersion, options_.text_pt});
}

void LevelLayouter::finish_page() {
    const double margin = options_.margin_mm * kPointsPerMm;
    Box drawing;
    for (const auto& w : out_.walls) drawing.add(w.outline);
    for (const auto& r : out_.rooms) drawing.add(r.polygon);
    for (const auto& o : out_.openings) {
        drawing.add(o.jamb_a_in), drawing.add(o.jamb_a_out);
        drawing.add(o.jamb_b_in), drawing.add(o.jamb_b_out);
        drawing.add(o.swing);
    }
    for (const auto& l : out_.room_labels) drawing.add(l.box());
    for (const auto& d : out_.dimensions) {
        drawing.add(d.text.box());
        for (const auto& s : extension_lines(d)) drawing.add(s.a), drawing.add(s.b);
        drawing.add(dimension_line(d).a), drawing.add(dimension_line(d).b);
    }
    if (drawing.empty()) {
        out_.note = make_block({{empty_note_, 11, false}}, measure_);
        out_.note.center = Vec2(out_.note.width / 2 + 20, 60);
        drawing.add(Vec2(0, 0));
        drawing.add(Vec2(out_.note.width + 40, 120));
    }
    out_.heading = make_block({{out_.title, options_.text_pt + 5, true}}, measure_);
    set_scale_bar();
    set_title_lines();
    TextBlock title = make_block(out_.title_lines, measure_);
    out_.title_lines = title.lines;
    out_.title_block_width = title.width + 16;
    double title_height = title.height + 12;
    double bar_width = out_.scale_bar_metres * out_.points_per_metre + 40;

    Vec2 size = drawing.max - drawing.min;
    double content_width =
        std::max({size.x(), out_.title_block_width + 24 + bar_width, out_.heading.width});
    out_.width = content_width + 2 * margin;
    double top = margin + out_.heading.height + 10;
    out_.heading.center = Vec2(margin + out_.heading.width / 2, margin + out_.heading.height / 2);
    out_.offset = Vec2(margin + (content_width - size.x()) / 2, top) - drawing.min;
    double below = top + size.y() + 14;
    out_.title_block_origin = Vec2(out_.width - margin - out_.title_block_width, below);
    out_.scale_bar_origin = Vec2(margin + 4, below + 16);
    out_.height = below + std::max(title_height, 80.0) + margin;  // room for a legend
}

LevelLayout LevelLayouter::run() {
    out_.title = level_.name.empty() ? "Level" : level_.name;
    out_.units = options_.units;
    out_.text_pt = options_.text_pt;
    Box plan;
    for (const auto& w : level_.walls) plan.add(w.start), plan.add(w.end);
    for (const auto& r : level_.rooms) plan.add(r.polygon);
    Vec2 extent = plan.empty() ? Vec2(1, 1) : Vec2(plan.max - plan.min);
    out_.scale_denominator = choose_scale(std::max(extent.x(), extent.y()), options_);
    out_.points_per_metre = kPointsPerMetreFullSize / out_.scale_denominator;
    transform_.points_per_metre = out_.points_per_metre;
    if (plan.empty()) {
        out_.transform = transform_;
        finish_page();
        return out_;
    }
    centroid_ = 0.5 * (plan.min + plan.max);
    extent_m_ = extent.norm();
    axes_rad_ = model::dominant_wall_direction_deg(level_) * kPi / 180;
    transform_.drawing_min = plan.min;
    transform_.drawing_max = plan.max;
    out_.transform = transform_;

    collect_walls();
    build_wall_and_room_shapes();
    place_doors();
    place_other_openings();
    if (options_.show_dimensions) {
        place_exterior_dimensions();
        place_oblique_wall_dimensions();
    }
    if (options_.show_room_labels) place_room_labels();
    if (options_.show_dimensions) place_interior_dimensions();
    finish_page();
    return out_;
}

LevelLayout layout_level(const model::Level& level, const RenderOptions& options,
                         const TextMeasure& measure, const std::string& empty_note) {
    model::Level turned = level;
    turned.drawing_rotation_deg = rotation_for(level, options);
    model::Level drawn = model::level_in_drawing_frame(turned);
    return LevelLayouter(drawn, turned.drawing_rotation_deg, options, measure, empty_note).run();
}

PlanDrawing lay_out_plan(const model::FloorPlan& plan, const RenderOptions& options) {
    options.validate();
    if (options.level >= static_cast<int>(plan.levels.size()) && !plan.levels.empty()) {
        throw UsageError(
            "render", "", "",
            log::str("level ", options.level, " asked for, the plan has ", plan.levels.size()));
    }
    TextMeasure measure = cairo_text_measure();
    PlanDrawing drawing;
    drawing.frame = plan.frame;
    if (plan.levels.empty()) {
        model::Level empty;
        empty.name = "Empty plan";
        log::warn("render: the plan has no levels; drawing an empty page");
        drawing.levels.push_back(
            layout_level(empty, options, measure, "Nothing to draw: the plan has no levels."));
        return drawing;
    }
    for (std::size_t i = 0; i < plan.levels.size(); ++i) {
        if (options.level >= 0 && static_cast<int>(i) != options.level) continue;
        LevelLayout layout = layout_level(finite_level(plan.levels[i]), options, measure);
        layout.level = i;
        report_check(layout);
        drawing.levels.push_back(std::move(layout));
    }
    return drawing;
}

model::Level finite_level(const model::Level& level) {
    model::Level out = level;
    out.walls.clear();
    out.rooms.clear();
    out.openings.clear();
    std::size_t dropped = 0;
    for (auto wall : level.walls) {
        if (!drawable(wall.start) || !drawable(wall.end)) {
            ++dropped;
            continue;
        }
        if (wall.thickness_m && !std::isfinite(*wall.thickness_m)) wall.thickness_m.reset();
        out.walls.push_back(wall);
    }
    for (const auto& room : level.rooms) {
        bool ok = room.polygon.size() >= 3;
        for (const auto& p : room.polygon) ok = ok && drawable(p);
        if (ok) {
            out.rooms.push_back(room);
        } else {
            ++dropped;
        }
    }
    for (const auto& opening : level.openings) {
        if (drawable(opening.center) && std::isfinite(opening.width_m)) {
            out.openings.push_back(opening);
        } else {
            ++dropped;
        }
    }
    if (!std::isfinite(out.floor_z)) out.floor_z = 0;
    if (!std::isfinite(out.ceiling_z)) out.ceiling_z = out.floor_z;
    if (!std::isfinite(out.drawing_rotation_deg)) out.drawing_rotation_deg = 0;
    if (dropped > 0) {
        log::warn(log::str(
            "render: level ", level.name, ": ", dropped,
            " walls, rooms or openings with non-finite or out-of-range coordinates not drawn"));
    }
    return out;
}

}  // namespace floorscan::render
