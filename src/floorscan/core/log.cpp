#include "floorscan/core/log.h"

#include <atomic>
#include <cstdio>

namespace floorscan::log {

namespace {
std::atomic<Level> g_level{Level::kInfo};

void emit(const char* prefix, const std::string& message) {
    std::fprintf(stderr, "%s%s\n", prefix, message.c_str());
}
}  // namespace

void set_level(Level level) { g_level = level; }
Level level() { return g_level; }

void info(const std::string& message) {
    if (g_level >= Level::kInfo) emit("", message);
}

void verbose(const std::string& message) {
    if (g_level >= Level::kVerbose) emit("  ", message);
}

void warn(const std::string& message) {
    if (g_level >= Level::kInfo) emit("warning: ", message);
}

}  // namespace floorscan::log
