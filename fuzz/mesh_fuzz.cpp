#include "floorscan/io/reader.h"
#include "fuzz_file.h"

// The Assimp-read mesh formats (glTF/GLB, FBX, STL, COLLADA, 3DS), chosen by content.

// Assimp 5.2 leaks some of what it allocated when it gives up on a broken file (its COLLADA and
// glTF importers); that is Debian's library, not this reader, so its leaks are not reported.
extern "C" const char* __lsan_default_suppressions() { return "leak:libassimp.so\n"; }
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    return floorscan::fuzz::read_as_file(data, size, "mesh.bin", [](const std::string& path) {
        floorscan::io::ReadOptions options;
        options.chunk_points = 7;
        floorscan::io::read_scan(path, options);
    });
}
