#pragma once

#include <vector>

#include "floorscan/sim/layout.h"

// The wall graph of a RoomPlan capture, from which its rooms are derived (sim/roomplan.cpp,
// docs/layout-schema.md "Apple RoomPlan captures"). Plan coordinates, metres.
namespace floorscan::sim::roomplan {

struct Segment {
    Vec2 a = Vec2::Zero(), b = Vec2::Zero();
};

struct Edge {
    int a = 0, b = 0;  // node indices
    int source = -1;   // index of the RoomPlan wall it comes from; -1: a gap closed here
};

struct Face {
    std::vector<int> nodes;  // counter-clockwise
    double area = 0;         // m²
};

struct GraphOptions {
    double snap_m = 0.10;           // wall ends closer than this are one junction
    double gap_m = 2.5;             // straight gaps up to this wide are closed by an opening
    double gap_angle_deg = 10;      // how straight on a closed gap must continue its walls
    double min_room_area_m2 = 0.5;  // smaller faces are no rooms
    double straight_sine = 0.17;    // walls within ~10 degrees of each other are parallel
};

class WallGraph {
public:
    // Joins wall ends within snap_m, splits a wall where another one ends on it (a tee).
    WallGraph(const std::vector<Segment>& walls, const GraphOptions& options);

    // Closes each straight gap between two wall ends that continue walls on both sides and are
    // joined through the rest of the graph (so that closing makes a room); returns the edges added.
    std::vector<int> close_gaps();
    // The bounded faces of the graph without its dangling walls, at least min_room_area_m2.
    std::vector<Face> faces() const;
    // Moves each wall with a room on one side only away from that room by half `thickness`
    // (RoomPlan's wall planes are the room-side faces there), then puts each junction where its
    // walls' lines meet.
    void offset_exterior(const std::vector<Face>& rooms, double thickness);

    // Removes edges (indices into edges()); faces found before keep their node indices.
    void remove_edges(const std::vector<int>& edges);

    const std::vector<Vec2>& nodes() const { return nodes_; }
    const std::vector<Edge>& edges() const { return edges_; }

private:
    int degree(int node) const;
    bool crosses_any(const Vec2& p, const Vec2& q) const;
    bool connected(int from, int to) const;
    Vec2 direction_away(int node, int edge) const;

    GraphOptions options_;
    std::vector<Vec2> nodes_;
    std::vector<Edge> edges_;
};

}  // namespace floorscan::sim::roomplan
