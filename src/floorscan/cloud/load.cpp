#include "floorscan/cloud/load.h"

#include <cmath>
#include <condition_variable>
#include <deque>
#include <exception>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "floorscan/cloud/spacing.h"
#include "floorscan/cloud/units.h"
#include "floorscan/cloud/up_axis.h"
#include "floorscan/cloud/voxel.h"
#include "floorscan/core/error.h"
#include "floorscan/core/log.h"
#include "floorscan/core/memory.h"
#include "floorscan/core/threads.h"
#include "floorscan/core/timing.h"
#include "floorscan/io/mesh_sampling.h"

namespace floorscan::cloud {

namespace {

// Points buffered before the units of a scan with unknown units are guessed, so that the
// voxel edge can be set in file units for the rest of the stream.
constexpr std::size_t kProbePoints = 2'000'000;

void append(PointCloud& to, const PointCloud& chunk) {
    if (to.empty()) to.origin = chunk.origin;
    Vec3d shift = chunk.origin - to.origin;
    if (shift.isZero()) {
        to.positions.insert(to.positions.end(), chunk.positions.begin(), chunk.positions.end());
    } else {
        for (const auto& p : chunk.positions) to.positions.push_back(p + shift.cast<float>());
    }
    to.normals.insert(to.normals.end(), chunk.normals.begin(), chunk.normals.end());
    to.colors.insert(to.colors.end(), chunk.colors.begin(), chunk.colors.end());
    to.intensities.insert(to.intensities.end(), chunk.intensities.begin(), chunk.intensities.end());
}

// Adds chunks to a voxel grid on worker threads, one per shard of the grid, while the reader
// parses the next ones: every shard gets the same chunks in the same order, so the result is the
// one of adding them in line.
class GridFeeder {
public:
    explicit GridFeeder(VoxelGrid& grid) : grid_(grid), queues_(grid.shards()) {
        for (unsigned s = 0; s < grid.shards(); ++s) workers_.emplace_back([this, s] { run(s); });
    }
    ~GridFeeder() { stop(false); }
    GridFeeder(const GridFeeder&) = delete;
    GridFeeder& operator=(const GridFeeder&) = delete;

    void push(PointCloud chunk) {
        auto shared = std::make_shared<const PointCloud>(std::move(chunk));
        std::unique_lock<std::mutex> lock(mutex_);
        space_.wait(lock, [&] { return room() || error_; });
        if (error_) std::rethrow_exception(error_);
        for (auto& queue : queues_) queue.push_back(shared);
        ready_.notify_all();
    }
    // Returns once every chunk pushed is in the grid; rethrows what adding one threw.
    void finish() {
        stop(true);
        if (error_) std::rethrow_exception(error_);
    }

private:
    static constexpr std::size_t kQueued = 4;  // chunks waiting, bounding the memory held

    bool room() const {
        for (const auto& queue : queues_) {
            if (queue.size() >= kQueued) return false;
        }
        return true;
    }
    void stop(bool drain) {
        {
            std::lock_guard<std::mutex> lock(mutex_);
            if (!drain) {
                for (auto& queue : queues_) queue.clear();
            }
            done_ = true;
        }
        ready_.notify_all();
        for (auto& worker : workers_) {
            if (worker.joinable()) worker.join();
        }
    }
    void run(unsigned shard) {
        auto& queue = queues_[shard];
        while (true) {
            std::shared_ptr<const PointCloud> chunk;
            {
                std::unique_lock<std::mutex> lock(mutex_);
                ready_.wait(lock, [&] { return !queue.empty() || done_ || error_; });
                if (queue.empty() || error_) return;
                chunk = std::move(queue.front());
                queue.pop_front();
            }
            space_.notify_one();
            try {
                grid_.add_to_shard(shard, *chunk);
            } catch (...) {
                std::lock_guard<std::mutex> lock(mutex_);
                if (!error_) error_ = std::current_exception();
                for (auto& q : queues_) q.clear();
                space_.notify_all();
                ready_.notify_all();
                return;
            }
        }
    }

    VoxelGrid& grid_;
    std::mutex mutex_;
    std::condition_variable ready_, space_;
    std::vector<std::deque<std::shared_ptr<const PointCloud>>> queues_;
    bool done_ = false;
    std::exception_ptr error_;
    std::vector<std::thread> workers_;  // last: start once the members above exist
};

class LoadSink : public io::PointSink {
public:
    LoadSink(double voxel_m, double known_scale) : voxel_m_(voxel_m), scale_(known_scale) {}

    void begin(const io::FileInfo& info) override {
        if (scale_ <= 0 && info.unit_to_m && *info.unit_to_m > 0) scale_ = *info.unit_to_m;
        if (voxel_m_ > 0 && scale_ > 0) start_grid(voxel_m_ / scale_);
        if (voxel_m_ <= 0 && info.declared_points > 0 && info.declared_points < (1ull << 32)) {
            reserve_huge(buffer_.positions, info.declared_points);
        }
    }
    void consume(const PointCloud& chunk) override {
        if (grid_) {
            add(chunk);
            return;
        }
        append(buffer_, chunk);
        if (voxel_m_ > 0 && buffer_.size() >= kProbePoints) {
            UnitsGuess guess = detect_units(buffer_, 0.0);
            provisional_ = guess.scale_to_m;
            log::verbose(log::str("voxel grid: units look like ", guess.units, " (", guess.evidence,
                                  ") after ", buffer_.size(), " points"));
            start_grid(voxel_m_ / provisional_);
            if (feeder_) {
                feeder_->push(std::move(buffer_));
            } else {
                grid_->add(buffer_);
            }
            buffer_ = PointCloud{};
        }
    }
    void mesh(TriangleMesh&& mesh) override { mesh_ = std::move(mesh); }

    double scale() const { return scale_; }
    double provisional() const { return provisional_; }
    bool voxelized() const { return grid_.has_value(); }
    PointCloud take_points() {
        if (feeder_) {
            feeder_->finish();
            feeder_.reset();
        }
        return grid_ ? grid_->take() : std::move(buffer_);
    }
    std::optional<TriangleMesh>& mesh_data() { return mesh_; }

private:
    void start_grid(double voxel) {
        // One shard per core: the reader's parsing is light beside the hashing.
        const int threads = thread_count();
        grid_.emplace(voxel, static_cast<unsigned>(threads));
        if (threads > 1) feeder_ = std::make_unique<GridFeeder>(*grid_);
    }
    void add(const PointCloud& chunk) {
        if (feeder_) {
            feeder_->push(chunk);  // a copy: the reader reuses its chunk
        } else {
            grid_->add(chunk);
        }
    }

    double voxel_m_;
    double scale_;
    double provisional_ = 0;
    std::optional<VoxelGrid> grid_;
    std::unique_ptr<GridFeeder> feeder_;  // after grid_: stops before the grid goes
    PointCloud buffer_;
    std::optional<TriangleMesh> mesh_;
};

// A mesh's surface as points at mesh_spacing_m (file units scaled by `known` m per unit),
// within the sampling budget, downsampled like a scan.
PointCloud sample_surface(const TriangleMesh& mesh, double known, const LoadOptions& options,
                          const std::string& path) {
    io::MeshSamplingOptions sampling;
    sampling.spacing = options.mesh_spacing_m / known;
    sampling.max_samples = options.mesh_max_samples;
    sampling.max_widening = options.mesh_max_widening;
    PointCloud cloud;
    try {
        cloud = io::sample_mesh(mesh, sampling);
    } catch (const InputError& e) {
        throw InputError("cloud", path, "", e.detail());
    }
    if (cloud.empty()) {
        // A mesh smaller than one sample keeps its vertices.
        log::warn(log::str(path, ": the mesh area is below one sample at ", options.mesh_spacing_m,
                           " m spacing; using its vertices"));
        for (const auto& v : mesh.vertices) {
            if (v.allFinite()) cloud.positions.push_back(v);
        }
    }
    if (options.voxel_m > 0) cloud = voxel_downsample(cloud, options.voxel_m / known);
    return cloud;
}

// The mirror applied before levelling: the axes the file stores mirrored, else the third axis
// of a left-handed frame, else none.
Eigen::Matrix3d handedness_of(const io::FileInfo& info) {
    Eigen::Matrix3d h = Eigen::Matrix3d::Identity();
    const auto& mirrored = info.mirrored_axes;
    if (mirrored[0] || mirrored[1] || mirrored[2]) {
        for (int k = 0; k < 3; ++k) h(k, k) = mirrored[static_cast<std::size_t>(k)] ? -1 : 1;
    } else if (info.left_handed) {
        h(2, 2) = -1;
    }
    return h;
}

std::string handedness_evidence(const io::FileInfo& info) {
    const auto& mirrored = info.mirrored_axes;
    if (mirrored[0] || mirrored[1] || mirrored[2])
        return "; mirrored axes (negative scale factors) negated first";
    return info.left_handed ? "; left-handed input: third axis negated first" : "";
}

}  // namespace

void LoadOptions::validate() const {
    if (units != "auto") unit_scale(units);
    if (up != "auto") up_rotation(up);
    if (!(mesh_spacing_m > 0) || !std::isfinite(mesh_spacing_m) || mesh_spacing_m > 10) {
        throw UsageError("cloud", "", "", "mesh spacing must be in (0, 10] m");
    }
    if (mesh_max_samples == 0 || !(mesh_max_widening >= 1)) {
        throw UsageError("cloud", "", "", "the mesh sampling budget must be positive");
    }
    if (!(voxel_m >= 0) || !std::isfinite(voxel_m) || voxel_m > 10) {
        throw UsageError("cloud", "", "", "voxel size must be in [0, 10] m (0 = off)");
    }
}

UpPrior up_prior_of(io::Format format) {
    UpPrior prior;
    if (format == io::Format::kLas || format == io::Format::kLaz || format == io::Format::kE57 ||
        format == io::Format::kPcd) {
        prior.z_axis_factor = 1.25;
        prior.z_sign = 0.5;
        prior.why = std::string(io::format_name(format)) + " files from scanners are z up";
    }
    return prior;
}

namespace {

// The units the caller set or the file declares; 0 m per unit when neither (detected later).
double known_units(const LoadOptions& options, LoadedScan& out) {
    if (options.units != "auto") {
        out.units = options.units;
        out.units_evidence = "set by the caller";
        return unit_scale(options.units);
    }
    if (!out.info.unit_to_m || !(*out.info.unit_to_m > 0)) return 0.0;
    const double known = *out.info.unit_to_m;
    out.units = "declared";
    out.units_evidence =
        out.info.unit_evidence.empty() ? "declared by the file" : out.info.unit_evidence;
    for (const char* u : {"m", "cm", "mm", "in", "ft"}) {
        if (std::abs(unit_scale(u) - known) < 1e-12) out.units = u;
    }
    return known;
}

void take_units_guess(const UnitsGuess& guess, const std::string& suffix, LoadedScan& out) {
    out.units = guess.units;
    out.units_evidence = guess.evidence + suffix;
}

// A mesh's surface samples (units detected from its vertices when unknown).
PointCloud mesh_points(TriangleMesh& mesh, double& known, const LoadOptions& options,
                       const std::string& path, LoadedScan& out) {
    out.from_mesh = true;
    if (known <= 0) {
        PointCloud vertices;
        vertices.positions = mesh.vertices;
        UnitsGuess guess = detect_units(vertices, 0.0);
        known = guess.scale_to_m;
        take_units_guess(guess, " (mesh vertices)", out);
    }
    for (const char* field : {"nx", "ny", "nz"}) out.info.fields.push_back(field);
    return sample_surface(mesh, known, options, path);
}

// The points read (units detected from them and their spacing when unknown), downsampled;
// `spacing` is their median spacing in file units when it was measured, else 0.
PointCloud scan_points(LoadSink& sink, double& known, double& spacing, const LoadOptions& options,
                       const std::string& path, LoadedScan& out) {
    const bool voxelized = sink.voxelized();
    PointCloud cloud = sink.take_points();
    if (!voxelized && (known <= 0 || options.estimate_spacing)) {
        spacing = median_spacing(cloud.positions, 20000, 1000000);
    }
    if (known <= 0) {
        UnitsGuess guess = detect_units(cloud, spacing);
        known = guess.scale_to_m;
        take_units_guess(guess, "", out);
        if (sink.provisional() > 0 && std::abs(sink.provisional() - known) > 1e-12) {
            log::warn(log::str(path,
                               ": the voxel grid was sized for other units than the ones finally "
                               "detected (",
                               out.units, "); voxel size is off by ", known / sink.provisional()));
        }
    }
    if (options.voxel_m > 0 && !voxelized) {
        cloud = voxel_downsample(cloud, options.voxel_m / known);
        spacing = 0;
    }
    return cloud;
}

// Metres and a right-handed frame: the file's mirrored axes undone, the units applied.
void to_metres(PointCloud& cloud, double known, LoadedScan& out) {
    out.scale_to_m = known;
    out.origin_in_input = cloud.origin;
    out.handedness = handedness_of(out.info);
    Eigen::Matrix3f pre = (out.handedness * known).cast<float>();
    for (auto& p : cloud.positions) p = pre * p;
    for (auto& n : cloud.normals) n = out.handedness.cast<float>() * n;
    cloud.origin = out.handedness * known * cloud.origin;
}

// The up direction detected from the scan, unless the caller or the file gives it.
void decide_up(const PointCloud& cloud, const LoadOptions& options, const std::string& path,
               LoadedScan& out) {
    if (options.up != "auto") {
        out.up_axis = options.up;
        out.up_rotation = up_rotation(options.up);
        out.up_evidence = "set by the caller";
        return;
    }
    UpGuess up = detect_up_axis(cloud, up_prior_of(out.info.format));
    out.up_axis = up.axis;
    out.up_rotation = up.rotation;
    out.up_evidence = up.evidence;
    out.up_confidence = up.confidence;
    if (const std::string& declared = out.info.declared_up; !declared.empty()) {
        // A format's own declaration (glTF: y up by its specification) outweighs the floor and
        // ceiling peaks, which a corridor's long walls can outweigh; both are reported.
        out.up_axis = declared;
        out.up_rotation = up_rotation(declared);
        out.up_confidence = 1.0;
        out.up_evidence = "declared " + declared + " by the file (" +
                          out.info.declared_up_evidence + "); detected " + up.axis + ": " +
                          up.evidence;
        if (up.axis != declared) {
            log::warn(log::str(path, ": the file declares ", declared, " up, the scan looks ",
                               up.axis, " up; using ", declared, " (--up overrides)"));
        }
    } else if (up.ambiguous) {
        log::warn(log::str(path, ": the up direction is a close call (", up.axis, ", confidence ",
                           up.confidence,
                           "): check the plan, or give it with --up (e.g. --up +z, --up -y, --up "
                           "0,0.7,0.7)"));
    }
}

// Turns the cloud so that up is +z; plan_from_input is the whole map from the file's frame.
void level(PointCloud& cloud, LoadedScan& out) {
    out.up_evidence += handedness_evidence(out.info);
    Eigen::Matrix3f rot = out.up_rotation.cast<float>();
    for (auto& p : cloud.positions) p = rot * p;
    for (auto& n : cloud.normals) n = rot * n;
    cloud.origin = out.up_rotation * cloud.origin;
    out.plan_from_input = out.up_rotation * out.scale_to_m * out.handedness;
}

}  // namespace

LoadedScan load_scan(const std::string& path, const LoadOptions& options) {
    options.validate();
    Stopwatch watch;
    LoadedScan out;
    const double caller_units = options.units == "auto" ? 0.0 : unit_scale(options.units);
    LoadSink sink(options.voxel_m, caller_units);
    out.info = io::read_points(path, sink, {});
    double known = known_units(options, out);

    double spacing = 0;  // file units
    auto& mesh = sink.mesh_data();
    PointCloud cloud;
    if (mesh && !mesh->triangles.empty()) {
        cloud = mesh_points(*mesh, known, options, path, out);
        mesh.reset();
    } else {
        cloud = scan_points(sink, known, spacing, options, path, out);
    }
    if (cloud.empty()) {
        throw InputError("cloud", path, "",
                         "no valid points (" + std::to_string(out.info.dropped_invalid) +
                             " dropped as NaN/Inf)");
    }
    to_metres(cloud, known, out);
    decide_up(cloud, options, path, out);
    level(cloud, out);

    // A spacing measured on `cloud` before scaling and levelling is kept: both are similarities,
    // so nearest-neighbour distances only scale.
    if (spacing <= 0 && options.estimate_spacing) {
        spacing = median_spacing(cloud.positions, 20000, 1000000) / known;
    }
    out.spacing_m = spacing * known;
    out.cloud = std::move(cloud);
    out.read_seconds = watch.seconds();
    return out;
}

}  // namespace floorscan::cloud
