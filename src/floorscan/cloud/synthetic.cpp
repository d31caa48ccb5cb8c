#include "floorscan/cloud/synthetic.h"

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "floorscan/core/geometry.h"

namespace floorscan::cloud {

std::vector<Vec2d> rectangle(double x0, double y0, double x1, double y1) {
    return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
}

namespace {

bool in_box(const SyntheticBox& box, const Vec2d& p, double margin) {
    return p.x() >= box.min.x() - margin && p.x() <= box.max.x() + margin &&
           p.y() >= box.min.y() - margin && p.y() <= box.max.y() + margin;
}

// Samples the scene's surfaces uniformly at its spacing, in the order walls, floor and ceiling
// of each room, doorway floors, furniture (one random stream: the same seed, the same cloud).
class Sampler {
public:
    explicit Sampler(const SyntheticScene& scene)
        : scene_(scene),
          rng_(scene.seed),
          density_(1.0 / (scene.spacing * scene.spacing)),
          height_(scene.ceiling_z - scene.floor_z) {}

    PointCloud sample() {
        for (const auto& room : scene_.rooms) {
            for (std::size_t i = 0; i < room.size(); ++i)
                wall(room[i], room[(i + 1) % room.size()]);
            floor_and_ceiling(room);
        }
        for (const auto& o : scene_.openings) doorway_floor(o);
        for (const auto& box : scene_.boxes) furniture(box);
        return finish();
    }

private:
    double unit() { return unit_(rng_); }
    std::size_t count_for(double area) const {
        return static_cast<std::size_t>(std::max(0.0, area * density_));
    }
    bool hidden_by_box(const Vec2d& p, double z) const {
        for (const auto& box : scene_.boxes) {
            if (z < box.height && in_box(box, p, 0.25)) return true;
        }
        return false;
    }
    bool in_opening(const Vec2d& p, const Vec2d& dir, double z) const {
        for (const auto& o : scene_.openings) {
            double along = (p - o.center).dot(dir);
            double across = std::abs((p - o.center).dot(Vec2d(-dir.y(), dir.x())));
            if (std::abs(along) < o.width / 2 && across < o.depth / 2 + 0.05 && z > o.bottom &&
                z < o.top) {
                return true;
            }
        }
        return false;
    }

    // One wall face a -> b, floor to ceiling, less its openings and what furniture hides.
    void wall(const Vec2d& a, const Vec2d& b) {
        const double length = (b - a).norm();
        const Vec2d dir = (b - a) / length;
        for (std::size_t k = 0, n = count_for(length * height_); k < n; ++k) {
            double s = unit() * length;
            double z = scene_.floor_z + unit() * height_;
            Vec2d p = a + s * dir;
            const double above_floor = z - scene_.floor_z;
            if (in_opening(p, dir, above_floor) || hidden_by_box(p, above_floor)) continue;
            points_.emplace_back(p.x(), p.y(), z);
        }
    }

    // Floor and ceiling over the polygon's bounding box, kept inside; no floor under furniture.
    void floor_and_ceiling(const std::vector<Vec2d>& room) {
        Vec2d lo = room[0], hi = room[0];
        for (const auto& p : room) {
            lo = lo.cwiseMin(p);
            hi = hi.cwiseMax(p);
        }
        for (std::size_t k = 0, n = count_for((hi - lo).prod()); k < n; ++k) {
            const double u = unit();
            Vec2d p(lo.x() + u * (hi.x() - lo.x()), lo.y() + unit() * (hi.y() - lo.y()));
            if (!geometry::point_in_polygon(p, room)) continue;
            points_.emplace_back(p.x(), p.y(), scene_.ceiling_z);
            bool under_box = false;
            for (const auto& box : scene_.boxes) under_box = under_box || in_box(box, p, 0.0);
            if (!under_box) points_.emplace_back(p.x(), p.y(), scene_.floor_z);
        }
    }

    // The floor strip through the wall of a doorway between rooms.
    void doorway_floor(const SyntheticOpening& o) {
        if (o.bottom > 0) return;
        for (std::size_t k = 0, n = count_for(o.width * o.depth * 4); k < n; ++k) {
            const double u = unit();
            Vec2d p = o.center + Vec2d((u - 0.5) * 2 * o.depth, (unit() - 0.5) * 2 * o.depth);
            bool near = false;
            for (const auto& room : scene_.rooms)
                near = near || geometry::point_in_polygon(p, room);
            if (!near) points_.emplace_back(p.x(), p.y(), scene_.floor_z);
        }
    }

    // The top and the four sides of a box.
    void furniture(const SyntheticBox& box) {
        Vec2d size = box.max - box.min;
        for (std::size_t k = 0, n = count_for(size.prod()); k < n; ++k) {
            const double u = unit();
            points_.emplace_back(box.min.x() + u * size.x(), box.min.y() + unit() * size.y(),
                                 scene_.floor_z + box.height);
        }
        const Vec2d corners[4] = {
            box.min, {box.max.x(), box.min.y()}, box.max, {box.min.x(), box.max.y()}};
        for (int e = 0; e < 4; ++e) {
            Vec2d a = corners[e], b = corners[(e + 1) % 4];
            double length = (b - a).norm();
            for (std::size_t k = 0, n = count_for(length * box.height); k < n; ++k) {
                Vec2d p = a + unit() * (b - a);
                points_.emplace_back(p.x(), p.y(), scene_.floor_z + unit() * box.height);
            }
        }
    }

    // Noise, drift, then the scene's rotation, tilt and offset.
    PointCloud finish() {
        std::normal_distribution<double> gauss(0.0, 1.0);
        Eigen::Matrix3d rotation =
            (Eigen::AngleAxisd(scene_.rotation_deg * M_PI / 180, Eigen::Vector3d::UnitZ()) *
             Eigen::AngleAxisd(scene_.tilt_deg * M_PI / 180, Eigen::Vector3d::UnitX()))
                .toRotationMatrix();
        const Vec3d drift_step(scene_.drift * std::cos(0.5), scene_.drift * std::sin(0.5), 0.0);
        PointCloud cloud;
        cloud.positions.reserve(points_.size());
        for (auto p : points_) {
            const double gx = gauss(rng_), gy = gauss(rng_), gz = gauss(rng_);
            p += scene_.noise * Vec3d(gx, gy, gz);
            if (scene_.drift > 0 && unit() < 0.5) p += drift_step;
            cloud.positions.push_back((rotation * p + scene_.offset).cast<float>());
        }
        return cloud;
    }

    const SyntheticScene& scene_;
    std::mt19937 rng_;
    std::uniform_real_distribution<double> unit_{0.0, 1.0};
    const double density_;
    const double height_;
    std::vector<Vec3d> points_;
};

}  // namespace

PointCloud make_synthetic_scan(const SyntheticScene& scene) { return Sampler(scene).sample(); }

}  // namespace floorscan::cloud
