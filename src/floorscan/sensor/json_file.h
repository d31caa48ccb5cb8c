#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace floorscan::sensor {

// The JSON document in `path`; InputError when it cannot be opened, FormatError naming the file
// and the parser's position when it is not JSON.
nlohmann::json read_json_file(const std::string& path);

}  // namespace floorscan::sensor
