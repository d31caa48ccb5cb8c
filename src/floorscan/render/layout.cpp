#include "floorscan/render/layout.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "floorscan/core/log.h"
#include "floorscan/core/version.h"
#include "floorscan/model/wall_outline.h"

namespace floorscan::render {

namespace {

constexpr double kPointsPerMetreFullSize = 72.0 / 0.0254;
constexpr double kPointsPerMm = 72.0 / 25.4;
constexpr double kPi = 3.14159265358979323846;
constexpr double kDimRowPt = 15;      // spacing of stacked dimension lines
constexpr double kDimFirstRowPt = 9;  // first dimension line beyond a wall face
constexpr double kTextPadPt = 1.5;    // clearance kept around every label

using model::drawable;

Vec2 page_vector(const Vec2& plan_vector) { return Vec2(plan_vector.x(), -plan_vector.y()); }

// Text turned so it reads left to right or bottom to top, as on drawings.
double readable_angle(const Vec2& page_direction) {
    double angle = std::atan2(page_direction.y(), page_direction.x());
    if (angle > kPi / 2 + 1e-9) angle -= kPi;
    if (angle <= -kPi / 2 + 1e-9) angle += kPi;
    return angle;
}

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

class Occupancy {
public:
    void add(Polygon polygon) {
        boxes_.push_back(bounds(polygon));
        polygons_.push_back(std::move(polygon));
    }
    bool hits(const Polygon& polygon) const {
        Box box = bounds(polygon);
        for (std::size_t i = 0; i < polygons_.size(); ++i) {
            if (boxes_[i].overlaps(box) && convex_overlap(polygons_[i], polygon)) return true;
        }
        return false;
    }
    bool hits_one(std::size_t i, const Polygon& polygon) const {
        return boxes_[i].overlaps(bounds(polygon)) && convex_overlap(polygons_[i], polygon);
    }

private:
    std::vector<Polygon> polygons_;
    std::vector<Box> boxes_;
};

// Dimension lines: a new one may cross another at an angle (chains meet that way at corners and
// across rooms) but must not run along one, where the two would read as one.
class LineOccupancy {
public:
    void add(const Vec2& a, const Vec2& b) {
        Vec2 d = b - a;
        directions_.push_back(d.norm() > 0 ? Vec2(d.normalized()) : Vec2(1, 0));
        lines_.add(segment_rect(a, b, kParallelClearancePt));
    }
    bool hits(const Vec2& a, const Vec2& b) const {
        Vec2 d = b - a;
        Vec2 u = d.norm() > 0 ? Vec2(d.normalized()) : Vec2(1, 0);
        Polygon rect = segment_rect(a, b, kParallelClearancePt);
        for (std::size_t i = 0; i < directions_.size(); ++i) {
            if (std::abs(directions_[i].dot(u)) > 0.9 && lines_.hits_one(i, rect)) return true;
        }
        return false;
    }
    // For labels, which must keep off every line.
    bool hits(const Polygon& polygon) const { return lines_.hits(polygon); }

private:
    static constexpr double kParallelClearancePt = 3;
    std::vector<Vec2> directions_;
    Occupancy lines_;
};

using PlanWall = model::WallOutline;

struct PlanOpening {
    model::OpeningType type;
    std::size_t wall;
    double s0, s1;
};

TextBlock make_block(std::vector<TextLine> lines, const TextMeasure& measure) {
    TextBlock block;
    for (const auto& line : lines) {
        TextSize size = measure(line);
        block.width = std::max(block.width, size.width);
        block.height += size.height;
    }
    block.lines = std::move(lines);
    return block;
}

Polygon padded_box(const TextBlock& block) {
    Vec2 along(std::cos(block.angle), std::sin(block.angle));
    return oriented_rect(block.center, along, block.width + 2 * kTextPadPt,
                         block.height + 2 * kTextPadPt);
}

std::string room_name(const model::Room& room) { return room.name.empty() ? room.id : room.name; }

std::vector<TextLine> room_lines(const model::Room& room, const RenderOptions& options,
                                 double size) {
    std::vector<TextLine> lines;
    lines.push_back({room_name(room), size + 1, true});
    double area = room.area_m2 > 0 ? room.area_m2 : std::abs(model::polygon_area(room.polygon));
    lines.push_back({format_area(area), size, false});
    std::string suffix = units_suffix(options.units);
    if (room.width_m > 0 && room.length_m > 0) {
        lines.push_back({format_length(room.width_m, options.units) + " \u00d7 " +
                             format_length(room.length_m, options.units) + suffix,
                         size, false});
    }
    if (options.show_ceiling_height && room.ceiling_height_m > 0) {
        std::string text = "h " + format_length(room.ceiling_height_m, options.units) + suffix;
        if (room.ceiling_max_m - room.ceiling_min_m > 0.05 && room.ceiling_min_m > 0) {
            text += " (" + format_length(room.ceiling_min_m, options.units) + "\u2013" +
                    format_length(room.ceiling_max_m, options.units) + ")";
        }
        lines.push_back({text, size, false});
    }
    return lines;
}

// Interior points of a room ordered by their distance to its boundary, the pole of
// inaccessibility first: a label there sits in the widest part, not at the centroid of an L.
std::vector<Vec2> label_candidates(const Polygon& polygon) {
    Box box = bounds(polygon);
    Vec2 size = box.max - box.min;
    double step = std::max(1.0, std::min(size.x(), size.y()) / 24);
    Vec2 middle = 0.5 * (box.min + box.max);
    std::vector<std::pair<double, Vec2>> scored;
    for (double y = box.min.y() + step / 2; y < box.max.y(); y += step) {
        for (double x = box.min.x() + step / 2; x < box.max.x(); x += step) {
            Vec2 p(x, y);
            if (!point_in_polygon(p, polygon)) continue;
            // A rectangle's clearance ties along its midline: the slight pull to the middle of
            // the bounding box picks the visual centre among equals.
            scored.push_back({distance_to_boundary(p, polygon) - 0.05 * (p - middle).norm(), p});
        }
    }
    std::stable_sort(scored.begin(), scored.end(),
                     [](const auto& l, const auto& r) { return l.first > r.first; });
    std::vector<Vec2> out;
    out.reserve(scored.size());
    for (const auto& s : scored) out.push_back(s.second);
    return out;
}

class LevelLayouter {
public:
    LevelLayouter(const model::Level& level, const RenderOptions& options,
                  const TextMeasure& measure, std::string empty_note)
        : level_(level), options_(options), measure_(measure), empty_note_(std::move(empty_note)) {}

    LevelLayout run();

private:
    void collect_walls();  // and the openings on them
    void build_shapes();
    bool faces_room(const PlanWall& wall, int side) const;
    int preferred_side(const PlanWall& wall) const;
    bool inside_any_room(const Vec2& p) const;
    bool place_dimension(const Vec2& from, const Vec2& to, const Vec2& page_normal_a,
                         double base_offset, int first_row, int rows, bool overall);
    void place_wall_dimensions(bool exterior);
    void place_overall_dimensions();
    void place_room_labels();
    void finish_page();

    const model::Level& level_;
    const RenderOptions& options_;
    const TextMeasure& measure_;
    std::string empty_note_;
    LevelLayout out_;
    PageTransform transform_;
    std::vector<PlanWall> walls_;
    std::vector<PlanOpening> openings_;
    Occupancy solid_;      // walls and door swings
    Occupancy text_;       // placed labels and dimension values
    LineOccupancy lines_;  // dimension lines
    Vec2 centroid_ = Vec2::Zero();
};

void LevelLayouter::collect_walls() {
    model::LevelOutlines outlines = model::wall_outlines(level_, options_.default_wall_thickness_m);
    for (std::size_t k : outlines.unplaced_openings) {
        log::warn(log::str("render: opening ", level_.openings[k].id, " is on no wall; not drawn"));
    }
    for (const auto& o : outlines.openings) {
        openings_.push_back({level_.openings[o.opening].type, o.outline, o.s0, o.s1});
    }
    walls_ = std::move(outlines.walls);
}

bool LevelLayouter::inside_any_room(const Vec2& p) const {
    for (const auto& room : level_.rooms) {
        if (point_in_polygon(p, room.polygon)) return true;
    }
    return false;
}

bool LevelLayouter::faces_room(const PlanWall& wall, int side) const {
    return model::wall_side_faces(wall, side, [this](const Vec2& p) { return inside_any_room(p); });
}

// +1 when the wall's left side (n) faces out of the rooms, -1 for its right side.
int LevelLayouter::preferred_side(const PlanWall& wall) const {
    bool left_in = faces_room(wall, 1);
    bool right_in = faces_room(wall, -1);
    if (left_in != right_in) return left_in ? -1 : 1;
    Vec2 mid = 0.5 * (wall.a + wall.b);
    return (mid - centroid_).dot(wall.n) >= 0 ? 1 : -1;
}

void LevelLayouter::build_shapes() {
    const PageTransform& t = transform_;
    auto page = [&](const Vec2& p) { return t.to_page(p); };
    for (const auto& w : walls_) {
        double cursor = -w.extend_a;
        auto emit = [&](double s0, double s1) {
            if (s1 - s0 < 1e-4) return;
            Vec2 p0 = w.a + w.u * s0, p1 = w.a + w.u * s1, h = w.n * (w.thickness / 2);
            out_.walls.push_back(
                {{page(p0 - h), page(p1 - h), page(p1 + h), page(p0 + h)}, w.assumed});
        };
        for (const auto& gap : w.gaps) {
            emit(cursor, gap.first);
            cursor = std::max(cursor, gap.second);
        }
        emit(cursor, w.length + w.extend_b);
    }
    for (const auto& w : out_.walls) solid_.add(w.outline);

    for (const auto& o : openings_) {
        const PlanWall& w = walls_[o.wall];
        Vec2 mid = w.a + w.u * (0.5 * (o.s0 + o.s1));
        double probe = w.thickness / 2 + 0.3;
        // Doors swing into a room; between two rooms (or none) the left side is as good.
        double side =
            inside_any_room(mid + w.n * probe) || !inside_any_room(mid - w.n * probe) ? 1.0 : -1.0;
        Vec2 n = w.n * side;
        Vec2 h = n * (w.thickness / 2);
        Vec2 pa = w.a + w.u * o.s0, pb = w.a + w.u * o.s1;
        OpeningShape shape;
        shape.type = o.type;
        shape.jamb_a_in = page(pa + h);
        shape.jamb_a_out = page(pa - h);
        shape.jamb_b_in = page(pb + h);
        shape.jamb_b_out = page(pb - h);
        shape.footprint = {shape.jamb_a_in, shape.jamb_b_in, shape.jamb_b_out, shape.jamb_a_out};
        if (o.type == model::OpeningType::kDoor) {
            double width = o.s1 - o.s0;
            Vec2 hinge = pa + h;
            shape.hinge = page(hinge);
            shape.leaf_end = page(hinge + n * width);
            constexpr int kArcSteps = 24;
            for (int i = 0; i <= kArcSteps; ++i) {
                double phi = kPi / 2 * i / kArcSteps;
                shape.swing_arc.push_back(
                    page(hinge + width * (std::cos(phi) * n + std::sin(phi) * w.u)));
            }
            shape.footprint = {page(pa - h), page(pb - h), page(pb + h + n * width),
                               page(hinge + n * width)};
            solid_.add(shape.footprint);
        }
        out_.openings.push_back(std::move(shape));
    }

    int colour = 0;
    for (const auto& room : level_.rooms) {
        if (room.polygon.size() < 3) continue;
        RoomShape shape;
        shape.id = room.id;
        shape.colour = colour++;
        for (const auto& p : room.polygon) shape.polygon.push_back(page(p));
        out_.rooms.push_back(std::move(shape));
    }
}

bool LevelLayouter::place_dimension(const Vec2& from, const Vec2& to, const Vec2& normal,
                                    double base_offset, int first_row, int rows, bool overall) {
    double value = (to - from).norm();
    Vec2 pa = transform_.to_page(from), pb = transform_.to_page(to);
    Vec2 along = pb - pa;
    double length = along.norm();
    if (!(length > 0)) return false;
    along /= length;
    Vec2 pn = page_vector(normal).normalized();
    TextBlock text =
        make_block({{format_length(value, options_.units), options_.text_pt, false}}, measure_);
    text.angle = readable_angle(along);
    std::vector<double> shifts{0};
    if (length > 2.2 * text.width) shifts = {0, -0.25, 0.25};
    for (int row = first_row; row < first_row + rows; ++row) {
        double offset = base_offset + kDimFirstRowPt + row * kDimRowPt;
        Vec2 la = pa + pn * offset, lb = pb + pn * offset;
        Polygon line = segment_rect(la, lb, 0.5);
        if (lines_.hits(la, lb) || text_.hits(line)) continue;
        for (double shift : shifts) {
            text.center = 0.5 * (la + lb) + along * (shift * length) + pn * (1.5 + text.height / 2);
            Polygon box = padded_box(text);
            if (solid_.hits(box) || text_.hits(box) || lines_.hits(box)) continue;
            DimensionShape dim;
            dim.from = pa + pn * (base_offset + 2);
            dim.to = pb + pn * (base_offset + 2);
            dim.line_from = la;
            dim.line_to = lb;
            dim.value_m = value;
            dim.overall = overall;
            dim.text = text;
            text_.add(box);
            lines_.add(la, lb);
            out_.dimensions.push_back(std::move(dim));
            return true;
        }
    }
    return false;
}

void LevelLayouter::place_wall_dimensions(bool exterior) {
    // Inside rooms the short walls go first: a long wall's dimension line spans more of the
    // room and has more places to go.
    std::vector<std::size_t> order(walls_.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    if (!exterior) {
        std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
            return walls_[a].length < walls_[b].length;
        });
    }
    for (std::size_t i : order) {
        const PlanWall& w = walls_[i];
        bool is_exterior = !faces_room(w, 1) || !faces_room(w, -1);
        if (is_exterior != exterior) continue;
        int side = preferred_side(w);
        double base = w.thickness / 2 * transform_.points_per_metre;
        bool placed = false;
        for (int s : {side, -side}) {
            if (place_dimension(w.a, w.b, w.n * s, base, 0, 3, false)) {
                placed = true;
                break;
            }
        }
        if (!placed) {
            out_.dropped.push_back("wall dimension " + format_length(w.length, "m") + " m");
            log::warn(log::str("render: no free place for the length of a ",
                               format_length(w.length, "m"), " m wall; left out"));
        }
    }
}

void LevelLayouter::place_overall_dimensions() {
    // The building's own axes: the longest wall's direction (or, in a plan of rooms only, the
    // longest room edge), folded into [0°, 90°).
    Vec2 direction = Vec2::Zero();
    for (const auto& w : walls_) {
        if (w.length > direction.norm()) direction = w.u * w.length;
    }
    for (const auto& room : level_.rooms) {
        for (std::size_t i = 0; walls_.empty() && i < room.polygon.size(); ++i) {
            Vec2 edge = room.polygon[(i + 1) % room.polygon.size()] - room.polygon[i];
            if (edge.norm() > direction.norm()) direction = edge;
        }
    }
    if (!(direction.norm() > 0)) return;
    double theta = std::fmod(std::atan2(direction.y(), direction.x()) + 2 * kPi, kPi / 2);
    Vec2 uu(std::cos(theta), std::sin(theta)), vv(-uu.y(), uu.x());
    double u_lo = 1e300, u_hi = -1e300, v_lo = 1e300, v_hi = -1e300, half_t = 0;
    auto add = [&](const Vec2& p) {
        u_lo = std::min(u_lo, p.dot(uu));
        u_hi = std::max(u_hi, p.dot(uu));
        v_lo = std::min(v_lo, p.dot(vv));
        v_hi = std::max(v_hi, p.dot(vv));
    };
    for (const auto& w : walls_) {
        add(w.a);
        add(w.b);
        half_t = std::max(half_t, w.thickness / 2);
    }
    if (walls_.empty()) {
        for (const auto& room : level_.rooms) {
            for (const auto& p : room.polygon) add(p);
        }
    }
    double base = half_t * transform_.points_per_metre;
    Vec2 bottom_a = uu * u_lo + vv * v_lo, bottom_b = uu * u_hi + vv * v_lo;
    Vec2 top_a = uu * u_lo + vv * v_hi, top_b = uu * u_hi + vv * v_hi;
    Vec2 left_a = uu * u_lo + vv * v_lo, left_b = uu * u_lo + vv * v_hi;
    Vec2 right_a = uu * u_hi + vv * v_lo, right_b = uu * u_hi + vv * v_hi;
    if (u_hi - u_lo > 1e-3 && !place_dimension(bottom_a, bottom_b, -vv, base, 3, 3, true) &&
        !place_dimension(top_a, top_b, vv, base, 3, 3, true)) {
        out_.dropped.push_back("overall width");
    }
    if (v_hi - v_lo > 1e-3 && !place_dimension(left_a, left_b, -uu, base, 3, 3, true) &&
        !place_dimension(right_a, right_b, uu, base, 3, 3, true)) {
        out_.dropped.push_back("overall depth");
    }
}

void LevelLayouter::place_room_labels() {
    std::size_t shape_index = 0;
    for (const auto& room : level_.rooms) {
        if (room.polygon.size() < 3) continue;
        const Polygon& polygon = out_.rooms[shape_index++].polygon;
        std::vector<Vec2> candidates = label_candidates(polygon);
        std::vector<double> sizes{options_.text_pt};
        if (options_.min_text_pt < options_.text_pt) sizes.push_back(options_.min_text_pt);
        std::vector<TextLine> full = room_lines(room, options_, options_.text_pt);
        bool placed = false;
        for (std::size_t count = full.size(); count >= 1 && !placed; --count) {
            for (double size : sizes) {
                auto lines = room_lines(room, options_, size);
                lines.resize(count);
                TextBlock block = make_block(lines, measure_);
                for (const auto& c : candidates) {
                    block.center = c;
                    Polygon box = padded_box(block);
                    if (!convex_inside(box, polygon) || solid_.hits(box) || text_.hits(box) ||
                        lines_.hits(box)) {
                        continue;
                    }
                    text_.add(box);
                    out_.room_labels.push_back(block);
                    placed = true;
                    if (count < full.size() || size < options_.text_pt) {
                        log::verbose(
                            log::str("render: room ", room_name(room), " label shortened to fit"));
                    }
                    break;
                }
                if (placed) break;
            }
        }
        if (!placed) {
            out_.dropped.push_back("room " + room_name(room));
            log::warn(log::str("render: room ", room_name(room),
                               " is too small for its label; left out"));
        }
    }
}

void LevelLayouter::finish_page() {
    const double margin = options_.margin_mm * kPointsPerMm;
    Box drawing;
    for (const auto& w : out_.walls) drawing.add(w.outline);
    for (const auto& r : out_.rooms) drawing.add(r.polygon);
    for (const auto& o : out_.openings) {
        drawing.add(o.footprint);
        drawing.add(o.swing_arc);
    }
    for (const auto& l : out_.room_labels) drawing.add(l.box());
    for (const auto& d : out_.dimensions) {
        drawing.add(d.text.box());
        drawing.add(d.line_from);
        drawing.add(d.line_to);
    }
    if (drawing.empty()) {
        out_.note = make_block({{empty_note_, 11, false}}, measure_);
        out_.note.center = Vec2(out_.note.width / 2 + 20, 60);
        drawing.add(Vec2(0, 0));
        drawing.add(Vec2(out_.note.width + 40, 120));
    }
    out_.heading = make_block({{out_.title, options_.text_pt + 5, true}}, measure_);

    double ppm = out_.points_per_metre;
    double bar_m = 1;
    for (double decade = 1e-3; decade < 1e12; decade *= 10) {
        bool done = false;
        for (double mantissa : {1.0, 2.0, 5.0}) {
            if (decade * mantissa * ppm >= 70) {
                bar_m = decade * mantissa;
                done = true;
                break;
            }
        }
        if (done) break;
    }
    out_.scale_bar_metres = bar_m;
    double mantissa = bar_m / std::pow(10, std::floor(std::log10(bar_m) + 1e-9));
    out_.scale_bar_segments = mantissa < 1.5 ? 5 : (mantissa < 3 ? 4 : 5);

    std::string scale =
        log::str("Scale 1:", std::llround(out_.scale_denominator), " (PDF at 100 %)");
    out_.title_lines = {{out_.title, options_.text_pt + 1, true}, {scale, options_.text_pt, false}};
    out_.title_lines.push_back(
        {"Lengths in " + options_.units + ", areas in m\u00b2", options_.text_pt, false});
    if (level_.ceiling_z > level_.floor_z) {
        out_.title_lines.push_back({"Floor z " + format_length(level_.floor_z, options_.units) +
                                        units_suffix(options_.units) + ", ceiling z " +
                                        format_length(level_.ceiling_z, options_.units) +
                                        units_suffix(options_.units),
                                    options_.text_pt, false});
    }
    if (level_.walls.empty() == false) {
        int assumed = 0;
        for (const auto& w : walls_) assumed += w.assumed;
        if (assumed > 0) {
            out_.title_lines.push_back(
                {"Grey dashed walls: thickness assumed " +
                     format_length(options_.default_wall_thickness_m, options_.units) +
                     units_suffix(options_.units),
                 options_.text_pt, false});
        }
    }
    out_.title_lines.push_back({std::string("floorscan ") + kVersion, options_.text_pt, false});
    TextBlock title = make_block(out_.title_lines, measure_);
    out_.title_block_width = title.width + 16;
    double title_height = title.height + 12;
    double bar_width = bar_m * ppm + 40;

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
    out_.height = below + std::max(title_height, 40.0) + margin;
}

LevelLayout LevelLayouter::run() {
    out_.title = level_.name.empty() ? "Level" : level_.name;
    out_.units = options_.units;
    out_.text_pt = options_.text_pt;
    Box plan;
    for (const auto& w : level_.walls) {
        plan.add(w.start);
        plan.add(w.end);
    }
    for (const auto& r : level_.rooms) plan.add(r.polygon);
    if (plan.empty()) {
        out_.scale_denominator = choose_scale(1, options_);
        out_.points_per_metre = kPointsPerMetreFullSize / out_.scale_denominator;
        finish_page();
        return out_;
    }
    centroid_ = 0.5 * (plan.min + plan.max);
    Vec2 extent = plan.max - plan.min;
    out_.scale_denominator = choose_scale(std::max(extent.x(), extent.y()), options_);
    out_.points_per_metre = kPointsPerMetreFullSize / out_.scale_denominator;
    transform_.points_per_metre = out_.points_per_metre;
    transform_.plan_min = plan.min;
    transform_.plan_max = plan.max;

    collect_walls();
    build_shapes();
    if (options_.show_dimensions) {
        place_overall_dimensions();
        place_wall_dimensions(true);
    }
    if (options_.show_room_labels) place_room_labels();
    if (options_.show_dimensions) place_wall_dimensions(false);
    finish_page();
    return out_;
}

}  // namespace

Polygon TextBlock::box() const {
    return oriented_rect(center, Vec2(std::cos(angle), std::sin(angle)), width, height);
}

LevelLayout layout_level(const model::Level& level, const RenderOptions& options,
                         const TextMeasure& measure, const std::string& empty_note) {
    return LevelLayouter(level, options, measure, empty_note).run();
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
    if (dropped > 0) {
        log::warn(log::str(
            "render: level ", level.name, ": ", dropped,
            " walls, rooms or openings with non-finite or out-of-range coordinates not drawn"));
    }
    return out;
}

std::string format_length(double metres, const std::string& units) {
    if (!std::isfinite(metres)) return "?";
    char buf[64];
    if (units == "cm") {
        std::snprintf(buf, sizeof buf, "%.0f", metres * 100);
    } else {
        std::snprintf(buf, sizeof buf, "%.2f", metres);
    }
    std::string s = buf;
    if (s == "-0" || s == "-0.00") s.erase(0, 1);
    return s;
}

std::string format_area(double square_metres) {
    if (!std::isfinite(square_metres)) return "? m\u00b2";
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.2f m\u00b2", square_metres);
    return buf;
}

std::string units_suffix(const std::string& units) { return units == "cm" ? " cm" : " m"; }

}  // namespace floorscan::render
