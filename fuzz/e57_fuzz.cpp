#include <cstring>
#include <vector>

#include "floorscan/io/e57_pages.h"
#include "floorscan/io/reader.h"
#include "fuzz_file.h"

// Mutated bytes almost always break a page's CRC-32C, which the reader checks first. Inputs whose
// last byte is odd get every page's checksum rewritten, so that the mutations reach the XML and
// the compressed vectors; the others test the checksum path itself.
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    namespace e57 = floorscan::io::e57;
    std::vector<std::uint8_t> bytes(data, data + size);
    if (size > 0 && (data[size - 1] & 1)) {
        for (std::size_t page = 0; page + e57::kPageSize <= size; page += e57::kPageSize) {
            const std::uint32_t crc =
                __builtin_bswap32(e57::crc32c(bytes.data() + page, e57::kPagePayload));
            std::memcpy(bytes.data() + page + e57::kPagePayload, &crc, 4);
        }
    }
    return floorscan::fuzz::read_as_file(
        bytes.data(), bytes.size(), "e57.e57", [](const std::string& path) {
            floorscan::io::ReadOptions options;
            options.chunk_points = 7;  // many chunk boundaries in small inputs
            floorscan::io::read_scan(path, options);
        });
}
