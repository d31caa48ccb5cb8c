#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

#include "floorscan/core/error.h"
#include "floorscan/core/log.h"
#include "floorscan/io/reader.h"

// Any byte string given to the PCD reader ends in a result or a floorscan::Error; anything else
// (a crash, a sanitizer report, another exception type) is a bug.
extern "C" int LLVMFuzzerInitialize(int*, char***) {
    floorscan::log::set_level(floorscan::log::Level::kQuiet);
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const std::string path = "/tmp/floorscan_pcd_fuzz_" + std::to_string(getpid()) + ".pcd";
    FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) return 0;
    std::fwrite(data, 1, size, f);
    std::fclose(f);
    try {
        floorscan::io::ReadOptions options;
        options.chunk_points = 7;  // many chunk boundaries in small inputs
        floorscan::io::read_scan(path, options);
    } catch (const floorscan::Error&) {
    }
    return 0;
}
