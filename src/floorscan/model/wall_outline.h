#pragma once

#include <cmath>
#include <cstddef>
#include <functional>
#include <optional>
#include <utility>
#include <vector>

#include "floorscan/model/floor_plan.h"

namespace floorscan::model {

// Ends closer than this meet; the same tolerance decides whether an end touches another wall.
constexpr double kWallJunctionToleranceM = 0.03;
// Walls turning by less than 15 degrees count as straight on (sine of the angle between them).
constexpr double kStraightOnSine = 0.26;

// Coordinates beyond 10 000 km are no building: treated like NaN, they would only collapse the
// drawing scale (and overflow a page or a CAD extent) for everything else.
constexpr double kMaxDrawableCoordinateM = 1e7;
inline bool drawable(const Vec2& p) {
    return std::isfinite(p.x()) && std::isfinite(p.y()) &&
           std::abs(p.x()) <= kMaxDrawableCoordinateM && std::abs(p.y()) <= kMaxDrawableCoordinateM;
}

// A wall as the plan views draw it (the PNG/SVG/PDF renderer and the DXF writer share it).
struct WallOutline {
    std::size_t wall = 0;   // index into Level::walls
    Vec2 a = Vec2::Zero();  // centre line from a to b, plan frame
    Vec2 b = Vec2::Zero();
    Vec2 u = Vec2::UnitX();  // along the wall
    Vec2 n = Vec2::UnitY();  // u turned left
    double length = 0;       // m
    double thickness = 0;    // m: measured, or the default thickness when `assumed`
    bool assumed = false;
    // Walls meet at their centre lines; an end that touches another wall reaches on by half of
    // that wall's thickness (m), which fills the corner square and makes tees flush.
    double extend_a = 0;
    double extend_b = 0;
    std::vector<std::pair<double, double>> gaps;  // openings, m along u from a, sorted
    // Where exactly two walls end at one point and turn by a clear angle, the outlines meet on
    // the mitre line instead: the corners of this end on the -n and the +n face.
    std::optional<std::pair<Vec2, Vec2>> mitre_a, mitre_b;
};

// One solid piece of a wall between openings, as drawn: a convex quadrilateral in the level's
// frame, corners start -n, end -n, end +n, start +n.
struct WallPiece {
    std::size_t outline = 0;  // index into LevelOutlines::walls
    std::vector<Vec2> polygon;
    bool assumed = false;
};

struct OpeningOnWall {
    std::size_t opening = 0;  // index into Level::openings
    std::size_t outline = 0;  // index into LevelOutlines::walls
    double s0 = 0;            // m along the wall from its `a`
    double s1 = 0;
};

struct LevelOutlines {
    std::vector<WallOutline> walls;
    std::vector<OpeningOnWall> openings;
    std::vector<std::size_t> unplaced_openings;  // on no wall: neither by id nor within 0.5 m
    std::size_t dropped_walls = 0;               // not drawable or of zero length
    std::size_t dropped_openings = 0;            // centre not drawable, or no width
};

// Outlines of a level's walls with their junction extensions, and each opening on its wall (by
// the opening's wall id, else the nearest wall within 0.5 m), clamped to the wall's length.
LevelOutlines wall_outlines(const Level& level, double default_thickness_m);

// The solid pieces of every wall between its openings, mitred at L corners and lengthened at
// tees, so that outlines meet without overlapping (the drawings and plan.dxf share them).
std::vector<WallPiece> wall_pieces(const LevelOutlines& outlines);

// Whether the wall's left (side = +1) or right (-1) side faces `inside` along most of its length,
// probed 0.25 m beyond its face at five points: one probe hitting a cross wall in the middle
// does not make a wall look exterior.
bool wall_side_faces(const WallOutline& wall, int side,
                     const std::function<bool(const Vec2&)>& inside);

}  // namespace floorscan::model
