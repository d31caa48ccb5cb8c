#pragma once

#include <sstream>
#include <string>

namespace floorscan::log {

enum class Level { kQuiet = 0, kInfo = 1, kVerbose = 2 };

void set_level(Level level);
Level level();

// Messages go to stderr; stdout is kept for results (tables, JSON).
void info(const std::string& message);
void verbose(const std::string& message);
void warn(const std::string& message);

// Formats any streamable values into one string: log::info(log::str("read ", n, " points")).
template <typename... Args>
std::string str(const Args&... args) {
    std::ostringstream out;
    (out << ... << args);
    return out.str();
}

}  // namespace floorscan::log
