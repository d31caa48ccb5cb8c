#include "floorscan/sim/coarse.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <unordered_map>

#include "floorscan/core/error.h"

namespace floorscan::sim {

namespace {

using Index3 = Eigen::Array3i;

// Grid indices relative to a corner below every point stay within 21 bits a side.
std::uint64_t pack(const Index3& i) {
    constexpr std::uint64_t kMask = (1u << 21) - 1;
    return (static_cast<std::uint64_t>(i.x()) & kMask) |
           ((static_cast<std::uint64_t>(i.y()) & kMask) << 21) |
           ((static_cast<std::uint64_t>(i.z()) & kMask) << 42);
}

constexpr int kBlock = 8;  // cells per block side
constexpr int kBlockCells = kBlock * kBlock * kBlock;

struct Block {
    std::array<float, kBlockCells> sdf{};
    std::array<float, kBlockCells> weight{};
};

// A sparse truncated signed distance field in blocks of 8^3 cells.
class Tsdf {
public:
    Tsdf(const Vec3& corner, double voxel) : corner_(corner), voxel_(voxel) {}

    Index3 cell_of(const Vec3& p) const {
        Vec3 q = (p - corner_) / voxel_;
        return {static_cast<int>(std::floor(q.x())), static_cast<int>(std::floor(q.y())),
                static_cast<int>(std::floor(q.z()))};
    }
    Vec3 centre(const Index3& i) const {
        return corner_ + ((i.cast<double>() + 0.5) * voxel_).matrix();
    }

    void update(const Index3& i, float sdf) {
        Block& b = block(i, true);
        int c = cell(i);
        float w = b.weight[c];
        b.sdf[c] = (b.sdf[c] * w + sdf) / (w + 1);
        b.weight[c] = w + 1;
    }
    // False when the cell was never updated.
    bool value(const Index3& i, float* sdf) const {
        if ((i < 0).any()) return false;
        auto it = index_.find(pack(i / kBlock));
        if (it == index_.end()) return false;
        const Block& b = blocks_[it->second];
        int c = cell(i);
        if (b.weight[c] <= 0) return false;
        *sdf = b.sdf[c];
        return true;
    }
    template <typename F>
    void for_each_cell(F&& f) const {
        for (const auto& [key, index] : index_) {
            Index3 base(static_cast<int>(key & ((1u << 21) - 1)),
                        static_cast<int>((key >> 21) & ((1u << 21) - 1)),
                        static_cast<int>((key >> 42) & ((1u << 21) - 1)));
            for (int c = 0; c < kBlockCells; ++c) {
                if (blocks_[index].weight[c] <= 0) continue;
                f(Index3(base * kBlock +
                         Index3(c % kBlock, (c / kBlock) % kBlock, c / (kBlock * kBlock))));
            }
        }
    }

private:
    static int cell(const Index3& i) {
        Index3 m = i - (i / kBlock) * kBlock;
        return m.x() + kBlock * (m.y() + kBlock * m.z());
    }
    Block& block(const Index3& i, bool create) {
        std::uint64_t key = pack(i / kBlock);
        if (key == last_key_ && last_) return *last_;
        auto it = index_.find(key);
        if (it == index_.end()) {
            if (!create) throw ProcessingError("sim", "", "", "fusion grid block missing");
            it = index_.emplace(key, blocks_.size()).first;
            blocks_.emplace_back();
        }
        last_key_ = key;
        last_ = &blocks_[it->second];
        return *last_;
    }

    Vec3 corner_;
    double voxel_;
    std::unordered_map<std::uint64_t, std::size_t> index_;
    std::deque<Block> blocks_;  // stable addresses for the cache below
    std::uint64_t last_key_ = ~std::uint64_t{0};
    Block* last_ = nullptr;
};

void integrate(Tsdf& field, const Vec3& origin, const Vec3& point, const FusionOptions& o) {
    Vec3 ray = point - origin;
    double depth = ray.norm();
    if (depth < 1e-6) return;
    Vec3 dir = ray / depth;
    double step = 0.5 * o.voxel_m;
    Index3 last(-1, -1, -1);
    for (double t = std::max(0.0, depth - o.front_m); t <= depth + o.behind_m; t += step) {
        Index3 i = field.cell_of(origin + t * dir);
        if ((i == last).all() || (i < 0).any()) continue;
        last = i;
        // Distance from the cell centre to the surface along the ray: positive in front.
        double sdf = depth - (field.centre(i) - origin).dot(dir);
        field.update(i, static_cast<float>(std::clamp(sdf, -o.behind_m, o.front_m)));
    }
}

}  // namespace

PointCloud occupancy_voxels(const PointCloud& cloud, double voxel_m, int min_points) {
    if (!(voxel_m > 0)) throw UsageError("sim", "", "--voxel-size", "expected a positive size");
    struct Cell {
        int count = 0;
        Eigen::Vector3d color = Eigen::Vector3d::Zero();
    };
    Bounds3 bounds;
    for (const auto& p : cloud.positions) bounds.extend(p.cast<double>());
    // The grid is aligned with the frame's origin, as mapping software keeps it.
    Vec3 corner = ((bounds.min / voxel_m).array().floor() - 1).matrix() * voxel_m;
    std::unordered_map<std::uint64_t, Cell> cells;
    std::vector<std::uint64_t> order;  // first occupation, so the output is deterministic
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        Vec3 q = (cloud.positions[i].cast<double>() - corner) / voxel_m;
        Index3 k(static_cast<int>(q.x()), static_cast<int>(q.y()), static_cast<int>(q.z()));
        auto [it, fresh] = cells.try_emplace(pack(k));
        if (fresh) order.push_back(it->first);
        ++it->second.count;
        if (!cloud.colors.empty()) {
            for (int a = 0; a < 3; ++a) it->second.color[a] += cloud.colors[i][a];
        }
    }
    PointCloud out;
    out.origin = cloud.origin;
    for (std::uint64_t key : order) {
        const Cell& c = cells.at(key);
        if (c.count < min_points) continue;
        Index3 k(static_cast<int>(key & ((1u << 21) - 1)),
                 static_cast<int>((key >> 21) & ((1u << 21) - 1)),
                 static_cast<int>((key >> 42) & ((1u << 21) - 1)));
        out.positions.push_back(
            (corner + ((k.cast<double>() + 0.5) * voxel_m).matrix()).cast<float>());
        if (!cloud.colors.empty()) {
            Rgb8 mean;
            for (int a = 0; a < 3; ++a)
                mean[a] = static_cast<std::uint8_t>(std::lround(c.color[a] / c.count));
            out.colors.push_back(mean);
        }
    }
    return out;
}

void FusionOptions::validate() const {
    if (!(voxel_m >= 0.01 && voxel_m <= 1.0))
        throw UsageError("sim", "", "--voxel-size", "expected 0.01 to 1 m");
    if (!(front_m > 0 && behind_m > 0))
        throw UsageError("sim", "", "", "fusion truncation distances must be positive");
}

namespace {

const Index3 kAxis[3] = {Index3(1, 0, 0), Index3(0, 1, 0), Index3(0, 0, 1)};

// Surface nets: a vertex in every observed cube (8 observed corner cells) that the surface
// crosses, at the mean of its crossed edges' zero points.
class SurfaceNets {
public:
    explicit SurfaceNets(const Tsdf& field) : field_(field) {}

    TriangleMesh run(const Vec3& shift) {
        field_.for_each_cell([&](const Index3& i) { edges_of(i); });
        for (auto& v : mesh_.vertices) v = (v.cast<double>() + shift).cast<float>();
        return std::move(mesh_);
    }

private:
    // The quads of the grid edges leaving cell i along +x, +y, +z.
    void edges_of(const Index3& i) {
        float a = 0, b = 0;
        if (!field_.value(i, &a)) return;
        for (int axis = 0; axis < 3; ++axis) {
            if (!field_.value(i + kAxis[axis], &b) || (a >= 0) == (b >= 0)) continue;
            const Index3& u = kAxis[(axis + 1) % 3];
            const Index3& w = kAxis[(axis + 2) % 3];
            std::array<Index3, 4> cubes{i, i - u, i - u - w, i - w};
            std::array<std::uint32_t, 4> v;
            bool complete = true;
            for (int k = 0; k < 4 && complete; ++k) complete = vertex(cubes[k], &v[k]);
            if (!complete) continue;
            // (u, w, axis) is right-handed, so this order faces +axis: toward the free side
            // when the neighbour along +axis is in front of the surface.
            if (b < 0) std::swap(v[1], v[3]);
            mesh_.triangles.push_back({v[0], v[1], v[2]});
            mesh_.triangles.push_back({v[0], v[2], v[3]});
        }
    }

    bool vertex(const Index3& cube, std::uint32_t* id) {
        std::uint64_t key = pack(cube);
        auto it = vertices_.find(key);
        if (it != vertices_.end()) {
            *id = it->second;
            return it->second != kNone;
        }
        std::array<float, 8> s;
        for (int c = 0; c < 8; ++c) {
            if (!field_.value(cube + corner(c), &s[c])) {
                vertices_.emplace(key, kNone);
                return false;
            }
        }
        Vec3 sum = Vec3::Zero();
        int crossings = 0;
        for (int c = 0; c < 8; ++c) {
            for (int axis = 0; axis < 3; ++axis) {
                int d = c | (1 << axis);
                if (d == c || (s[c] >= 0) == (s[d] >= 0)) continue;
                double t = s[c] / (s[c] - s[d]);
                Vec3 pc = field_.centre(cube + corner(c)), pd = field_.centre(cube + corner(d));
                sum += pc + t * (pd - pc);
                ++crossings;
            }
        }
        std::uint32_t result = kNone;
        if (crossings > 0) {
            result = static_cast<std::uint32_t>(mesh_.vertices.size());
            mesh_.vertices.push_back((sum / crossings).cast<float>());
        }
        vertices_.emplace(key, result);
        *id = result;
        return result != kNone;
    }

    static Index3 corner(int c) { return Index3(c & 1, (c >> 1) & 1, (c >> 2) & 1); }

    static constexpr std::uint32_t kNone = 0xffffffffu;
    const Tsdf& field_;
    std::unordered_map<std::uint64_t, std::uint32_t> vertices_;
    TriangleMesh mesh_;
};

}  // namespace

TriangleMesh fused_mesh(const PointCloud& cloud, const std::vector<std::uint32_t>& point_origin,
                        const std::vector<Vec3>& origins, const FusionOptions& options) {
    options.validate();
    if (point_origin.size() != cloud.size())
        throw ProcessingError("sim", "", "", "fusion needs the origin of every point");
    // Work near zero: positions are relative to the cloud's origin.
    Bounds3 bounds;
    for (const auto& p : cloud.positions) bounds.extend(p.cast<double>());
    for (const auto& o : origins) bounds.extend(o - cloud.origin);
    if (cloud.empty()) return {};
    double margin = options.front_m + 2 * options.voxel_m;
    Vec3 corner =
        ((bounds.min.array() - margin) / options.voxel_m).floor().matrix() * options.voxel_m;
    Tsdf field(corner, options.voxel_m);
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        if (point_origin[i] >= origins.size()) continue;
        integrate(field, origins[point_origin[i]] - cloud.origin, cloud.positions[i].cast<double>(),
                  options);
    }
    return SurfaceNets(field).run(cloud.origin);
}

}  // namespace floorscan::sim
