// Scan readers, floorscan against PCL, on generated files:
//   binary PLY, binary PCD, binary_compressed PCD (FLOORSCAN_BENCH_POINTS points, default 10 M)
//   E57 with float and with scaled-integer coordinates (the same points; floorscan only, PCL
//   has no E57 reader)
//   ASCII PLY and XYZ (FLOORSCAN_BENCH_ASCII_POINTS points, default 2 M).
// Files are written once into FLOORSCAN_BENCH_DATA (default: bench-data beside the binary).
//
//   bench_io_readers [google benchmark flags]   timings (warm: the files are in the page cache)
//   bench_io_readers --rss CASE                 loads once, prints peak RSS as JSON
#include <benchmark/benchmark.h>
#include <pcl/io/ascii_io.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "floorscan/core/error.h"
#include "floorscan/io/e57_writer.h"
#include "floorscan/io/reader.h"
#include "floorscan/io/text_writers.h"
#include "floorscan/io/writers.h"

namespace {

namespace fs = std::filesystem;
using floorscan::PointCloud;

std::size_t env_size(const char* name, std::size_t fallback) {
    const char* v = std::getenv(name);
    return v ? static_cast<std::size_t>(std::strtoull(v, nullptr, 10)) : fallback;
}

std::string data_dir() {
    const char* v = std::getenv("FLOORSCAN_BENCH_DATA");
    if (v) return v;
    return (fs::read_symlink("/proc/self/exe").parent_path() / "bench-data").string();
}

// Points of a 10 x 8 x 3 m room-sized box, millimetre-rounded like a scanner's output.
PointCloud make_cloud(std::size_t n) {
    PointCloud c;
    c.positions.resize(n);
    std::mt19937 rng(42);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    for (auto& p : c.positions) {
        p = floorscan::Vec3f(std::round(u(rng) * 10000.0f) / 1000.0f,
                             std::round(u(rng) * 8000.0f) / 1000.0f,
                             std::round(u(rng) * 3000.0f) / 1000.0f);
    }
    return c;
}

struct Case {
    std::string name;  // "<reader>/<format>"
    std::string file;
    std::function<std::size_t(const std::string&)> load;  // returns the points read
};

std::size_t load_floorscan(const std::string& path) {
    return floorscan::io::read_scan(path).cloud.size();
}

// read_points into a sink that reserves the declared count in transparent huge pages: the
// first touch of a 120 MB destination costs 30,000 page faults with 4 KiB pages and 60 with 2 MiB
// ones. Shows what read_scan would gain from doing the same.
class HugePageSink : public floorscan::io::PointSink {
public:
    void begin(const floorscan::io::FileInfo& info) override {
        auto& v = cloud.positions;
        v.reserve(info.declared_points);
        const auto page = static_cast<std::uintptr_t>(2u << 20);
        auto b = (reinterpret_cast<std::uintptr_t>(v.data()) + page - 1) / page * page;
        auto e = reinterpret_cast<std::uintptr_t>(v.data() + v.capacity()) / page * page;
        if (e > b) madvise(reinterpret_cast<void*>(b), e - b, MADV_HUGEPAGE);
    }
    void consume(const PointCloud& chunk) override {
        cloud.positions.insert(cloud.positions.end(), chunk.positions.begin(),
                               chunk.positions.end());
    }
    PointCloud cloud;
};

std::size_t load_floorscan_thp(const std::string& path) {
    HugePageSink sink;
    floorscan::io::read_points(path, sink);
    return sink.cloud.size();
}

std::size_t load_pcl_ply(const std::string& path) {
    pcl::PointCloud<pcl::PointXYZ> cloud;
    if (pcl::io::loadPLYFile(path, cloud) < 0) throw std::runtime_error("PCL failed on " + path);
    return cloud.size();
}

std::size_t load_pcl_pcd(const std::string& path) {
    pcl::PointCloud<pcl::PointXYZ> cloud;
    if (pcl::io::loadPCDFile(path, cloud) < 0) throw std::runtime_error("PCL failed on " + path);
    return cloud.size();
}

std::size_t load_pcl_xyz(const std::string& path) {
    pcl::ASCIIReader reader;
    reader.setInputFields<pcl::PointXYZ>();
    reader.setSepChars(" ");
    reader.setExtension(".xyz");
    pcl::PCLPointCloud2 blob;
    Eigen::Vector4f origin;
    Eigen::Quaternionf orientation;
    int version = 0;
    if (reader.read(path, blob, origin, orientation, version) < 0) {
        throw std::runtime_error("PCL failed on " + path);
    }
    pcl::PointCloud<pcl::PointXYZ> cloud;
    pcl::fromPCLPointCloud2(blob, cloud);
    return cloud.size();
}

std::vector<Case> cases(const std::string& dir) {
    return {
        {"floorscan/ply_binary", dir + "/points.ply", load_floorscan},
        {"pcl/ply_binary", dir + "/points.ply", load_pcl_ply},
        {"floorscan_thp/ply_binary", dir + "/points.ply", load_floorscan_thp},
        {"floorscan/pcd_binary", dir + "/points.pcd", load_floorscan},
        {"pcl/pcd_binary", dir + "/points.pcd", load_pcl_pcd},
        {"floorscan_thp/pcd_binary", dir + "/points.pcd", load_floorscan_thp},
        {"floorscan/pcd_compressed", dir + "/points_lzf.pcd", load_floorscan},
        {"pcl/pcd_compressed", dir + "/points_lzf.pcd", load_pcl_pcd},
        {"floorscan/ply_ascii", dir + "/points_ascii.ply", load_floorscan},
        {"pcl/ply_ascii", dir + "/points_ascii.ply", load_pcl_ply},
        {"floorscan/xyz", dir + "/points.xyz", load_floorscan},
        {"pcl/xyz", dir + "/points.xyz", load_pcl_xyz},
        {"floorscan/e57_float", dir + "/points.e57", load_floorscan},
        {"floorscan/e57_scaled", dir + "/points_scaled.e57", load_floorscan},
    };
}

// Writes the inputs unless a previous run left them (the size is part of the folder name).
void generate(const std::string& dir, std::size_t n, std::size_t n_ascii) {
    fs::create_directories(dir);
    auto missing = [&](const char* f) { return !fs::exists(dir + "/" + f); };
    if (missing("points.ply") || missing("points.pcd") || missing("points_lzf.pcd")) {
        std::fprintf(stderr, "bench: writing %zu-point binary files into %s\n", n, dir.c_str());
        PointCloud c = make_cloud(n);
        floorscan::io::write_ply(dir + "/points.ply", c);
        floorscan::io::write_pcd(dir + "/points.pcd", c, floorscan::io::PcdEncoding::kBinary);
        floorscan::io::write_pcd(dir + "/points_lzf.pcd", c,
                                 floorscan::io::PcdEncoding::kBinaryCompressed);
    }
    if (missing("points.e57") || missing("points_scaled.e57")) {
        std::fprintf(stderr, "bench: writing %zu-point E57 files into %s\n", n, dir.c_str());
        PointCloud c = make_cloud(n);
        floorscan::io::write_e57(dir + "/points.e57", c);
        floorscan::io::E57WriteOptions scaled;
        scaled.coordinates = floorscan::io::E57Coordinates::kScaledInteger;
        scaled.scale_m = 1e-3;  // the millimetres make_cloud rounds to
        floorscan::io::write_e57(dir + "/points_scaled.e57", c, scaled);
    }
    if (missing("points_ascii.ply") || missing("points.xyz")) {
        std::fprintf(stderr, "bench: writing %zu-point ASCII files into %s\n", n_ascii,
                     dir.c_str());
        PointCloud c = make_cloud(n_ascii);
        floorscan::io::write_ply(dir + "/points_ascii.ply", c, floorscan::io::PlyEncoding::kAscii);
        floorscan::io::write_xyz(dir + "/points.xyz", c);
    }
}

long peak_rss_kb() {
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    return usage.ru_maxrss;
}

int run_rss(const std::vector<Case>& all, const std::string& name) {
    for (const auto& c : all) {
        if (c.name != name) continue;
        const long before = peak_rss_kb();
        std::size_t points = 0;
        std::string error;
        try {
            points = c.load(c.file);
        } catch (const std::exception& e) {
            error = e.what();
        }
        const long after = peak_rss_kb();
        std::printf(
            "{\"case\":\"%s\",\"points\":%zu,\"rss_before_kb\":%ld,\"peak_rss_kb\":%ld,"
            "\"xyz_float_kb\":%zu,\"file_kb\":%ju,\"error\":\"%s\"}\n",
            name.c_str(), points, before, after, points * 12 / 1024,
            static_cast<std::uintmax_t>(fs::file_size(c.file) / 1024), error.c_str());
        return error.empty() ? 0 : 1;
    }
    std::fprintf(stderr, "bench: unknown case %s\n", name.c_str());
    return 2;
}

}  // namespace

int main(int argc, char** argv) {
    const std::size_t n = env_size("FLOORSCAN_BENCH_POINTS", 10'000'000);
    const std::size_t n_ascii = env_size("FLOORSCAN_BENCH_ASCII_POINTS", 2'000'000);
    const std::string dir = data_dir() + "/" + std::to_string(n) + "_" + std::to_string(n_ascii);
    const auto all = cases(dir);
    if (argc == 3 && std::string(argv[1]) == "--rss") return run_rss(all, argv[2]);

    generate(dir, n, n_ascii);
    for (const auto& c : all) {
        const bool ascii =
            c.name.find("ascii") != std::string::npos || c.name.find("xyz") != std::string::npos;
        const std::size_t expected = ascii ? n_ascii : n;
        benchmark::RegisterBenchmark(
            c.name.c_str(),
            [c, expected](benchmark::State& state) {
                std::size_t points = 0;
                for (auto _ : state) {
                    try {
                        points = c.load(c.file);
                    } catch (const std::exception& e) {
                        state.SkipWithError(e.what());
                        return;
                    }
                    benchmark::DoNotOptimize(points);
                }
                if (points != expected) {
                    state.SkipWithError(("read " + std::to_string(points) + " points, expected " +
                                         std::to_string(expected))
                                            .c_str());
                    return;
                }
                state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * points));
                state.counters["points"] = static_cast<double>(points);
            })
            ->Unit(benchmark::kMillisecond)
            ->UseRealTime()
            ->MeasureProcessCPUTime();
    }
    benchmark::Initialize(&argc, argv);
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
