#include "floorscan/depth/readers.h"
#include "fuzz_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    return floorscan::fuzz::read_as_file(data, size, "depth_png.png", [](const std::string& path) {
        floorscan::depth::read_png_frame(path, floorscan::depth::PngScale::kSun);
    });
}
