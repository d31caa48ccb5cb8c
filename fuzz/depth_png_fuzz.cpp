#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

#include "floorscan/core/error.h"
#include "floorscan/depth/readers.h"

// libFuzzer entry: the bytes go to a temporary file (the readers take paths), which is read and
// removed. Only floorscan::Error may escape the reader; anything else is a bug.
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const std::string path =
        "/tmp/floorscan_depth_png_fuzz_" + std::to_string(getpid()) + ".png";
    if (std::FILE* f = std::fopen(path.c_str(), "wb")) {
        if (size) std::fwrite(data, 1, size, f);
        std::fclose(f);
    } else {
        return 0;
    }
    try {
        floorscan::depth::read_png_frame(path, floorscan::depth::PngScale::kSun);
    } catch (const floorscan::Error&) {
    }
    std::remove(path.c_str());
    return 0;
}
