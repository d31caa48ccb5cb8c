#include "floorscan/io/reader.h"
#include "fuzz_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    return floorscan::fuzz::read_as_file(data, size, "e57.e57", [](const std::string& path) {
        floorscan::io::ReadOptions options;
        options.chunk_points = 7;  // many chunk boundaries in small inputs
        floorscan::io::read_scan(path, options);
    });
}
