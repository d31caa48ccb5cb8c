#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

#include "floorscan/core/error.h"
#include "floorscan/io/reader.h"

// libFuzzer entry: the bytes go to a temporary .las file (the readers take paths and detect
// the format by content), which is read whole and removed. Only floorscan::Error may escape.
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const std::string path = "/tmp/floorscan_las_fuzz_" + std::to_string(getpid()) + ".las";
    if (std::FILE* f = std::fopen(path.c_str(), "wb")) {
        if (size) std::fwrite(data, 1, size, f);
        std::fclose(f);
    } else {
        return 0;
    }
    try {
        floorscan::io::ReadOptions options;
        options.chunk_points = 7;  // exercise chunk boundaries on small inputs
        floorscan::io::read_scan(path, options);
    } catch (const floorscan::Error&) {
    }
    std::remove(path.c_str());
    return 0;
}
