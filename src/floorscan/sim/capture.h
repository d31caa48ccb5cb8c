#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "floorscan/core/point_cloud.h"
#include "floorscan/sim/scene.h"

namespace floorscan::sim {

struct CaptureOptions {
    std::string sensor = "kinect_v1";  // a name of noise_model_names()
    std::size_t points = 1000000;      // target point count of the cloud
    std::uint64_t seed = 1;
    double drift = 0;             // SLAM drift scale: 1 = ~0.5 deg and 1-3 cm per walk segment
    double outliers = 0;          // share of points that are outliers (0 to 0.5)
    double window_returns = 0.3;  // chance that a ray leaving through a window returns from outside
    double density_variation = 0.3;  // 0: every frame equally dense; 1: frames from 0 to 2x
    bool record_origins = false;     // fill CaptureResult::point_origin (meshing needs the rays)
    void validate() const;
};

// One sensor stop on the walk.
struct SensorStop {
    Vec3 position = Vec3::Zero();
    std::size_t segment = 0;  // walk segment (one per room visit), which shares one drift error
};

struct CaptureResult {
    PointCloud cloud;                // world frame, metres, with colours
    std::vector<std::uint8_t> seen;  // per scene triangle: hit by at least one ray
    std::vector<SensorStop> stops;
    std::size_t rays = 0;
    std::size_t segments = 0;
    // With record_origins: per point the index into `origins` of the position it was seen from
    // (kNoOrigin for the outliers spread over the building's box), and per stop that position as
    // the drift moved it, in the frame of the points.
    std::vector<std::uint32_t> point_origin;
    std::vector<Vec3> origins;
    static constexpr std::uint32_t kNoOrigin = 0xffffffffu;
};

// Sensor stops along a walk through every room and its doorways, 1.0 to 1.6 m above the floor.
std::vector<SensorStop> plan_walk(const Scene& scene, const std::string& sensor,
                                  std::uint64_t seed);

// Casts the sensor's rays from every stop against the scene: only visible surfaces return points,
// with the sensor's noise, drift between walk segments, outliers and stray returns through windows.
// Deterministic for a seed whatever the thread count (one random stream per frame).
CaptureResult capture_scene(const Scene& scene, const CaptureOptions& options);

}  // namespace floorscan::sim
