#include "floorscan/depth/bag.h"
#include "fuzz_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    return floorscan::fuzz::read_as_file(data, size, "bag.bag", [](const std::string& path) {
        floorscan::depth::read_bag(path, 8);
    });
}
