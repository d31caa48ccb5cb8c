#include "floorscan/depth/readers.h"
#include "fuzz_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    return floorscan::fuzz::read_as_file(data, size, "npy.npy", [](const std::string& path) {
        floorscan::depth::read_npy_frame(path);
    });
}
