#include "floorscan/sensor/json_file.h"

#include <fstream>

#include "floorscan/core/error.h"

namespace floorscan::sensor {

nlohmann::json read_json_file(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw InputError("sensor", path, "", "cannot open file");
    try {
        return nlohmann::json::parse(in);
    } catch (const nlohmann::json::exception& e) {
        throw FormatError("sensor", path, "", std::string("bad JSON: ") + e.what());
    }
}

}  // namespace floorscan::sensor
