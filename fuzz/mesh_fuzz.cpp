#include "floorscan/io/reader.h"
#include "fuzz_file.h"

// The Assimp-read mesh formats (glTF/GLB, FBX, STL, COLLADA, 3DS), chosen by content.

// Assimp's own leaks on broken files are suppressed for every target (lsan_suppressions.cpp).
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    return floorscan::fuzz::read_as_file(data, size, "mesh.bin", [](const std::string& path) {
        floorscan::io::ReadOptions options;
        options.chunk_points = 7;
        floorscan::io::read_scan(path, options);
    });
}
