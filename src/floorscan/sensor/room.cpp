#include "floorscan/sensor/room.h"

#include <algorithm>
#include <cmath>

#include "floorscan/core/error.h"
#include "floorscan/sensor/json_file.h"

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
        c.max_abs_error_pct = std::max(c.max_abs_error_pct, std::abs(d.error_pct));
        sum_pct += std::abs(d.error_pct);
        ++n;
    }
    c.mean_abs_error_pct = n ? sum_pct / n : 0;
    return c;
}

nlohmann::json room_json(const RoomResult& r) {
    nlohmann::json j;
    j["schema"] = "floorscan.sensor-room/1";
    j["plan"] = r.plan;
    j["cloud"] = r.cloud;
    j["room"] = r.room;
    j["room_name"] = r.room_name;
    for (const auto& d : r.check.dims) {
        if (!d.compared) continue;
        j[d.name] = {{"modelled_m", d.modelled_m},
                     {"tape_m", d.tape_m},
                     {"error_m", d.error_m},
                     {"error_pct", d.error_pct}};
    }
    j["max_abs_error_m"] = r.check.max_abs_error_m;
    j["max_abs_error_pct"] = r.check.max_abs_error_pct;
    j["mean_abs_error_pct"] = r.check.mean_abs_error_pct;
    return j;
}

RoomResult read_room_json(const std::string& path) {
    nlohmann::json j = read_json_file(path);
    if (!j.is_object() || j.value("schema", "") != "floorscan.sensor-room/1") {
        throw FormatError("sensor", path, "",
                          "not a floorscan.sensor-room/1 file (sensor room -o)");
    }
    RoomResult r;
    r.plan = j.value("plan", "");
    r.cloud = j.value("cloud", "");
    r.room = j.value("room", "");
    r.room_name = j.value("room_name", "");
    const char* names[3] = {"width", "length", "height"};
    for (int i = 0; i < 3; ++i) {
        DimensionError& d = r.check.dims[i];
        d.name = names[i];
        if (!j.contains(names[i])) continue;
        const auto& e = j[names[i]];
        for (const char* key : {"modelled_m", "tape_m", "error_m", "error_pct"}) {
            if (!e.is_object() || !e.contains(key) || !e[key].is_number()) {
                throw FormatError("sensor", path, names[i], std::string("needs a number ") + key);
            }
        }
        d.compared = true;
        d.modelled_m = e["modelled_m"];
        d.tape_m = e["tape_m"];
        d.error_m = e["error_m"];
        d.error_pct = e["error_pct"];
        r.check.max_abs_error_m = std::max(r.check.max_abs_error_m, std::abs(d.error_m));
        r.check.max_abs_error_pct = std::max(r.check.max_abs_error_pct, std::abs(d.error_pct));
    }
    if (!r.check.dims[0].compared || !r.check.dims[1].compared) {
        throw FormatError("sensor", path, "", "needs the width and length errors");
    }
    r.check.mean_abs_error_pct = j.value("mean_abs_error_pct", 0.0);
    return r;
}

}  // namespace floorscan::sensor
