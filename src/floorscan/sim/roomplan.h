#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "floorscan/model/floor_plan.h"
#include "floorscan/sim/layout.h"
#include "floorscan/sim/roomplan_graph.h"

// Apple RoomPlan captures (a CapturedRoom exported as JSON) as simulator layouts: walls, doors,
// windows, openings, floors and objects with their transforms (ARKit: metres, right-handed,
// y up; column-major 4x4; dimensions x = width, y = height, z = depth), so that a real room's
// layout can be scanned virtually and scored. docs/layout-schema.md, "Apple RoomPlan captures",
// says how rooms are derived.
namespace floorscan::sim {

struct RoomPlanOptions {
    // RoomPlan walls are planes without a thickness: each is given this one, on the far side of
    // the plane from a room where it bounds one room only, centred where it parts two.
    double wall_thickness_m = 0.10;
    bool furniture = true;  // RoomPlan's objects as boxes, beds, sofas, tables and cupboards
    roomplan::GraphOptions graph;
    void validate() const;
};

// Whether the JSON is a CapturedRoom (walls with transforms and dimensions, no "levels").
bool is_roomplan(const nlohmann::json& j);
// Throws FormatError naming `source` and the JSON path of what is wrong.
Layout roomplan_layout(const nlohmann::json& j, const std::string& source,
                       const RoomPlanOptions& options = {});
// The ground truth of a capture file as gt.json has it, in the layout's world frame: plan
// frame (x, y) = (x, -z) of ARKit, z up = ARKit's y.
model::FloorPlan roomplan_ground_truth(const std::string& path,
                                       const RoomPlanOptions& options = {});
// Whether the file at `path` is a RoomPlan capture (a JSON document that is_roomplan()).
bool is_roomplan_file(const std::string& path);

}  // namespace floorscan::sim
