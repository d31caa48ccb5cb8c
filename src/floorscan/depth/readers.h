#pragma once

#include <string>
#include <vector>

#include "floorscan/depth/depth_frame.h"

namespace floorscan::depth {

// How 16-bit PNG samples map to millimetres.
//   kMillimetres: value = mm (Redwood, Open3D default, RealSense exports)
//   kTum:         value / 5000 = metres (TUM RGB-D)
//   kSun:         mm = (v >> 3) | (v << 13), a 16-bit rotate (SUN RGB-D / SUN3D)
enum class PngScale { kMillimetres, kTum, kSun };
PngScale parse_png_scale(const std::string& name);  // "mm", "redwood", "tum", "sun"

// How PGM samples map to millimetres.
//   kKinectDisparity: little-endian raw Kinect v1 11-bit disparity, as libfreenect's fakenect dumps
//                     and the NYU Depth files store it (against the PGM spec's big-endian order);
//                     converted with kinect_disparity_to_mm().
//   kMillimetres:     standard big-endian 16-bit PGM holding millimetres.
enum class PgmMode { kKinectDisparity, kMillimetres };
PgmMode parse_pgm_mode(const std::string& name);  // "kinect", "mm"

struct ReadOptions {
    PngScale png = PngScale::kMillimetres;
    PgmMode pgm = PgmMode::kKinectDisparity;
    // Multiplies the values of CSV and NPY files to get millimetres (e.g. 1000 for metres).
    double value_scale = 1.0;
    void validate() const;
};

// Kinect v1 raw disparity to millimetres with the NYU Depth V2 model (Silberman et al. 2012, as
// used by Open3D's RGBDImage factory): metres = 351.3 / (1092.5 - raw). Raw 2047 means no return;
// raw values at or above 1092 have no positive depth and are invalid too. Returns 0 when invalid.
float kinect_disparity_to_mm(unsigned raw);

// One CSV/TSV matrix of depth values (one image row per line; comma, semicolon, tab or blanks).
DepthFrame read_csv_frame(const std::string& path, double value_scale = 1.0);
DepthFrame read_png_frame(const std::string& path, PngScale scale = PngScale::kMillimetres);
// NPY v1-3, 2-D (or 3-D with a unit axis), C order, dtype u2, f4 or f8 (either byte order).
DepthFrame read_npy_frame(const std::string& path, double value_scale = 1.0);
DepthFrame read_pgm_frame(const std::string& path, PgmMode mode = PgmMode::kKinectDisparity);

// Reads a frame file by extension (.csv .tsv .txt .png .npy .pgm). Bags hold many frames:
// use read_bag() (bag.h).
DepthFrame read_frame(const std::string& path, const ReadOptions& options = {});
bool is_frame_file(const std::string& path);

// Writers used by the simulator and capture: CSV of millimetres (`decimals` after the point),
// and 16-bit PNG of rounded millimetres. Both write through core/atomic_file.h.
void write_csv_frame(const std::string& path, const DepthFrame& frame, int decimals = 0);
void write_png_frame(const std::string& path, const DepthFrame& frame);

}  // namespace floorscan::depth
