#include "floorscan/render/drawing_check.h"

#include <cmath>

#include "floorscan/core/log.h"
#include "floorscan/render/occupancy.h"

namespace floorscan::render {

namespace {

struct Item {
    std::string name;
    Polygon shape;
    int chain = -1;  // dimension lines of one chain may meet at their ticks
};

bool collide(const Item& a, const Item& b) {
    return convex_overlap_depth(a.shape, b.shape) > kCheckTolerancePt;
}

void pairwise(const std::vector<Item>& items, DrawingCheck& out) {
    for (std::size_t i = 0; i < items.size(); ++i) {
        for (std::size_t j = i + 1; j < items.size(); ++j) {
            if (items[i].chain >= 0 && items[i].chain == items[j].chain) continue;
            if (collide(items[i], items[j])) {
                out.collisions.push_back(items[i].name + " / " + items[j].name);
            }
        }
    }
}

void across(const std::vector<Item>& a, const std::vector<Item>& b, DrawingCheck& out) {
    for (const auto& x : a) {
        for (const auto& y : b) {
            if (collide(x, y)) out.collisions.push_back(x.name + " / " + y.name);
        }
    }
}

std::string text_of(const TextBlock& t) { return t.lines.empty() ? "" : t.lines[0].text; }

// A segment that crosses a room's boundary, or lies inside a room.
bool enters(const Segment& s, const Polygon& room) {
    for (std::size_t i = 0, n = room.size(); i < n; ++i) {
        if (segments_cross(s.a, s.b, room[i], room[(i + 1) % n])) return true;
    }
    return point_in_polygon(0.5 * (s.a + s.b), room);
}

// Extension lines may run along a wall's face (continuing it) but not into a wall or swing.
void check_extensions(const LevelLayout& l, const std::vector<Item>& solids, DrawingCheck& out) {
    for (const auto& d : l.dimensions) {
        for (const auto& e : extension_lines(d)) {
            for (const auto& s : solids) {
                if (segment_enters(e.a, e.b, s.shape, kCheckTolerancePt)) {
                    out.collisions.push_back("extension line " + text_of(d.text) + " / " + s.name);
                }
            }
        }
    }
}

void check_rooms(const LevelLayout& l, DrawingCheck& out) {
    for (std::size_t i = 0; i < l.room_labels.size(); ++i) {
        const Polygon& room = l.rooms[l.label_room[i]].polygon;
        if (!convex_inside(l.room_labels[i].box(), room)) {
            out.collisions.push_back("label " + text_of(l.room_labels[i]) + " / outside its room");
        }
    }
    for (const auto& d : l.dimensions) {
        Segment line{d.line_from, d.line_to};
        std::string name = "dimension line " + text_of(d.text);
        if (d.kind == DimensionKind::kInterior) {
            Vec2 u = (line.b - line.a).normalized();
            bool inside = false;
            for (const auto& r : l.rooms) {
                inside = inside || convex_inside(line_rect(line.a + u, line.b - u, 0.2), r.polygon);
            }
            if (!inside) out.collisions.push_back(name + " / through a room");
            continue;
        }
        for (const auto& r : l.rooms) {
            if (enters(line, r.polygon)) {
                out.collisions.push_back(name + " / through a room");
                break;
            }
        }
    }
}

}  // namespace

DrawingCheck check_drawing(const LevelLayout& l) {
    DrawingCheck out;
    std::vector<Item> texts, lines, extensions, swings, walls;
    for (const auto& t : l.room_labels) texts.push_back({"label " + text_of(t), t.box()});
    for (const auto& d : l.dimensions) {
        std::string value = text_of(d.text);
        texts.push_back({"dimension " + value, d.text.box()});
        Segment s = dimension_line(d);
        lines.push_back({"dimension line " + value, line_rect(s.a, s.b, 0.2), d.chain});
        for (const auto& e : extension_lines(d)) {
            extensions.push_back({"extension line " + value, line_rect(e.a, e.b, 0.15)});
        }
    }
    for (const auto& o : l.openings) {
        if (!o.swing.empty()) swings.push_back({"door swing", o.swing});
    }
    for (const auto& w : l.walls) walls.push_back({"wall", w.outline});
    out.texts = texts.size();
    out.dimensions = l.dimensions.size();
    out.swings = swings.size();
    out.walls = walls.size();

    pairwise(texts, out);
    across(texts, walls, out);
    across(texts, swings, out);
    across(texts, lines, out);
    across(texts, extensions, out);
    pairwise(lines, out);
    across(lines, walls, out);
    across(lines, swings, out);
    std::vector<Item> solids = walls;
    solids.insert(solids.end(), swings.begin(), swings.end());
    check_extensions(l, solids, out);
    pairwise(swings, out);
    across(swings, walls, out);
    check_rooms(l, out);
    return out;
}

}  // namespace floorscan::render
