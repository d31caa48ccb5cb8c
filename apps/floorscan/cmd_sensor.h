#pragma once

// What the two sensor command files share (cmd_sensor.cpp: analyze, simulate, compare;
// cmd_sensor_extra.cpp: resolution, room, capture).

#include <string>
#include <utility>
#include <vector>

#include "commands.h"
#include "floorscan/sensor/room.h"
#include "floorscan/sensor/verdict.h"

namespace floorscan::app {

// The room-modelling inputs of `sensor room` and `sensor analyze --room-*`: a reconstruction the
// app plans (the plan pipeline; sensor/ does not include plan/) or a plan made before.
struct RoomInputs {
    std::string plan, cloud, plan_dir, room;
    sensor::RoomDimensions tape;
    bool given() const { return !plan.empty() || !cloud.empty(); }
};

// The largest room of the plan (or the one named) against the tape.
sensor::RoomResult room_result(const RoomInputs& in);

// The verdict thresholds as options of `analyze` and `compare`.
void add_thresholds(CLI::App* app, sensor::Thresholds& t);

void define_sensor_extra(CLI::App& sub, std::vector<std::pair<CLI::App*, Action>>& actions);

}  // namespace floorscan::app
