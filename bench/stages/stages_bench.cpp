// The plan pipeline's heaviest steps, floorscan against PCL on the same scan:
//   read + downsample   cloud::load_scan with a 1.5 cm voxel grid while reading
//                       / pcl::io::loadPLYFile then pcl::VoxelGrid, leaf 1.5 cm
//   normals             cloud::estimate_normals (6 cm radius, defaults of `plan`)
//                       / pcl::NormalEstimationOMP, radius 6 cm, all cores
// on FLOORSCAN_BENCH_SCAN, a binary PLY in metres (bench/plan/run.sh makes the 10 M-point demo
// apartment: build/bench/results/plan/input/scan.ply, the default).
//
//   bench_stages [google benchmark flags]
#include <benchmark/benchmark.h>
#include <omp.h>
#include <pcl/features/normal_3d_omp.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "floorscan/cloud/load.h"
#include "floorscan/cloud/normals.h"
#include "floorscan/cloud/outliers.h"
#include "floorscan/cloud/voxel.h"

namespace {

namespace fs = std::filesystem;
using floorscan::PointCloud;

constexpr double kVoxel = 0.015;  // m, the plan's default

std::string scan_path() {
    const char* v = std::getenv("FLOORSCAN_BENCH_SCAN");
    if (v) return v;
    return (fs::read_symlink("/proc/self/exe").parent_path().parent_path() /
            "results/plan/input/scan.ply")
        .string();
}

floorscan::cloud::LoadOptions load_options() {
    floorscan::cloud::LoadOptions options;
    options.units = "m";
    options.up = "+z";
    options.voxel_m = kVoxel;
    options.estimate_spacing = false;
    return options;
}

// The cloud the normals step gets inside `plan`: downsampled, outliers removed.
const PointCloud& plan_cloud() {
    static const PointCloud cloud = [] {
        PointCloud c = floorscan::cloud::load_scan(scan_path(), load_options()).cloud;
        return c.select(floorscan::cloud::inlier_indices(c));
    }();
    return cloud;
}

pcl::PointCloud<pcl::PointXYZ>::Ptr to_pcl(const PointCloud& cloud) {
    pcl::PointCloud<pcl::PointXYZ>::Ptr out(new pcl::PointCloud<pcl::PointXYZ>);
    out->points.reserve(cloud.size());
    for (const auto& p : cloud.positions) out->points.emplace_back(p.x(), p.y(), p.z());
    out->width = static_cast<std::uint32_t>(out->points.size());
    out->height = 1;
    return out;
}

pcl::PointCloud<pcl::PointXYZ> pcl_voxel_grid(const pcl::PointCloud<pcl::PointXYZ>::Ptr& in) {
    pcl::PointCloud<pcl::PointXYZ> out;
    pcl::VoxelGrid<pcl::PointXYZ> grid;
    grid.setInputCloud(in);
    const auto leaf = static_cast<float>(kVoxel);
    grid.setLeafSize(leaf, leaf, leaf);
    grid.filter(out);
    return out;
}

void BM_ReadAndDownsample_floorscan(benchmark::State& state) {
    for (auto _ : state) {
        auto scan = floorscan::cloud::load_scan(scan_path(), load_options());
        benchmark::DoNotOptimize(scan.cloud.positions.data());
        state.counters["points_out"] = static_cast<double>(scan.cloud.size());
    }
}

void BM_ReadAndDownsample_pcl(benchmark::State& state) {
    for (auto _ : state) {
        pcl::PointCloud<pcl::PointXYZ>::Ptr in(new pcl::PointCloud<pcl::PointXYZ>);
        if (pcl::io::loadPLYFile(scan_path(), *in) != 0) {
            state.SkipWithError("PCL could not read the scan");
            return;
        }
        const pcl::PointCloud<pcl::PointXYZ> out = pcl_voxel_grid(in);
        benchmark::DoNotOptimize(out.points.data());
        state.counters["points_out"] = static_cast<double>(out.size());
    }
}

// The whole file in memory, read once.
const PointCloud& raw_cloud() {
    static const PointCloud cloud = [] {
        floorscan::cloud::LoadOptions options = load_options();
        options.voxel_m = 0;
        return floorscan::cloud::load_scan(scan_path(), options).cloud;
    }();
    return cloud;
}

// The voxel grid alone, on a cloud in memory, with range(0) shards, each on its own thread.
void BM_Downsample_floorscan(benchmark::State& state) {
    const PointCloud& cloud = raw_cloud();
    const auto shards = static_cast<unsigned>(state.range(0));
    for (auto _ : state) {
        floorscan::cloud::VoxelGrid grid(kVoxel, shards);
        std::vector<std::thread> threads;
        for (unsigned s = 0; s < shards; ++s) {
            threads.emplace_back([&grid, &cloud, s] { grid.add_to_shard(s, cloud); });
        }
        for (auto& t : threads) t.join();
        PointCloud out = grid.take();
        benchmark::DoNotOptimize(out.positions.data());
        state.counters["points_out"] = static_cast<double>(out.size());
    }
}

void BM_Downsample_pcl(benchmark::State& state) {
    const auto in = to_pcl(raw_cloud());
    for (auto _ : state) {
        const pcl::PointCloud<pcl::PointXYZ> out = pcl_voxel_grid(in);
        benchmark::DoNotOptimize(out.points.data());
        state.counters["points_out"] = static_cast<double>(out.size());
    }
}

void BM_Normals_floorscan(benchmark::State& state) {
    const PointCloud& cloud = plan_cloud();
    for (auto _ : state) {
        state.PauseTiming();
        PointCloud copy = cloud;
        state.ResumeTiming();
        floorscan::cloud::estimate_normals(copy);
        benchmark::DoNotOptimize(copy.normals.data());
    }
    state.counters["points"] = static_cast<double>(cloud.size());
}

void BM_Normals_pcl(benchmark::State& state) {
    const PointCloud& cloud = plan_cloud();
    const auto in = to_pcl(cloud);
    for (auto _ : state) {
        pcl::PointCloud<pcl::Normal> normals;
        // The tree is part of the job: floorscan's step builds its grid too.
        pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
        pcl::NormalEstimationOMP<pcl::PointXYZ, pcl::Normal> estimate(omp_get_max_threads());
        estimate.setInputCloud(in);
        estimate.setSearchMethod(tree);
        estimate.setRadiusSearch(floorscan::cloud::NormalOptions{}.radius);
        estimate.compute(normals);
        benchmark::DoNotOptimize(normals.points.data());
    }
    state.counters["points"] = static_cast<double>(cloud.size());
}

// Seconds-long steps: one iteration a repetition, wall time, and the CPU time of all threads.
benchmark::internal::Benchmark* step(benchmark::internal::Benchmark* b) {
    return b->Unit(benchmark::kMillisecond)->Iterations(1)->MeasureProcessCPUTime()->UseRealTime();
}

BENCHMARK(BM_ReadAndDownsample_floorscan)->Apply([](auto* b) { step(b); });
BENCHMARK(BM_ReadAndDownsample_pcl)->Apply([](auto* b) { step(b); });
BENCHMARK(BM_Downsample_floorscan)->Apply([](auto* b) { step(b)->Arg(1)->Arg(2); });
BENCHMARK(BM_Downsample_pcl)->Apply([](auto* b) { step(b); });
BENCHMARK(BM_Normals_floorscan)->Apply([](auto* b) { step(b); });
BENCHMARK(BM_Normals_pcl)->Apply([](auto* b) { step(b); });

}  // namespace

BENCHMARK_MAIN();
