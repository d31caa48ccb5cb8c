#include "floorscan/sim/capture.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <functional>
#include <random>

#include "floorscan/core/error.h"
#include "floorscan/core/geometry.h"
#include "floorscan/core/log.h"
#include "floorscan/core/threads.h"
#include "floorscan/sim/depth_noise.h"

namespace floorscan::sim {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
// m: no sensor stop under a lower ceiling (an attic's eaves), and every stop at least
// kStopHeadroom below the ceiling.
constexpr double kLowestStopCeiling = 1.5;
constexpr double kStopHeadroom = 0.25;
// Rooms up to 36 m^2 get 2-6 stops; a hall gets one per this many m^2 beyond.
constexpr double kHallAreaPerStop = 10.0;

std::uint64_t splitmix(std::uint64_t x) {
    x += 0x9e3779b97f4a7c15ULL;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
    return x ^ (x >> 31);
}

std::uint64_t stream_seed(std::uint64_t seed, std::uint64_t salt, std::uint64_t index) {
    return splitmix(splitmix(seed ^ splitmix(salt)) + index);
}

double uniform(std::mt19937_64& rng, double a, double b) {
    return std::uniform_real_distribution<double>(a, b)(rng);
}

bool is_tls(const NoiseModel& m) { return m.kind == SensorKind::kTls; }

// Stops inside one room, spread by farthest-point sampling over free floor.
std::vector<Vec2> room_stops(const Scene& scene, const SceneRoom& room, std::size_t count) {
    Eigen::AlignedBox2d box;
    for (const auto& p : room.polygon) box.extend(p);
    const auto& obstacles = scene.obstacles[room.level];
    std::vector<Vec2> candidates;
    for (double clearance : {0.45, 0.25, 0.1}) {
        for (double x = box.min().x() + 0.1; x < box.max().x(); x += 0.2) {
            for (double y = box.min().y() + 0.1; y < box.max().y(); y += 0.2) {
                Vec2 p(x, y);
                if (!geometry::point_in_polygon(p, room.polygon) ||
                    geometry::distance_to_boundary(p, room.polygon) < clearance ||
                    room.ceiling_height_at(p) < kLowestStopCeiling)
                    continue;
                bool blocked = std::any_of(obstacles.begin(), obstacles.end(), [&](const auto& o) {
                    return geometry::point_in_polygon(p, o) ||
                           geometry::distance_to_boundary(p, o) < 0.6 * clearance;
                });
                if (!blocked) candidates.push_back(p);
            }
        }
        if (!candidates.empty()) break;
    }
    if (candidates.empty()) return {};
    Vec2 centre = Vec2::Zero();
    for (const auto& c : candidates) centre += c;
    centre /= static_cast<double>(candidates.size());
    std::vector<Vec2> stops;
    std::vector<double> dist(candidates.size(), 1e300);
    std::size_t pick = 0;
    for (std::size_t i = 0; i < candidates.size(); ++i) {
        if ((candidates[i] - centre).norm() < (candidates[pick] - centre).norm()) pick = i;
    }
    while (stops.size() < count) {
        stops.push_back(candidates[pick]);
        for (std::size_t i = 0; i < candidates.size(); ++i)
            dist[i] = std::min(dist[i], (candidates[i] - candidates[pick]).norm());
        pick = static_cast<std::size_t>(std::max_element(dist.begin(), dist.end()) - dist.begin());
        if (dist[pick] < 0.8) break;
    }
    return stops;
}

struct Frame {
    std::size_t stop = 0;
    Eigen::Matrix3d world_from_camera =
        Eigen::Matrix3d::Identity();    // columns: right, down, forward
    double azimuth0 = 0, azimuth1 = 0;  // TLS sectors, radians
    double density = 1;
};

struct FrameOut {
    std::size_t stop = 0;
    std::vector<Vec3f> points;
    std::vector<Rgb8> colors;
    std::vector<std::uint32_t> triangles;  // kNoTriangle for strays and flying pixels
};

constexpr std::uint32_t kNoTriangle = 0xffffffffu;

Rgb8 surface_color(const Triangle& t) {
    switch (t.kind) {
        case SurfaceKind::kWall:
            return {208, 204, 196};
        case SurfaceKind::kFloor:
            return {150, 118, 86};
        case SurfaceKind::kCeiling:
            return {238, 238, 232};
        case SurfaceKind::kDoorLeaf:
            return {160, 110, 64};
        case SurfaceKind::kSlab:
            return {140, 140, 140};
        case SurfaceKind::kStair:
            return {176, 150, 120};
        case SurfaceKind::kFurniture: {
            static constexpr Rgb8 kPalette[] = {{90, 110, 160},  {170, 80, 70},  {200, 170, 90},
                                                {100, 150, 110}, {130, 90, 140}, {90, 90, 90}};
            return kPalette[t.object % 6];
        }
    }
    return {200, 200, 200};
}

struct Drift {
    Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
    Vec3 pivot = Vec3::Zero();
    Vec3 shift = Vec3::Zero();
    Vec3 apply(const Vec3& p) const { return rotation * (p - pivot) + pivot + shift; }
};

class Capturer {
public:
    Capturer(const Scene& scene, const CaptureOptions& options)
        : scene_(scene), options_(options), model_(noise_model(options.sensor)) {
        stops_ = plan_walk(scene, options.sensor, options.seed);
        if (stops_.empty())
            throw ProcessingError("sim", "", "", "no room has space for a sensor position");
        make_frames();
        make_drift();
    }

    // Casts about `rays` rays and returns the frames' points in order.
    std::vector<FrameOut> run(double rays, std::uint64_t salt, std::vector<std::uint8_t>* seen) {
        std::vector<FrameOut> out(frames_.size());
        double per_frame = rays / static_cast<double>(frames_.size());
        int threads = std::max(1, thread_count());
#pragma omp parallel for schedule(dynamic) num_threads(threads)
        for (std::ptrdiff_t i = 0; i < static_cast<std::ptrdiff_t>(frames_.size()); ++i) {
            std::mt19937_64 rng(stream_seed(options_.seed, salt, static_cast<std::uint64_t>(i)));
            out[i].stop = frames_[i].stop;
            shoot(frames_[i], per_frame * frames_[i].density, rng, out[i]);
        }
        if (seen) {
            for (const auto& f : out) {
                for (auto t : f.triangles) {
                    if (t != kNoTriangle) (*seen)[t] = 1;
                }
            }
        }
        return out;
    }

    const std::vector<SensorStop>& stops() const { return stops_; }
    Vec3 drifted_stop(std::size_t s) const {
        return drift_[stops_[s].segment].apply(stops_[s].position);
    }
    std::size_t segments() const { return drift_.size(); }

private:
    void make_frames() {
        std::mt19937_64 rng(stream_seed(options_.seed, 11, 0));
        for (std::size_t s = 0; s < stops_.size(); ++s) {
            if (is_tls(model_)) {
                constexpr int kSectors = 24;
                for (int k = 0; k < kSectors; ++k) {
                    Frame f;
                    f.stop = s;
                    f.azimuth0 = 2 * kPi * k / kSectors;
                    f.azimuth1 = 2 * kPi * (k + 1) / kSectors;
                    frames_.push_back(f);
                }
                continue;
            }
            double hfov = 2 * std::atan(0.5 * model_.width_px / model_.focal_px);
            int yaws = static_cast<int>(std::ceil(2 * kPi / (0.75 * hfov)));
            double yaw0 = uniform(rng, 0, 2 * kPi);
            for (double pitch_deg : {-38.0, 0.0, 36.0}) {
                for (int k = 0; k < yaws; ++k) {
                    double yaw = yaw0 + 2 * kPi * k / yaws + uniform(rng, -0.05, 0.05);
                    double pitch = (pitch_deg + uniform(rng, -4, 4)) * kDeg;
                    double roll = uniform(rng, -2, 2) * kDeg;
                    Vec3 fwd(std::cos(pitch) * std::cos(yaw), std::cos(pitch) * std::sin(yaw),
                             std::sin(pitch));
                    Vec3 right(std::sin(yaw), -std::cos(yaw), 0);
                    Vec3 down = fwd.cross(right);
                    Eigen::Matrix3d r;
                    r.col(0) = std::cos(roll) * right + std::sin(roll) * down;
                    r.col(1) = -std::sin(roll) * right + std::cos(roll) * down;
                    r.col(2) = fwd;
                    Frame f;
                    f.stop = s;
                    f.world_from_camera = r;
                    frames_.push_back(f);
                }
            }
        }
        // Density varies from frame to frame (hand speed, exposure) around a mean of 1.
        double v = std::clamp(options_.density_variation, 0.0, 1.0);
        for (auto& f : frames_) f.density = 1 + v * uniform(rng, -1, 1);
    }

    void make_drift() {
        std::size_t segments = 0;
        for (const auto& s : stops_) segments = std::max(segments, s.segment + 1);
        drift_.resize(segments);
        std::mt19937_64 rng(stream_seed(options_.seed, 12, 0));
        for (std::size_t k = 0; k < segments; ++k) {
            double yaw = std::normal_distribution<double>(0, 0.5 * kDeg)(rng);
            double heading = uniform(rng, 0, 2 * kPi);
            double shift = uniform(rng, 0.01, 0.03);
            double dz = std::normal_distribution<double>(0, 0.003)(rng);
            if (k == 0 || options_.drift <= 0) continue;
            Drift& d = drift_[k];
            double a = yaw * options_.drift;
            d.rotation = Eigen::AngleAxisd(a, Vec3::UnitZ()).toRotationMatrix();
            d.shift =
                options_.drift * Vec3(shift * std::cos(heading), shift * std::sin(heading), dz);
            for (const auto& s : stops_) {
                if (s.segment == k) {
                    d.pivot = s.position;
                    break;
                }
            }
        }
    }

    void shoot(const Frame& frame, double rays, std::mt19937_64& rng, FrameOut& out) const {
        const SensorStop& stop = stops_[frame.stop];
        const Vec3& origin = stop.position;
        int gw, gh;
        bool tls = is_tls(model_);
        double el0 = -60 * kDeg, el1 = 88 * kDeg;
        if (tls) {
            double aspect = (frame.azimuth1 - frame.azimuth0) / (el1 - el0);
            gw = std::max(1, static_cast<int>(std::lround(std::sqrt(rays * aspect))));
            gh = std::max(1, static_cast<int>(std::lround(rays / gw)));
        } else {
            double aspect = static_cast<double>(model_.width_px) / model_.height_px;
            gw = std::clamp(static_cast<int>(std::lround(std::sqrt(rays * aspect))), 1,
                            model_.width_px);
            gh = std::clamp(static_cast<int>(std::lround(rays / gw)), 1, model_.height_px);
        }
        std::size_t n = static_cast<std::size_t>(gw) * gh;
        std::vector<Vec3> dirs(n);
        std::vector<double> truth(n, std::nan("")), depth(n, std::nan(""));
        std::vector<std::uint32_t> tri(n, kNoTriangle);
        std::vector<std::uint8_t> stray(n, 0);
        double exit_limit = scene_.bounds.sizes().norm() + 1;
        for (int j = 0; j < gh; ++j) {
            for (int i = 0; i < gw; ++i) {
                std::size_t k = static_cast<std::size_t>(j) * gw + i;
                double su = (i + uniform(rng, 0.05, 0.95)) / gw,
                       sv = (j + uniform(rng, 0.05, 0.95)) / gh;
                Vec3 d;
                if (tls) {
                    double az = frame.azimuth0 + su * (frame.azimuth1 - frame.azimuth0);
                    double el = el1 - sv * (el1 - el0);
                    d = Vec3(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az),
                             std::sin(el));
                } else {
                    double x = (su * model_.width_px - 0.5 * model_.width_px) / model_.focal_px;
                    double y = (sv * model_.height_px - 0.5 * model_.height_px) / model_.focal_px;
                    d = frame.world_from_camera * Vec3(x, y, 1.0);
                }
                dirs[k] = d;
                RayHit hit;
                if (scene_.bvh.intersect(origin, d, 1e-4, model_.max_range_m + 1.0, hit)) {
                    truth[k] = hit.t;
                    tri[k] = hit.triangle;
                } else if (options_.window_returns > 0 &&
                           !scene_.bvh.intersect(origin, d, 1e-4, exit_limit, hit)) {
                    // Left the building (through a window or an outside door): maybe something out
                    // there.
                    if (uniform(rng, 0, 1) < options_.window_returns) {
                        truth[k] = exit_distance(origin, d) + uniform(rng, 0.5, 6.0) / d.norm();
                        stray[k] = 1;
                    }
                }
            }
        }
        for (std::size_t k = 0; k < n; ++k) {
            if (std::isnan(truth[k])) continue;
            double z = model_.sample(truth[k], rng);
            if (!std::isnan(z) && options_.outliers > 0 &&
                uniform(rng, 0, 1) < 0.5 * options_.outliers) {
                z = uniform(rng, std::max(0.2, model_.min_range_m), z);
            }
            depth[k] = z;
        }
        if (model_.kind == SensorKind::kPhoneLidar) smooth(depth, gw, gh);
        auto emit = [&](std::size_t k, double z, std::uint32_t t, Rgb8 color) {
            Vec3 p = drift_[stop.segment].apply(origin + z * dirs[k]);
            out.points.push_back(p.cast<float>());
            out.colors.push_back(color);
            out.triangles.push_back(t);
        };
        for (std::size_t k = 0; k < n; ++k) {
            if (std::isnan(depth[k])) continue;
            if (stray[k]) {
                emit(k, depth[k], kNoTriangle, Rgb8{92, 140, 82});
            } else {
                emit(k, depth[k], tri[k], surface_color(scene_.triangles[tri[k]]));
            }
        }
        if (model_.kind == SensorKind::kKinectV2) {
            // Time-of-flight pixels straddling a depth edge mix both returns (flying pixels).
            for (int j = 0; j < gh; ++j) {
                for (int i = 0; i < gw; ++i) {
                    std::size_t k = static_cast<std::size_t>(j) * gw + i;
                    if (std::isnan(depth[k])) continue;
                    for (std::size_t m : {k + 1, k + static_cast<std::size_t>(gw)}) {
                        if ((m == k + 1 && i + 1 >= gw) || m >= n || std::isnan(depth[m])) continue;
                        if (std::abs(depth[m] - depth[k]) > 0.1 && uniform(rng, 0, 1) < 0.35) {
                            double z = depth[k] + uniform(rng, 0.1, 0.9) * (depth[m] - depth[k]);
                            emit(k, z, kNoTriangle, Rgb8{128, 128, 128});
                        }
                    }
                }
            }
        }
    }

    // Phone depth maps are upsampled and filtered: average neighbours of similar depth.
    static void smooth(std::vector<double>& depth, int gw, int gh) {
        std::vector<double> out = depth;
        for (int j = 0; j < gh; ++j) {
            for (int i = 0; i < gw; ++i) {
                double c = depth[static_cast<std::size_t>(j) * gw + i];
                if (std::isnan(c)) continue;
                double sum = 0;
                int count = 0;
                for (int dj = -1; dj <= 1; ++dj) {
                    for (int di = -1; di <= 1; ++di) {
                        int x = i + di, y = j + dj;
                        if (x < 0 || y < 0 || x >= gw || y >= gh) continue;
                        double v = depth[static_cast<std::size_t>(y) * gw + x];
                        if (!std::isnan(v) && std::abs(v - c) < 0.05) sum += v, ++count;
                    }
                }
                out[static_cast<std::size_t>(j) * gw + i] = sum / count;
            }
        }
        depth.swap(out);
    }

    // Ray parameter at which the ray leaves the scene's bounding box.
    double exit_distance(const Vec3& origin, const Vec3& d) const {
        double leave = 1e300;
        for (int a = 0; a < 3; ++a) {
            if (std::abs(d[a]) < 1e-12) continue;
            double t =
                ((d[a] > 0 ? scene_.bounds.max()[a] : scene_.bounds.min()[a]) - origin[a]) / d[a];
            leave = std::min(leave, t);
        }
        return std::max(0.0, leave);
    }

    const Scene& scene_;
    const CaptureOptions& options_;
    const NoiseModel& model_;
    std::vector<SensorStop> stops_;
    std::vector<Frame> frames_;
    std::vector<Drift> drift_;
};

}  // namespace

void CaptureOptions::validate() const {
    noise_model(sensor);
    if (points < 100 || points > 200000000)
        throw UsageError("sim", "", "--points", "expected 100 to 200000000 points");
    if (!(drift >= 0 && drift <= 20)) throw UsageError("sim", "", "--drift", "expected 0 to 20");
    if (!(outliers >= 0 && outliers <= 0.5))
        throw UsageError("sim", "", "--outliers", "expected a share from 0 to 0.5");
    if (!(window_returns >= 0 && window_returns <= 1))
        throw UsageError("sim", "", "--window-returns", "expected 0 to 1");
    if (!(density_variation >= 0 && density_variation <= 1)) {
        throw UsageError("sim", "", "--density-variation", "expected 0 to 1");
    }
}

std::vector<SensorStop> plan_walk(const Scene& scene, const std::string& sensor,
                                  std::uint64_t seed) {
    const NoiseModel& model = noise_model(sensor);
    std::mt19937_64 rng(stream_seed(seed, 10, 0));
    std::vector<SensorStop> stops;
    std::vector<bool> visited(scene.rooms.size(), false);
    std::size_t segment = 0;
    auto height = [&](std::size_t level) {
        double h = is_tls(model) ? uniform(rng, 1.4, 1.6) : uniform(rng, 1.0, 1.6);
        return scene.level_floor_z[level] + h;
    };
    auto add = [&](const Vec2& p, std::size_t level, const SceneRoom* room) {
        double z = height(level);
        if (room) {
            z = std::min(z,
                         scene.level_floor_z[level] + room->ceiling_height_at(p) - kStopHeadroom);
        }
        stops.push_back({Vec3(p.x(), p.y(), z), segment});
    };
    // Depth-first through the doorways: every room entered starts a new walk segment.
    std::function<void(std::size_t)> visit = [&](std::size_t r) {
        visited[r] = true;
        const SceneRoom& room = scene.rooms[r];
        double area = 0;
        for (std::size_t i = 0, n = room.polygon.size(); i < n; ++i) {
            area += room.polygon[i].x() * room.polygon[(i + 1) % n].y() -
                    room.polygon[(i + 1) % n].x() * room.polygon[i].y();
        }
        area = std::abs(area) / 2;
        std::size_t most =
            std::max<std::size_t>(6, static_cast<std::size_t>(area / kHallAreaPerStop));
        std::size_t count =
            is_tls(model)
                ? (area > 30 ? std::max<std::size_t>(2, static_cast<std::size_t>(area / 80)) : 1)
                : std::clamp<std::size_t>(1 + static_cast<std::size_t>(area / 6), 2, most);
        for (const auto& p : room_stops(scene, room, count)) add(p, room.level, &room);
        for (const auto& door : scene.doors) {
            int other = door.room_left == static_cast<int>(r)    ? door.room_right
                        : door.room_right == static_cast<int>(r) ? door.room_left
                                                                 : -1;
            if (other < 0 || visited[other] || !scene.rooms[other].scanned) continue;
            if (!is_tls(model)) {
                double side = door.room_left == static_cast<int>(r) ? 1 : -1;
                add(door.center + side * (0.5 * door.thickness + 0.3) * door.normal, door.level,
                    nullptr);
                ++segment;
                add(door.center - side * (0.5 * door.thickness + 0.3) * door.normal, door.level,
                    nullptr);
            } else {
                ++segment;
            }
            visit(static_cast<std::size_t>(other));
            ++segment;
        }
    };
    for (std::size_t r = 0; r < scene.rooms.size(); ++r) {
        if (visited[r] || !scene.rooms[r].scanned) continue;
        visit(r);
        ++segment;
    }
    // Segment numbers are dense from 0, in walk order.
    std::size_t next = 0;
    std::size_t last = static_cast<std::size_t>(-1);
    for (auto& s : stops) {
        if (s.segment != last) {
            last = s.segment;
            ++next;
        }
        s.segment = next - 1;
    }
    return stops;
}

CaptureResult capture_scene(const Scene& scene, const CaptureOptions& options) {
    options.validate();
    Capturer capturer(scene, options);
    std::size_t box_outliers = static_cast<std::size_t>(0.5 * options.outliers * options.points);
    std::size_t wanted = options.points - box_outliers;
    // A sparse pilot pass measures how many rays return a point, so that the real pass casts about
    // the right number.
    double pilot_rays = std::max(3000.0, 0.03 * wanted);
    std::size_t pilot_points = 0;
    for (const auto& f : capturer.run(pilot_rays, 1, nullptr)) pilot_points += f.points.size();
    double yield = std::max(0.02, static_cast<double>(pilot_points) / pilot_rays);
    double rays = 1.06 * wanted / yield;

    CaptureResult result;
    result.seen.assign(scene.triangles.size(), 0);
    auto frames = capturer.run(rays, 2, &result.seen);
    std::size_t total = 0;
    for (const auto& f : frames) total += f.points.size();
    // The pilot's coarse grid can misjudge the yield (flying pixels depend on pixel spacing): top
    // up.
    for (std::uint64_t pass = 0; total < wanted && total > 0 && pass < 3; ++pass) {
        double actual = static_cast<double>(total) / rays;
        double more = 1.1 * static_cast<double>(wanted - total) / actual;
        for (auto& f : capturer.run(more, 100 + pass, &result.seen)) {
            total += f.points.size();
            frames.push_back(std::move(f));
        }
        rays += more;
    }
    if (total < wanted) {
        log::verbose(log::str("simulate: ", total, " points returned, fewer than the ", wanted,
                              " asked for"));
    }
    // Keep exactly `wanted` in walk order (selection sampling, Knuth TAOCP 3.4.2 algorithm S).
    std::mt19937_64 rng(stream_seed(options.seed, 3, 0));
    std::size_t keep = std::min(wanted, total), seen_count = 0, kept = 0;
    PointCloud& cloud = result.cloud;
    cloud.positions.reserve(keep + box_outliers);
    cloud.colors.reserve(keep + box_outliers);
    for (const auto& f : frames) {
        for (std::size_t i = 0; i < f.points.size(); ++i, ++seen_count) {
            if (static_cast<double>(total - seen_count) * uniform(rng, 0, 1) <
                static_cast<double>(keep - kept)) {
                cloud.positions.push_back(f.points[i]);
                cloud.colors.push_back(f.colors[i]);
                if (options.record_origins)
                    result.point_origin.push_back(static_cast<std::uint32_t>(f.stop));
                ++kept;
            }
        }
    }
    Eigen::AlignedBox3d box = scene.bounds;
    for (std::size_t i = 0; i < box_outliers; ++i) {
        Vec3 p(uniform(rng, box.min().x() - 0.5, box.max().x() + 0.5),
               uniform(rng, box.min().y() - 0.5, box.max().y() + 0.5),
               uniform(rng, box.min().z(), box.max().z()));
        cloud.positions.push_back(p.cast<float>());
        cloud.colors.push_back(Rgb8{128, 128, 128});
        if (options.record_origins) result.point_origin.push_back(CaptureResult::kNoOrigin);
    }
    if (options.record_origins) {
        for (std::size_t s = 0; s < capturer.stops().size(); ++s)
            result.origins.push_back(capturer.drifted_stop(s));
    }
    result.rays = static_cast<std::size_t>(rays + pilot_rays);
    result.stops = capturer.stops();
    result.segments = capturer.segments();
    return result;
}

}  // namespace floorscan::sim
