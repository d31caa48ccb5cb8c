#include "floorscan/core/threads.h"
#include "floorscan/io/reader.h"
#include "fuzz_file.h"

namespace {
// Counts instead of collecting: the decoder's own memory (a chunk per thread) is what is fuzzed.
class CountSink : public floorscan::io::PointSink {
public:
    void consume(const floorscan::PointCloud& chunk) override { points += chunk.size(); }
    std::size_t points = 0;
};
}  // namespace

// Seeds: the LAZ files of ../shared/data (fuzz/corpus/laz_fuzz.shared lists them), copied in by
// scripts/run-fuzzers.sh at run time; the repository holds no third-party files.
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    return floorscan::fuzz::read_as_file(data, size, "laz.laz", [](const std::string& path) {
        floorscan::set_thread_count(2);  // the threaded chunk pipeline, also with one core
        floorscan::io::ReadOptions options;
        options.chunk_points = 7;  // many chunk boundaries in small inputs
        CountSink sink;
        floorscan::io::read_points(path, sink, options);
    });
}
