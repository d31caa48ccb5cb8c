// Mesh readers: the own OBJ and PLY readers against the same files read through Assimp
// (io/assimp_mesh.cpp, the path of the glTF/FBX/STL/COLLADA/3DS formats), on a generated mesh
// of FLOORSCAN_BENCH_MESH_TRIANGLES triangles (default 2 M): a wavy room-sized surface, as a
// headset or phone writes, with shared vertices. Files are written once into
// FLOORSCAN_BENCH_DATA (default: bench-data beside the binary). Decides whether OBJ and PLY
// meshes keep their own readers (docs/inputs.md, "Mesh formats through Assimp").
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "floorscan/io/formats.h"
#include "floorscan/io/reader.h"
#include "floorscan/io/text_writers.h"
#include "floorscan/io/writers.h"

namespace {

namespace fs = std::filesystem;

std::string data_dir() {
    const char* v = std::getenv("FLOORSCAN_BENCH_DATA");
    if (v) return v;
    return (fs::read_symlink("/proc/self/exe").parent_path() / "bench-data").string();
}

std::size_t triangles() {
    const char* v = std::getenv("FLOORSCAN_BENCH_MESH_TRIANGLES");
    return v ? static_cast<std::size_t>(std::strtoull(v, nullptr, 10)) : 2'000'000;
}

// A grid of side n x n vertices over 10 x 8 m with a few centimetres of relief, millimetre
// rounded: 2 (n - 1)^2 triangles.
floorscan::TriangleMesh make_mesh(std::size_t target) {
    const auto n = static_cast<std::uint32_t>(std::sqrt(static_cast<double>(target) / 2.0)) + 1;
    floorscan::TriangleMesh m;
    for (std::uint32_t i = 0; i < n; ++i) {
        for (std::uint32_t j = 0; j < n; ++j) {
            const float x = 10.0f * static_cast<float>(i) / static_cast<float>(n - 1);
            const float y = 8.0f * static_cast<float>(j) / static_cast<float>(n - 1);
            const float z = std::round(30.0f * std::sin(x) * std::cos(y)) / 1000.0f;
            m.vertices.emplace_back(std::round(x * 1000) / 1000, std::round(y * 1000) / 1000, z);
        }
    }
    for (std::uint32_t i = 0; i + 1 < n; ++i) {
        for (std::uint32_t j = 0; j + 1 < n; ++j) {
            const std::uint32_t v = i * n + j;
            m.triangles.push_back({v, v + n, v + 1});
            m.triangles.push_back({v + 1, v + n, v + n + 1});
        }
    }
    return m;
}

class CountSink : public floorscan::io::PointSink {
public:
    void consume(const floorscan::PointCloud& chunk) override { points += chunk.size(); }
    void mesh(floorscan::TriangleMesh&& m) override { triangles += m.triangles.size(); }
    std::size_t points = 0, triangles = 0;
};

void own(benchmark::State& state, const std::string& path) {
    for (auto _ : state) {
        CountSink sink;
        floorscan::io::read_points(path, sink);
        benchmark::DoNotOptimize(sink.triangles);
        state.counters["triangles"] = static_cast<double>(sink.triangles);
    }
}

void assimp(benchmark::State& state, const std::string& path, floorscan::io::Format format) {
    for (auto _ : state) {
        CountSink sink;
        floorscan::io::FileInfo info;
        info.path = path;
        info.format = format;
        floorscan::io::detail::read_assimp(path, path, sink, {}, info);
        benchmark::DoNotOptimize(sink.triangles);
        state.counters["triangles"] = static_cast<double>(sink.triangles);
    }
}

}  // namespace

int main(int argc, char** argv) {
    const std::size_t n = triangles();
    const std::string dir = data_dir() + "/mesh_" + std::to_string(n);
    fs::create_directories(dir);
    const std::string obj = dir + "/mesh.obj", ply = dir + "/mesh.ply";
    if (!fs::exists(obj) || !fs::exists(ply)) {
        std::fprintf(stderr, "bench: writing a %zu-triangle mesh into %s\n", n, dir.c_str());
        const floorscan::TriangleMesh m = make_mesh(n);
        floorscan::io::write_obj(obj, m);
        floorscan::io::write_ply_mesh(ply, m);
    }
    using floorscan::io::Format;
    benchmark::RegisterBenchmark("floorscan/obj", own, obj)->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark("assimp/obj", assimp, obj, Format::kObj)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark("floorscan/ply_mesh", own, ply)->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark("assimp/ply_mesh", assimp, ply, Format::kPly)
        ->Unit(benchmark::kMillisecond);
    benchmark::Initialize(&argc, argv);
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
