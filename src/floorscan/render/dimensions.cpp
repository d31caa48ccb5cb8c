// Dimensions as drafters draw them: per side of the building a chain (corners and openings) and,
// beyond it, the overall extent, outside the walls; oblique exterior walls dimensioned along
// themselves; inside rooms only the sides the room label does not already give, where they fit.
// One dimension per distinct span: no two whose ends agree within 5 cm.

#include <algorithm>
#include <cmath>

#include "floorscan/core/log.h"
#include "floorscan/render/layouter.h"

namespace floorscan::render {

namespace {

constexpr double kFirstRowPt = 14;       // outermost wall face to the first dimension line
constexpr double kRowPt = 16;            // between stacked dimension lines
constexpr double kInteriorRowPt = 8;     // a room's side to its interior dimension line
constexpr double kExtensionGapPt = 2;    // extension lines start this far off the face
constexpr double kTextLiftPt = 1.5;      // dimension line to the near edge of its text
constexpr double kTextBeyondPt = 4;      // a text past a line's end keeps this far from it
constexpr double kSameSpanM = 0.05;      // spans whose ends agree within this are one span
constexpr double kMinInteriorM = 0.5;    // shorter room sides are not dimensioned
constexpr double kAxisCos = 0.94;        // within 20° of x or y
constexpr double kAlongWallSine = 0.17;  // a room side within 10° of a wall runs along it

}  // namespace

// The building's sides: bottom, left, top and right along its own axes (the page's, once the
// level is turned square to it).
std::vector<SideAxes> LevelLayouter::sides() const {
    Vec2 x(std::cos(axes_rad_), std::sin(axes_rad_)), y(-x.y(), x.x());
    return {{-y, x, 0}, {-x, y, 1}, {y, x, 0}, {x, y, 1}};
}

int LevelLayouter::axis_of(const Vec2& direction) const {
    Vec2 x(std::cos(axes_rad_), std::sin(axes_rad_)), y(-x.y(), x.x());
    if (std::abs(direction.dot(x)) >= kAxisCos) return 0;
    if (std::abs(direction.dot(y)) >= kAxisCos) return 1;
    return -1;
}

// A span's ends along the axis (of sides()) it runs along.
std::pair<double, double> LevelLayouter::along_axis(int axis, const Vec2& a, const Vec2& b) const {
    Vec2 x(std::cos(axes_rad_), std::sin(axes_rad_)), y(-x.y(), x.x());
    const Vec2& u = axis == 1 ? y : x;
    return {a.dot(u), b.dot(u)};
}

// `rows` candidate placements of a dimension of a to b, their lines parallel to it on `side`,
// the first `first_row_pt` off it and the others a row further each.
std::vector<DimensionRequest> LevelLayouter::offset_rows(const Vec2& a, const Vec2& b,
                                                         const Vec2& side, double first_row_pt,
                                                         int rows, DimensionKind kind) const {
    std::vector<DimensionRequest> out;
    for (int row = 0; row < rows; ++row) {
        DimensionRequest r;
        r.from = a;
        r.to = b;
        double offset = pt_to_m(first_row_pt + row * kRowPt);
        r.line_from = a + side * offset;
        r.line_to = b + side * offset;
        r.text_side = side;
        r.value_m = (b - a).norm();
        r.kind = kind;
        out.push_back(r);
    }
    return out;
}

bool LevelLayouter::span_is_new(int axis, double lo, double hi) const {
    if (lo > hi) std::swap(lo, hi);
    for (const auto& s : spans_) {
        if (s.axis == axis && std::abs(s.lo - lo) <= kSameSpanM &&
            std::abs(s.hi - hi) <= kSameSpanM)
            return false;
    }
    return true;
}

void LevelLayouter::add_span(int axis, double lo, double hi) {
    if (lo > hi) std::swap(lo, hi);
    spans_.push_back({axis, lo, hi});
}

DimensionShape LevelLayouter::shape_of(const DimensionRequest& r) const {
    DimensionShape d;
    d.kind = r.kind;
    d.value_m = r.value_m;
    d.overshoot = r.inside == nullptr;
    Vec2 out = r.line_from - r.from;
    out = out.norm() > 0 ? Vec2(out.normalized()) : r.text_side;
    Vec2 gap = out * pt_to_m(kExtensionGapPt);
    d.measured_from = page(r.from);
    d.measured_to = page(r.to);
    d.from = page(r.from + gap);
    d.to = page(r.to + gap);
    d.line_from = page(r.line_from);
    d.line_to = page(r.line_to);
    d.text =
        make_block({{format_length(r.value_m, options_.units), options_.text_pt, false}}, measure_);
    d.text.angle = readable_angle(d.line_to - d.line_from);
    return d;
}

std::vector<TextBlock> LevelLayouter::text_candidates(const DimensionRequest& r,
                                                      const DimensionShape& d) const {
    Vec2 along = d.line_to - d.line_from;
    double length = along.norm();
    along /= length;
    Vec2 side = page(r.line_from + r.text_side) - page(r.line_from);
    side.normalize();
    Vec2 lift = side * (kTextLiftPt + d.text.height / 2);
    Vec2 middle = 0.5 * (d.line_from + d.line_to);
    std::vector<Vec2> centres{middle + lift};
    double beyond = d.text.width / 2 + kTextBeyondPt + kDimensionOvershootPt;
    if (r.text_beyond_from) centres.push_back(d.line_from - along * beyond + lift);
    if (r.text_beyond_to) centres.push_back(d.line_to + along * beyond + lift);
    // A span too short for its value may have it one text line further out, when free.
    if (r.kind == DimensionKind::kChain)
        centres.push_back(middle + lift + side * (d.text.height + 1));
    std::vector<TextBlock> out;
    for (const auto& c : centres) {
        TextBlock t = d.text;
        t.center = c;
        out.push_back(t);
    }
    return out;
}

// The dimension line may cross no wall, swing, text or other line, and runs inside `inside`
// when given; its extension lines keep off walls, swings and texts.
bool LevelLayouter::line_is_free(const DimensionShape& d, const Polygon* inside) const {
    Segment line = dimension_line(d);
    Polygon rect = line_rect(line.a, line.b);
    if (solid_.hits(rect) || text_.hits(rect) || lines_.hits(rect)) return false;
    if (inside) {
        // Inside a room the line reaches the room's corners: its ends may touch the sides.
        Vec2 u = (line.b - line.a).normalized();
        if (!convex_inside(line_rect(line.a + u, line.b - u), *inside)) return false;
    }
    // An extension line may run along a wall's face (it continues the face), not into it.
    for (const auto& e : extension_lines(d)) {
        if (solid_.entered_by(e.a, e.b) || text_.hits(line_rect(e.a, e.b, 0.3))) {
            return false;
        }
    }
    return true;
}

void LevelLayouter::commit(DimensionShape shape, int chain) {
    shape.chain = chain;
    text_.add(padded_box(shape.text));
    Segment line = dimension_line(shape);
    lines_.add(line.a, line.b);
    for (const auto& e : extension_lines(shape)) lines_.add(e.a, e.b);
    out_.dimensions.push_back(std::move(shape));
}

// One dimension on the first free row of `rows`, its text beside the line (or past its ends).
bool LevelLayouter::place_single(const std::vector<DimensionRequest>& rows) {
    for (const auto& r : rows) {
        DimensionShape d = shape_of(r);
        if (!((d.line_to - d.line_from).norm() > 0) || !line_is_free(d, r.inside)) continue;
        for (const auto& t : text_candidates(r, d)) {
            Polygon box = padded_box(t);
            if (solid_.hits(box) || text_.hits(box) || lines_.hits(box)) continue;
            if (r.inside && !convex_inside(box, *r.inside)) continue;
            d.text = t;
            commit(std::move(d), next_chain_++);
            return true;
        }
    }
    return false;
}

// Span i of a chain on the line at `depth`: its text may go past an end of the chain.
DimensionRequest LevelLayouter::chain_request(const SideAxes& side, double depth,
                                              const ChainSpans& spans, std::size_t i,
                                              DimensionKind kind) const {
    const auto& s = spans[i];
    DimensionRequest r;
    r.from = s.first.at;
    r.to = s.second.at;
    r.line_from = side.along * s.first.along + side.outward * depth;
    r.line_to = side.along * s.second.along + side.outward * depth;
    r.text_side = side.outward;
    r.value_m = s.second.along - s.first.along;
    r.kind = kind;
    r.text_beyond_from = i == 0 || spans[i - 1].second.along != s.first.along;
    r.text_beyond_to = i + 1 == spans.size() || spans[i + 1].first.along != s.second.along;
    return r;
}

// Span i is too short for its value: it merges with its shorter neighbour in the chain (or,
// alone, is left out).
void LevelLayouter::merge_span(ChainSpans& spans, std::size_t i) {
    bool left = i > 0 && spans[i - 1].second.along == spans[i].first.along;
    bool right = i + 1 < spans.size() && spans[i + 1].first.along == spans[i].second.along;
    auto length = [&](std::size_t k) { return spans[k].second.along - spans[k].first.along; };
    if (left && (!right || length(i - 1) <= length(i + 1))) {
        spans[i - 1].second = spans[i].second;
    } else if (right) {
        spans[i + 1].first = spans[i].first;
    } else {
        out_.dropped.push_back("dimension " + format_length(length(i), "m") + " m");
    }
    spans.erase(spans.begin() + static_cast<long>(i));
}

// The chain's shapes on the line at `depth` with their texts placed, keeping off the chain's
// extension lines and each other (not off its own line); false, with one span merged, when a
// text found no place.
bool LevelLayouter::chain_shapes(const SideAxes& side, double depth, ChainSpans& spans,
                                 DimensionKind kind, std::vector<DimensionShape>& shapes) {
    Occupancy local;
    shapes.clear();
    for (std::size_t i = 0; i < spans.size(); ++i) {
        shapes.push_back(shape_of(chain_request(side, depth, spans, i, kind)));
        for (const auto& e : extension_lines(shapes.back())) local.add(line_rect(e.a, e.b, 1.5));
    }
    for (std::size_t i = 0; i < spans.size(); ++i) {
        bool placed = false;
        auto candidates = text_candidates(chain_request(side, depth, spans, i, kind), shapes[i]);
        for (const auto& t : candidates) {
            Polygon box = padded_box(t);
            if (solid_.hits(box) || text_.hits(box) || lines_.hits(box) || local.hits(box)) {
                continue;
            }
            shapes[i].text = t;
            local.add(box);
            placed = true;
            break;
        }
        if (!placed) {
            merge_span(spans, i);
            return false;
        }
    }
    return true;
}

int LevelLayouter::place_chain(const SideAxes& side, ChainSpans spans, DimensionKind kind,
                               int first_row, int rows) {
    const double base = outermost_depth(side);
    for (int row = first_row; row < first_row + rows && !spans.empty(); ++row) {
        const double depth = base + pt_to_m(kFirstRowPt + row * kRowPt);
        bool free = true;
        for (std::size_t i = 0; i < spans.size() && free; ++i) {
            free = line_is_free(shape_of(chain_request(side, depth, spans, i, kind)), nullptr);
        }
        if (!free) continue;
        std::vector<DimensionShape> shapes;
        while (!spans.empty() && !chain_shapes(side, depth, spans, kind, shapes)) {
        }
        if (spans.empty()) return -1;
        const int chain = next_chain_++;
        for (std::size_t i = 0; i < shapes.size(); ++i) {
            add_span(side.axis, spans[i].first.along, spans[i].second.along);
            commit(std::move(shapes[i]), chain);
        }
        return row;
    }
    return -1;
}

void LevelLayouter::place_exterior_dimensions() {
    for (const SideAxes& side : sides()) {
        ChainSpans overall = overall_span(side);
        std::vector<ChainPoint> points = chain_points(side);
        ChainSpans chain;
        for (std::size_t i = 0; i + 1 < points.size(); ++i) {
            if (span_is_new(side.axis, points[i].along, points[i + 1].along)) {
                chain.push_back({points[i], points[i + 1]});
            }
        }
        // A chain of one span that is the overall extent is the overall dimension itself.
        bool overall_new = !overall.empty() &&
                           span_is_new(side.axis, overall[0].first.along, overall[0].second.along);
        if (chain.size() == 1 && !overall.empty() &&
            std::abs(chain[0].first.along - overall[0].first.along) <= kSameSpanM &&
            std::abs(chain[0].second.along - overall[0].second.along) <= kSameSpanM) {
            chain.clear();
        }
        int row = chain.empty() ? -1 : place_chain(side, chain, DimensionKind::kChain, 0, 3);
        if (!chain.empty() && row < 0) {
            out_.dropped.push_back("dimension chain");
            log::warn("render: no free place for a dimension chain; left out");
        }
        if (overall_new && place_chain(side, overall, DimensionKind::kOverall, row + 1, 3) < 0) {
            out_.dropped.push_back("overall dimension");
            log::warn("render: no free place for an overall dimension; left out");
        }
    }
}

void LevelLayouter::place_oblique_wall_dimensions() {
    for (const auto& w : outlines_.walls) {
        if (axis_of(w.u) >= 0) continue;
        for (int s : {1, -1}) {
            if (faces_room(w, s) || !visible_from_outside(w, s)) continue;
            Vec2 d = w.n * s;
            Vec2 fa = w.a - w.u * w.extend_a + d * (w.thickness / 2);
            Vec2 fb = w.b + w.u * w.extend_b + d * (w.thickness / 2);
            auto rows = offset_rows(fa, fb, d, kFirstRowPt, 3, DimensionKind::kWall);
            if (!place_single(rows)) {
                out_.dropped.push_back("wall dimension " + format_length(rows[0].value_m, "m"));
            }
            break;
        }
    }
}

// A room's side along a wall gets a dimension inside the room when the label does not give it
// already (its width or length), it is no span dimensioned outside, and it fits.
void LevelLayouter::place_interior_dimensions() {
    for (std::size_t k = 0; k < out_.rooms.size(); ++k) {
        const model::Room& room = level_.rooms[out_.rooms[k].room];
        const auto& poly = room.polygon;
        for (std::size_t i = 0, n = poly.size(); i < n; ++i) {
            Vec2 a = poly[i], b = poly[(i + 1) % n];
            Vec2 e = b - a;
            double length = e.norm();
            if (length < kMinInteriorM) continue;
            if (std::abs(length - room.width_m) <= kSameSpanM ||
                std::abs(length - room.length_m) <= kSameSpanM) {
                continue;
            }
            Vec2 u = e / length;
            int axis = axis_of(u);
            bool along_wall = false;
            for (const auto& w : outlines_.walls) {
                along_wall =
                    along_wall ||
                    (std::abs(u.x() * w.u.y() - u.y() * w.u.x()) < kAlongWallSine &&
                     distance_to_segment(0.5 * (a + b), w.a, w.b) <= w.thickness / 2 + 0.1);
            }
            if (!along_wall) continue;
            auto [lo, hi] = along_axis(axis, a, b);
            if (axis >= 0 && !span_is_new(axis, lo, hi)) continue;
            Vec2 inward(-u.y(), u.x());  // the polygon is counter-clockwise
            auto rows = offset_rows(a, b, inward, kInteriorRowPt, 2, DimensionKind::kInterior);
            for (auto& r : rows) r.inside = &out_.rooms[k].polygon;
            if (place_single(rows) && axis >= 0) add_span(axis, lo, hi);
        }
    }
}

}  // namespace floorscan::render
