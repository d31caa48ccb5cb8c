// The dissertation's 3D stage rebuilt with PCL 1.13, as the baseline of the plan speed benchmark
// (issue #4). It ends where the dissertation's 3D stage ended: at the height-slice images that the
// dissertation then passed to OpenCV's Hough transform.
//
//   pcl_dissertation_baseline SCAN.ply OUTDIR [--threads N]
//
// Steps, with the parameters chosen here (the scan is in metres with +z up, as `floorscan
// simulate` writes it by default):
//   1. pcl::io::loadPLYFile into pcl::PointCloud<pcl::PointXYZ>
//   2. pcl::VoxelGrid, leaf 0.02 m
//   3. pcl::StatisticalOutlierRemoval, meanK 50, stddev multiplier 1.0 (the values of PCL's
//      statistical_outlier tutorial)
//   4. pcl::NormalEstimationOMP, kSearch 50, on a pcl::search::KdTree
//   5. horizontal surfaces removed: points whose normal has |n_z| > 0.9 (or no normal)
//   6. vertical planes, one after another: pcl::SACSegmentation with SACMODEL_PARALLEL_PLANE
//      (a plane parallel to the z axis within 10 degrees, i.e. a vertical plane), RANSAC,
//      distance 0.02 m, at most 1000 iterations (PCL's extract_indices tutorial); the inliers are
//      taken out with pcl::ExtractIndices. Stops after 30 planes, when a plane has fewer than 500
//      inliers, or when fewer than 10% of the points of step 5 remain.
//   7. the points of the planes of step 6 cut into 0.10 m height slices, each projected onto the
//      floor as a binary image (0.02 m pixels, 255 where a point falls) and written as PGM.
// Prints one line per step: name, wall ms, process CPU ms, points after the step.
#include <pcl/common/common.h>
#include <pcl/features/normal_3d_omp.h>
#include <pcl/filters/extract_indices.h>
#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/sac_segmentation.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;

struct BaselineOptions {
    double voxel_leaf = 0.02;           // m
    int sor_mean_k = 50;                // neighbours
    double sor_stddev_mul = 1.0;        // standard deviations of the mean neighbour distance
    int normal_k = 50;                  // neighbours
    double horizontal_abs_nz = 0.9;     // |n_z| above this is a horizontal surface
    double plane_distance = 0.02;       // m
    double plane_eps_angle_deg = 10.0;  // degrees a plane may lean from vertical
    int plane_max_iterations = 1000;
    int max_planes = 30;
    int min_plane_inliers = 500;         // points
    double stop_remaining_share = 0.10;  // of the non-horizontal points
    double slice_height = 0.10;          // m
    double pixel_size = 0.02;            // m
    int threads = 0;                     // 0: OpenMP's default (all cores)
};

double process_cpu_ms() {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

class StepTimer {
public:
    StepTimer() { restart(); }
    void restart() {
        wall_ = std::chrono::steady_clock::now();
        cpu_ = process_cpu_ms();
    }
    void report(const char* step, std::size_t points) {
        const auto now = std::chrono::steady_clock::now();
        const double cpu = process_cpu_ms();
        const double wall_ms = std::chrono::duration<double, std::milli>(now - wall_).count();
        std::printf("step %-22s wall_ms %9.1f cpu_ms %9.1f points %zu\n", step, wall_ms, cpu - cpu_,
                    points);
        std::fflush(stdout);
        total_wall_ms_ += wall_ms;
        total_cpu_ms_ += cpu - cpu_;
        wall_ = now;
        cpu_ = cpu;
    }
    void report_total() const {
        std::printf("step %-22s wall_ms %9.1f cpu_ms %9.1f\n", "total", total_wall_ms_,
                    total_cpu_ms_);
    }

private:
    std::chrono::steady_clock::time_point wall_;
    double cpu_ = 0;
    double total_wall_ms_ = 0;
    double total_cpu_ms_ = 0;
};

// Binary PGM (P5), row 0 at the largest y so that the image shows the plan as seen from above.
bool write_pgm(const std::string& path, int width, int height,
               const std::vector<unsigned char>& pixels) {
    std::ofstream out(path, std::ios::binary);
    out << "P5\n" << width << " " << height << "\n255\n";
    out.write(reinterpret_cast<const char*>(pixels.data()),
              static_cast<std::streamsize>(pixels.size()));
    return static_cast<bool>(out);
}

// Step 7: returns the number of images written, or -1 on a write error.
int write_slices(const Cloud& walls, const BaselineOptions& o, const std::filesystem::path& dir) {
    if (walls.empty()) return 0;
    pcl::PointXYZ lo, hi;
    pcl::getMinMax3D(walls, lo, hi);
    const int width = static_cast<int>(std::floor((hi.x - lo.x) / o.pixel_size)) + 1;
    const int height = static_cast<int>(std::floor((hi.y - lo.y) / o.pixel_size)) + 1;
    const int slices = static_cast<int>(std::floor((hi.z - lo.z) / o.slice_height)) + 1;
    std::vector<std::vector<unsigned char>> images(
        slices, std::vector<unsigned char>(static_cast<std::size_t>(width) * height, 0));
    for (const auto& p : walls) {
        const int col = static_cast<int>((p.x - lo.x) / o.pixel_size);
        const int row = height - 1 - static_cast<int>((p.y - lo.y) / o.pixel_size);
        const int s = static_cast<int>((p.z - lo.z) / o.slice_height);
        images[s][static_cast<std::size_t>(row) * width + col] = 255;
    }
    for (int s = 0; s < slices; ++s) {
        char name[64];
        std::snprintf(name, sizeof name, "slice_%02d_z%+.2f.pgm", s, lo.z + s * o.slice_height);
        if (!write_pgm((dir / name).string(), width, height, images[s])) return -1;
    }
    return slices;
}

int run(const std::string& scan_path, const std::filesystem::path& out_dir,
        const BaselineOptions& o) {
    std::filesystem::create_directories(out_dir);
    StepTimer timer;

    Cloud::Ptr loaded(new Cloud);
    if (pcl::io::loadPLYFile<pcl::PointXYZ>(scan_path, *loaded) < 0) {
        std::fprintf(stderr, "pcl_dissertation_baseline: cannot read %s\n", scan_path.c_str());
        return 1;
    }
    timer.report("load_ply", loaded->size());

    Cloud::Ptr voxels(new Cloud);
    pcl::VoxelGrid<pcl::PointXYZ> grid;
    grid.setInputCloud(loaded);
    grid.setLeafSize(o.voxel_leaf, o.voxel_leaf, o.voxel_leaf);
    grid.filter(*voxels);
    loaded.reset();
    timer.report("voxel_grid", voxels->size());

    Cloud::Ptr inliers(new Cloud);
    pcl::StatisticalOutlierRemoval<pcl::PointXYZ> sor;
    sor.setInputCloud(voxels);
    sor.setMeanK(o.sor_mean_k);
    sor.setStddevMulThresh(o.sor_stddev_mul);
    sor.filter(*inliers);
    voxels.reset();
    timer.report("outlier_removal", inliers->size());

    pcl::PointCloud<pcl::Normal> normals;
    pcl::NormalEstimationOMP<pcl::PointXYZ, pcl::Normal> ne(o.threads);
    ne.setInputCloud(inliers);
    ne.setSearchMethod(
        pcl::search::KdTree<pcl::PointXYZ>::Ptr(new pcl::search::KdTree<pcl::PointXYZ>));
    ne.setKSearch(o.normal_k);
    ne.compute(normals);
    timer.report("normals_knn50", normals.size());

    Cloud::Ptr vertical(new Cloud);
    vertical->reserve(inliers->size());
    for (std::size_t i = 0; i < inliers->size(); ++i) {
        const float nz = normals[i].normal_z;
        if (std::isfinite(nz) && std::abs(nz) <= o.horizontal_abs_nz)
            vertical->push_back((*inliers)[i]);
    }
    inliers.reset();
    timer.report("remove_horizontal", vertical->size());

    pcl::SACSegmentation<pcl::PointXYZ> seg;
    seg.setOptimizeCoefficients(true);
    seg.setModelType(pcl::SACMODEL_PARALLEL_PLANE);
    seg.setAxis(Eigen::Vector3f::UnitZ());
    seg.setEpsAngle(o.plane_eps_angle_deg * M_PI / 180.0);
    seg.setMethodType(pcl::SAC_RANSAC);
    seg.setDistanceThreshold(o.plane_distance);
    seg.setMaxIterations(o.plane_max_iterations);
    pcl::ExtractIndices<pcl::PointXYZ> extract;
    Cloud walls;
    Cloud::Ptr rest = vertical;
    int planes = 0;
    const double stop_below = o.stop_remaining_share * static_cast<double>(vertical->size());
    while (planes<o.max_planes&& static_cast<double>(rest->size())> stop_below) {
        pcl::PointIndices::Ptr plane(new pcl::PointIndices);
        pcl::ModelCoefficients coefficients;
        seg.setInputCloud(rest);
        seg.segment(*plane, coefficients);
        if (static_cast<int>(plane->indices.size()) < o.min_plane_inliers) break;
        Cloud plane_points;
        Cloud::Ptr remaining(new Cloud);
        extract.setInputCloud(rest);
        extract.setIndices(plane);
        extract.setNegative(false);
        extract.filter(plane_points);
        extract.setNegative(true);
        extract.filter(*remaining);
        walls += plane_points;
        rest = remaining;
        ++planes;
    }
    std::printf("planes %d\n", planes);
    timer.report("vertical_planes", walls.size());

    const int images = write_slices(walls, o, out_dir);
    if (images < 0) {
        std::fprintf(stderr, "pcl_dissertation_baseline: cannot write into %s\n",
                     out_dir.string().c_str());
        return 1;
    }
    std::printf("slices %d\n", images);
    timer.report("slice_images", walls.size());
    timer.report_total();
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 3 && !(argc == 5 && std::string(argv[3]) == "--threads")) {
        std::fprintf(stderr, "usage: pcl_dissertation_baseline SCAN.ply OUTDIR [--threads N]\n");
        return 2;
    }
    BaselineOptions options;
    if (argc == 5) options.threads = std::atoi(argv[4]);
    return run(argv[1], argv[2], options);
}
