#pragma once

#include <random>
#include <string>
#include <vector>

#include "floorscan/depth/depth_frame.h"
#include "floorscan/sim/depth_noise.h"

namespace floorscan::sensor {

struct SimulateOptions {
    std::string model = "kinect_v1";   // a sim::noise_model name
    std::vector<double> distances_mm;  // true wall distances
    int frames = 60;
    int width = 0, height = 0;   // 0 = the model's resolution
    double tilt_deg = 0;         // wall rotation about the vertical axis
    std::string format = "csv";  // csv or png
    unsigned long long seed = 1;
    bool resolution_scene = true;  // also render the distance-resolution scene
    // Wall of the scene (mm); 0 = the simulated distance nearest 1500 mm at which every box lies
    // inside the model's range.
    double scene_distance_mm = 0;
    double bias_pct = 0;         // the sensor reads this much too far (% of the distance)
    double flying_fraction = 0;  // share of samples replaced by flying pixels (0.6 to 1.4 z)
    void validate() const;
};

// "500:3000:250" -> 500, 750, ..., 3000 (mm); also a single number or a comma list.
std::vector<double> parse_distances(const std::string& spec);

// The sensor token used in file names: the model name without underscores ("kinect_v1" ->
// "kinectv1"), since the distance must stay the second '_'-separated token.
std::string file_token(const std::string& model);

// One frame of a flat wall at `distance_mm` (rotated by tilt_deg about the image's vertical axis
// through the optical axis) seen by `model`: per pixel the true z along the optical axis, then
// model.sample() (noise, quantisation, dropout, range limits); no return = 0.
depth::DepthFrame render_wall(const sim::NoiseModel& model, int width, int height, double focal_px,
                              double distance_mm, double tilt_deg, unsigned long long seed);

// Replaces each valid sample of `frame` (a wall at true_mm) with probability `fraction` by a
// flying pixel: a depth drawn uniformly from 0.6 to 1.4 times true_mm, as mixed edge returns and
// multipath give, quantised as the model delivers depths.
void add_flying_pixels(depth::DepthFrame& frame, const sim::NoiseModel& model, double true_mm,
                       double fraction, std::mt19937_64& rng);

// The wall distance of the resolution scene: options.scene_distance_mm, else the simulated
// distance nearest 1500 mm whose nearest box (200 mm in front) is inside the model's range.
double scene_distance(const sim::NoiseModel& model, const SimulateOptions& options);

// Writes <token>_<distance>_<frame>.<csv|png> per distance and frame, simulation.json with the
// true sigma and bias per distance, and (when asked) the resolution scene: scene/ frames of the
// wall at scene_distance() with boxes standing out from it by known offsets, and
// scene/regions.json labelling them. Returns the files written.
std::vector<std::string> simulate_recording(const std::string& out_dir,
                                            const SimulateOptions& options);

}  // namespace floorscan::sensor
