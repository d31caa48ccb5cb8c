#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "floorscan/sim/layout.h"

namespace floorscan::sim {

struct PresetInfo {
    std::string name;
    std::string description;
};

// The built-in scenes (the accuracy benchmark and `make demo` use them by name).
std::vector<PresetInfo> preset_list();
// Throws UsageError naming the known presets when `name` is not one of them.
Layout preset_layout(const std::string& name);

struct RandomApartmentOptions {
    int rooms = 4;  // rooms besides the corridor (one of them the bathroom), 1 to 12
    std::uint64_t seed = 1;
    bool allow_oblique = true;  // sometimes cut one outer corner with a 45 degree wall
    bool rotate = true;         // turn the whole apartment by a random angle
    bool furnish = true;
    void validate() const;
};

// A plausible apartment: rooms on both sides of a corridor, a bathroom, a door from every room to
// the corridor, an entrance door, windows in outer walls, furniture against walls.
Layout random_apartment(const RandomApartmentOptions& options);

}  // namespace floorscan::sim
