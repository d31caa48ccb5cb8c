#pragma once

#include <array>
#include <nlohmann/json.hpp>
#include <string>

namespace floorscan::sensor {

// Room dimensions in metres; a height <= 0 means "not measured".
struct RoomDimensions {
    double width_m = 0, length_m = 0, height_m = 0;
};

struct DimensionError {
    std::string name;  // width, length, height
    double modelled_m = 0, tape_m = 0, error_m = 0, error_pct = 0;
    bool compared = false;
};

// The 3D room-modelling check: dimensions of the room in the floor plan made from a sensor's
// reconstruction against the tape-measured ones. Width and length are compared as the shorter
// and longer sides, so the order in which they were measured does not matter.
struct RoomCheck {
    std::array<DimensionError, 3> dims;
    double max_abs_error_m = 0, max_abs_error_pct = 0, mean_abs_error_pct = 0;
};

RoomCheck check_room(const RoomDimensions& modelled, const RoomDimensions& tape);

// A room check with what it was made from: the plan or the reconstruction and the room's id.
struct RoomResult {
    std::string plan, cloud, room, room_name;
    RoomCheck check;
};

// `sensor room -o` JSON (schema floorscan.sensor-room/1) and back; reading throws FormatError
// naming the file.
nlohmann::json room_json(const RoomResult& r);
RoomResult read_room_json(const std::string& path);

}  // namespace floorscan::sensor
