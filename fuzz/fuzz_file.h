#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

#include "floorscan/core/error.h"
#include "floorscan/core/log.h"

namespace floorscan::fuzz {

// The readers take paths (they memory-map or stream files), so each input goes to a temporary
// file named for this process, is read by `read`, and is removed. Only floorscan::Error may leave
// a reader; a crash, a sanitizer report or any other exception is a bug.
template <typename Read>
int read_as_file(const std::uint8_t* data, std::size_t size, const char* name, Read&& read) {
    static const std::string path = "/tmp/floorscan_fuzz_" + std::to_string(getpid()) + "_" + name;
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) return 0;
    if (size) std::fwrite(data, 1, size, f);
    std::fclose(f);
    try {
        read(path);
    } catch (const floorscan::Error&) {
    }
    std::remove(path.c_str());
    return 0;
}

}  // namespace floorscan::fuzz

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    floorscan::log::set_level(floorscan::log::Level::kQuiet);
    return 0;
}
