#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "floorscan/sim/builder.h"
#include "floorscan/sim/layout.h"

namespace floorscan::sim {

// Apartments of rooms in two rows along a corridor (the presets apartment-N, the demo and the
// random apartments).

struct RoomSpec {
    std::string name;
    std::string kind;    // living, bedroom, kitchen, bathroom, study, office
    double width;        // centre-line width along the corridor, m
    double ceiling = 0;  // > 0: a lowered flat ceiling, m above the floor
};

struct ApartmentSpec {
    std::string name;
    std::vector<RoomSpec> top, bottom;
    double top_depth = 4.0, bottom_depth = 3.6;  // centre-line depths, m
    double corridor = 1.4;                       // centre-line width, m
    double t_ext = 0.25, t_int = 0.12;
    double height = 2.6;
    double chamfer = 0;  // > 0: a 45 degree wall across the top-right corner, legs of this length
    bool furnish = true;
    std::uint64_t seed = 1;
};

// All coordinates on wall centre lines, x along the corridor, the bottom row from y = 0.
Layout corridor_apartment(const ApartmentSpec& spec);

// One box room of w x d (interior) with a closed door, one or two windows and, when furnished, a
// table, a cupboard and a sofa.
Layout single_room_preset(const std::string& name, double w, double d, bool furnish);

// Furniture of one room by its kind: against the outer wall (`outer`, centred at `outer_mid`)
// and the side wall (at `side_point`), standing on the side of `inside`.
void furnish_room(LevelBuilder& b, const std::string& kind, const std::string& outer,
                  const Vec2& outer_mid, const std::string& side_wall, const Vec2& side_point,
                  const Vec2& inside, double span, std::mt19937_64& rng);

}  // namespace floorscan::sim
