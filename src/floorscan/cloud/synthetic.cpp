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

}  // namespace

PointCloud make_synthetic_scan(const SyntheticScene& scene) {
    std::mt19937 rng(scene.seed);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::normal_distribution<double> gauss(0.0, 1.0);
    std::vector<Vec3d> points;
    const double density = 1.0 / (scene.spacing * scene.spacing);
    const double height = scene.ceiling_z - scene.floor_z;
    auto count_for = [&](double area) {
        return static_cast<std::size_t>(std::max(0.0, area * density));
    };
    auto hidden_by_box = [&](const Vec2d& p, double z) {
        for (const auto& box : scene.boxes) {
            if (z < box.height && in_box(box, p, 0.25)) return true;
        }
        return false;
    };

    for (const auto& room : scene.rooms) {
        // Walls: the faces along the room's boundary.
        for (std::size_t i = 0; i < room.size(); ++i) {
            const Vec2d a = room[i];
            const Vec2d b = room[(i + 1) % room.size()];
            const double length = (b - a).norm();
            const Vec2d dir = (b - a) / length;
            for (std::size_t k = 0, n = count_for(length * height); k < n; ++k) {
                double s = unit(rng) * length;
                double z = scene.floor_z + unit(rng) * height;
                Vec2d p = a + s * dir;
                bool in_opening = false;
                for (const auto& o : scene.openings) {
                    double along = (p - o.center).dot(dir);
                    double across = std::abs((p - o.center).dot(Vec2d(-dir.y(), dir.x())));
                    if (std::abs(along) < o.width / 2 && across < o.depth / 2 + 0.05 &&
                        z - scene.floor_z > o.bottom && z - scene.floor_z < o.top) {
                        in_opening = true;
                    }
                }
                if (in_opening || hidden_by_box(p, z - scene.floor_z)) continue;
                points.emplace_back(p.x(), p.y(), z);
            }
        }
        // Floor and ceiling over the polygon's bounding box, kept inside.
        Vec2d lo = room[0], hi = room[0];
        for (const auto& p : room) {
            lo = lo.cwiseMin(p);
            hi = hi.cwiseMax(p);
        }
        double area = (hi - lo).prod();
        for (std::size_t k = 0, n = count_for(area); k < n; ++k) {
            Vec2d p(lo.x() + unit(rng) * (hi.x() - lo.x()), lo.y() + unit(rng) * (hi.y() - lo.y()));
            if (!geometry::point_in_polygon(p, room)) continue;
            points.emplace_back(p.x(), p.y(), scene.ceiling_z);
            bool under_box = false;
            for (const auto& box : scene.boxes) under_box = under_box || in_box(box, p, 0.0);
            if (!under_box) points.emplace_back(p.x(), p.y(), scene.floor_z);
        }
    }
    // Doorway floors between rooms (the strip through the wall).
    for (const auto& o : scene.openings) {
        if (o.bottom > 0) continue;
        for (std::size_t k = 0, n = count_for(o.width * o.depth * 4); k < n; ++k) {
            Vec2d p =
                o.center + Vec2d((unit(rng) - 0.5) * 2 * o.depth, (unit(rng) - 0.5) * 2 * o.depth);
            bool near = false;
            for (const auto& room : scene.rooms) near = near || geometry::point_in_polygon(p, room);
            if (!near) points.emplace_back(p.x(), p.y(), scene.floor_z);
        }
    }
    // Furniture: the top and the four sides of each box.
    for (const auto& box : scene.boxes) {
        Vec2d size = box.max - box.min;
        for (std::size_t k = 0, n = count_for(size.prod()); k < n; ++k) {
            points.emplace_back(box.min.x() + unit(rng) * size.x(),
                                box.min.y() + unit(rng) * size.y(), scene.floor_z + box.height);
        }
        const Vec2d corners[4] = {
            box.min, {box.max.x(), box.min.y()}, box.max, {box.min.x(), box.max.y()}};
        for (int e = 0; e < 4; ++e) {
            Vec2d a = corners[e], b = corners[(e + 1) % 4];
            double length = (b - a).norm();
            for (std::size_t k = 0, n = count_for(length * box.height); k < n; ++k) {
                Vec2d p = a + unit(rng) * (b - a);
                points.emplace_back(p.x(), p.y(), scene.floor_z + unit(rng) * box.height);
            }
        }
    }

    Eigen::Matrix3d rotation =
        (Eigen::AngleAxisd(scene.rotation_deg * M_PI / 180, Eigen::Vector3d::UnitZ()) *
         Eigen::AngleAxisd(scene.tilt_deg * M_PI / 180, Eigen::Vector3d::UnitX()))
            .toRotationMatrix();
    const Vec3d drift_step(scene.drift * std::cos(0.5), scene.drift * std::sin(0.5), 0.0);
    PointCloud cloud;
    cloud.positions.reserve(points.size());
    for (auto p : points) {
        p += scene.noise * Vec3d(gauss(rng), gauss(rng), gauss(rng));
        if (scene.drift > 0 && unit(rng) < 0.5) p += drift_step;
        cloud.positions.push_back((rotation * p + scene.offset).cast<float>());
    }
    return cloud;
}

}  // namespace floorscan::cloud
