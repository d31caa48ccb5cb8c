// LAZ decoding speed on the real LAZ files in ../shared/data: the Kaarta indoor scan (808,042
// points, pointwise format 3) and the aerial autzen_trim (110,000 points, pointwise format 3),
// and the LAS 1.4 layered file 1_4_w_evlr.laz.
//   decode/<file>            the chunk decoders alone on one thread (x y z intensity colour)
//   read/<file>/threads:N    read_points() into a counting sink on N decoding threads
// Rates are points per second of process CPU time (all threads), i.e. per core, and points per
// second of wall time.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <string>
#include <vector>

#include "floorscan/core/error.h"
#include "floorscan/core/log.h"
#include "floorscan/core/threads.h"
#include "floorscan/io/laz.h"
#include "floorscan/io/mapped_file.h"
#include "floorscan/io/reader.h"

namespace {

using namespace floorscan;

const char* const kFiles[] = {"kaarta-two-storey-laz/indoor.laz",
                              "laz-las-test-files/autzen_trim.laz",
                              "laz-las-test-files/1_4_w_evlr.laz"};

std::string shared(const char* relative) {
    return std::string(FLOORSCAN_SOURCE_DIR) + "/../shared/data/" + relative;
}

class CountSink : public io::PointSink {
public:
    void consume(const PointCloud& chunk) override { points += chunk.size(); }
    std::size_t points = 0;
};

void decode_only(benchmark::State& state, const std::string& path) {
    io::MappedFile file(path);
    const auto header = io::detail::parse_las_header(path, file.data(), file.size());
    const auto vlr = io::detail::parse_laszip_vlr(path, file.data(), file.size(), header);
    const auto chunks = io::detail::read_chunk_table(path, file.data(), file.size(), header, vlr);
    auto decoder = vlr.layout.layered ? io::laz::make_layered_decoder(vlr.layout, {})
                                      : io::laz::make_pointwise_decoder(vlr.layout, {});
    std::vector<io::laz::Record> records;
    std::size_t points = 0;
    for (auto _ : state) {
        for (const auto& c : chunks) {
            records.resize(c.points);
            const auto* b = reinterpret_cast<const std::uint8_t*>(file.data()) + c.offset;
            decoder->decode(b, b + c.bytes, c.offset, c.points, records.data());
            points += c.points;
        }
        benchmark::DoNotOptimize(records.data());
    }
    state.counters["points"] =
        benchmark::Counter(static_cast<double>(points), benchmark::Counter::kAvgIterations);
}

void read(benchmark::State& state, const std::string& path) {
    set_thread_count(static_cast<int>(state.range(0)));
    std::size_t points = 0;
    for (auto _ : state) {
        CountSink sink;
        io::read_points(path, sink);
        points += sink.points;
    }
    set_thread_count(0);
    state.counters["points"] =
        benchmark::Counter(static_cast<double>(points), benchmark::Counter::kAvgIterations);
}

// Registered at start-up for the files that exist.
int register_all() {
    log::set_level(log::Level::kQuiet);
    for (const char* file : kFiles) {
        const std::string path = shared(file);
        if (std::FILE* f = std::fopen(path.c_str(), "rb")) {
            std::fclose(f);
        } else {
            std::fprintf(stderr, "bench_io_laz: %s is absent, skipped\n", path.c_str());
            continue;
        }
        const std::string name = std::string(file).substr(std::string(file).rfind('/') + 1);
        benchmark::RegisterBenchmark(("decode/" + name).c_str(), decode_only, path)
            ->MeasureProcessCPUTime()
            ->Unit(benchmark::kMillisecond);
        benchmark::RegisterBenchmark(("read/" + name).c_str(), read, path)
            ->ArgName("threads")
            ->Arg(1)
            ->Arg(2)
            ->MeasureProcessCPUTime()
            ->UseRealTime()
            ->Unit(benchmark::kMillisecond);
    }
    return 0;
}

const int registered = register_all();

}  // namespace

BENCHMARK_MAIN();
