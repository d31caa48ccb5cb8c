#include "floorscan/sensor/room.h"

#include <algorithm>
#include <cmath>

#include "floorscan/core/error.h"

namespace floorscan::sensor {

RoomCheck check_room(const RoomDimensions& modelled, const RoomDimensions& tape) {
    if (!(tape.width_m > 0) || !(tape.length_m > 0)) {
        throw UsageError("sensor", "", "", "give the tape-measured width and length (m)");
    }
    if (!(modelled.width_m > 0) || !(modelled.length_m > 0)) {
        throw ProcessingError("sensor", "", "", "the modelled room has no width or length");
    }
    auto sides = [](const RoomDimensions& d) {
        return std::make_pair(std::min(d.width_m, d.length_m), std::max(d.width_m, d.length_m));
    };
    auto [mw, ml] = sides(modelled);
    auto [tw, tl] = sides(tape);
    RoomCheck c;
    const double m[3] = {mw, ml, modelled.height_m};
    const double t[3] = {tw, tl, tape.height_m};
    const char* names[3] = {"width", "length", "height"};
    double sum_pct = 0;
    int n = 0;
    for (int i = 0; i < 3; ++i) {
        DimensionError& d = c.dims[i];
        d.name = names[i];
        d.modelled_m = m[i];
        d.tape_m = t[i];
        d.compared = m[i] > 0 && t[i] > 0;
        if (!d.compared) continue;
        d.error_m = m[i] - t[i];
        d.error_pct = 100.0 * d.error_m / t[i];
        c.max_abs_error_m = std::max(c.max_abs_error_m, std::abs(d.error_m));
        sum_pct += std::abs(d.error_pct);
        ++n;
    }
    c.mean_abs_error_pct = n ? sum_pct / n : 0;
    return c;
}

}  // namespace floorscan::sensor
