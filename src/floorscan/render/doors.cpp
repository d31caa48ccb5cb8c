// Door swings and the other openings of a level's drawing.

#include <algorithm>
#include <cmath>
#include <limits>

#include "floorscan/render/layouter.h"

namespace floorscan::render {

namespace {

constexpr int kArcSteps = 24;
// A swing may touch its own jambs and the wall faces it opens along; only overlaps deeper than
// this count (pt).
constexpr double kTouchPt = 0.25;
constexpr double kBlocked = 1000;     // a swing through a wall or another swing
constexpr double kOutside = 100;      // a swing that opens out of the building
constexpr double kOffRoomPoint = 10;  // per probe of the swept area outside every room

}  // namespace

OpeningShape LevelLayouter::door_shape(const model::OpeningOnWall& o, int side,
                                       bool hinge_at_s0) const {
    const model::WallOutline& w = outlines_.walls[o.outline];
    Vec2 n = w.n * side;
    Vec2 h = n * (w.thickness / 2);
    Vec2 pa = w.a + w.u * o.s0, pb = w.a + w.u * o.s1;
    OpeningShape shape;
    shape.type = level_.openings[o.opening].type;
    shape.opening = o.opening;
    shape.jamb_a_in = page(pa + h);
    shape.jamb_a_out = page(pa - h);
    shape.jamb_b_in = page(pb + h);
    shape.jamb_b_out = page(pb - h);
    if (shape.type != model::OpeningType::kDoor) return shape;
    const double width = o.s1 - o.s0;
    Vec2 hinge = (hinge_at_s0 ? pa : pb) + h;
    Vec2 towards = hinge_at_s0 ? w.u : Vec2(-w.u);  // from the hinge to the closing jamb
    shape.hinge = page(hinge);
    shape.leaf_end = page(hinge + n * width);
    shape.closed_end = page(hinge + towards * width);
    shape.swing.push_back(shape.hinge);
    for (int i = 0; i <= kArcSteps; ++i) {
        double phi = kPi / 2 * i / kArcSteps;
        Vec2 p = page(hinge + width * (std::cos(phi) * n + std::sin(phi) * towards));
        shape.swing_arc.push_back(p);
        shape.swing.push_back(p);
    }
    return shape;
}

// Lower is better: a swing must keep off walls, should open into a room (not out of the
// building) and cover as little outside the rooms as possible; the last term prefers the hinge
// nearer the wall's end, so the open leaf rests by the corner.
double LevelLayouter::door_cost(const model::OpeningOnWall& o, const OpeningShape& shape) const {
    const model::WallOutline& w = outlines_.walls[o.outline];
    double cost = 0;
    for (const auto& piece : out_.walls) {
        if (convex_overlap_depth(piece.outline, shape.swing) > kTouchPt) cost += kBlocked;
    }
    Vec2 hinge = transform_.to_drawing(shape.hinge);
    Vec2 open = transform_.to_drawing(shape.leaf_end) - hinge;
    Vec2 closed = transform_.to_drawing(shape.closed_end) - hinge;
    Vec2 n = open.normalized();
    Vec2 back = hinge - n * (w.thickness + 0.3);
    if (!inside_any_room(hinge + n * 0.3)) {
        // Out of every room; where neither side is a room, into the building, not out of it.
        bool other_side_room = inside_any_room(back);
        cost += other_side_room || n.dot(centroid_ - hinge) < 0 ? kOutside : kOffRoomPoint;
    }
    for (double r : {0.5, 0.9}) {
        for (double phi : {0.2, 0.8, 1.4}) {
            Vec2 p = hinge + r * (std::cos(phi) * open + std::sin(phi) * closed);
            if (!inside_any_room(p)) cost += kOffRoomPoint;
        }
    }
    double s_hinge = (hinge - w.a).dot(w.u);
    cost += 0.1 * std::min(std::abs(s_hinge), std::abs(w.length - s_hinge)) / w.length;
    return cost;
}

void LevelLayouter::place_doors() {
    struct Door {
        std::size_t index;  // into outlines_.openings
        std::vector<std::pair<double, OpeningShape>> ways;
        int good = 0;  // ways free of walls that open into a room
    };
    std::vector<Door> doors;
    for (std::size_t k = 0; k < outlines_.openings.size(); ++k) {
        const auto& o = outlines_.openings[k];
        if (level_.openings[o.opening].type != model::OpeningType::kDoor) continue;
        Door door{k, {}, 0};
        for (int side : {1, -1}) {
            for (bool at_s0 : {true, false}) {
                OpeningShape shape = door_shape(o, side, at_s0);
                double cost = door_cost(o, shape);
                door.good += cost < kOutside;
                door.ways.push_back({cost, std::move(shape)});
            }
        }
        doors.push_back(std::move(door));
    }
    // The door with the fewest good ways chooses first; each then keeps off the swings placed.
    std::stable_sort(doors.begin(), doors.end(),
                     [](const Door& a, const Door& b) { return a.good < b.good; });
    std::vector<Polygon> swings;
    for (auto& door : doors) {
        double best = std::numeric_limits<double>::infinity();
        std::size_t pick = 0;
        for (std::size_t i = 0; i < door.ways.size(); ++i) {
            double cost = door.ways[i].first;
            for (const auto& s : swings) {
                if (convex_overlap_depth(s, door.ways[i].second.swing) > kTouchPt) cost += kBlocked;
            }
            if (cost < best) best = cost, pick = i;
        }
        OpeningShape& shape = door.ways[pick].second;
        swings.push_back(shape.swing);
        solid_.add(shape.swing);
        out_.openings.push_back(std::move(shape));
    }
}

void LevelLayouter::place_other_openings() {
    for (const auto& o : outlines_.openings) {
        if (level_.openings[o.opening].type == model::OpeningType::kDoor) continue;
        OpeningShape shape = door_shape(o, 1, true);
        solid_.add({shape.jamb_a_in, shape.jamb_b_in, shape.jamb_b_out, shape.jamb_a_out});
        out_.openings.push_back(std::move(shape));
    }
    // Openings in the order of the level's list, whatever order the doors chose in.
    std::stable_sort(
        out_.openings.begin(), out_.openings.end(),
        [](const OpeningShape& a, const OpeningShape& b) { return a.opening < b.opening; });
}

}  // namespace floorscan::render
