// Room labels: name, area, width × length and ceiling height at the room's visual centre.

#include <algorithm>
#include <cmath>

#include "floorscan/core/log.h"
#include "floorscan/render/layouter.h"

namespace floorscan::render {

namespace {

std::string room_name(const model::Room& room) { return room.name.empty() ? room.id : room.name; }

std::vector<TextLine> room_lines(const model::Room& room, const RenderOptions& options,
                                 double size) {
    std::vector<TextLine> lines;
    lines.push_back({room_name(room), size + 1, true});
    double area = room.area_m2 > 0 ? room.area_m2 : std::abs(model::polygon_area(room.polygon));
    lines.push_back({format_area(area), size});
    std::string suffix = units_suffix(options.units);
    if (room.width_m > 0 && room.length_m > 0) {
        lines.push_back({format_length(room.width_m, options.units) + " \u00d7 " +
                             format_length(room.length_m, options.units) + suffix,
                         size});
    }
    if (options.show_ceiling_height && room.ceiling_height_m > 0) {
        std::string text = "h " + format_length(room.ceiling_height_m, options.units) + suffix;
        if (room.ceiling_max_m - room.ceiling_min_m > 0.05 && room.ceiling_min_m > 0) {
            text += " (" + format_length(room.ceiling_min_m, options.units) + "\u2013" +
                    format_length(room.ceiling_max_m, options.units) + ")";
        }
        lines.push_back({text, size});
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

}  // namespace

void LevelLayouter::place_room_labels() {
    for (std::size_t shape_index = 0; shape_index < out_.rooms.size(); ++shape_index) {
        const model::Room& room = level_.rooms[out_.rooms[shape_index].room];
        const Polygon& polygon = out_.rooms[shape_index].polygon;
        std::vector<Vec2> candidates = label_candidates(polygon);
        std::vector<double> sizes{options_.text_pt};
        if (options_.min_text_pt < options_.text_pt) sizes.push_back(options_.min_text_pt);
        const std::size_t full = room_lines(room, options_, options_.text_pt).size();
        bool placed = false;
        // A label that does not fit drops its lines from the end, then shrinks.
        for (std::size_t count = full; count >= 1 && !placed; --count) {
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
                    out_.label_room.push_back(shape_index);
                    placed = true;
                    if (count < full || size < options_.text_pt) {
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

}  // namespace floorscan::render
