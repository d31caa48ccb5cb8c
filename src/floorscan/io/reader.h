#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "floorscan/core/point_cloud.h"

namespace floorscan::io {

// Mesh formats after kE57 are read through Assimp (io/assimp_mesh.cpp).
enum class Format {
    kUnknown,
    kPly,
    kPcd,
    kObj,
    kXyz,
    kLas,
    kLaz,
    kE57,
    kGltf,
    kGlb,
    kFbx,
    kStl,
    kDae,
    k3ds
};
const char* format_name(Format format);

// One scan of a file that holds several (E57 data3D), with the pose that maps its points into the
// file's frame: point_in_file = rotation * point_in_scan + translation.
struct ScanPart {
    std::string name;
    std::string guid;
    std::uint64_t records = 0;                                // records declared
    std::uint64_t points = 0;                                 // valid points delivered
    std::array<double, 4> rotation_wxyz{1.0, 0.0, 0.0, 0.0};  // unit quaternion
    std::array<double, 3> translation{0.0, 0.0, 0.0};         // file units
    bool has_pose = false;
    std::vector<std::string> fields;
};

// What a reader learned from a file. Coordinates stay in the file's own units and axes here;
// cloud/ converts to metres and levels the scan.
struct FileInfo {
    std::string path;
    Format format = Format::kUnknown;
    std::string encoding;               // "ascii", "binary_little_endian", "binary_compressed", ...
    std::string compression;            // LAZ: the LASzip version, compressor and chunking
    bool gzip = false;                  // the file was gzip-compressed
    std::uint64_t declared_points = 0;  // count from the header, known at begin() (0 = unknown)
    std::uint64_t points = 0;           // points (or mesh vertices) delivered
    std::uint64_t faces = 0;            // polygons in the file (before triangulation)
    std::uint64_t dropped_invalid = 0;  // points dropped for NaN/Inf coordinates
    std::vector<std::string> fields;    // per-point fields as named in the file
    std::vector<std::string> comments;  // header comments (PLY comment/obj_info, PCD #)
    std::uint32_t width = 0, height = 0;  // organised clouds (PCD WIDTH x HEIGHT), else 0
    std::optional<double> unit_to_m;      // scale declared by the file itself, if any
    std::string unit_evidence;            // why unit_to_m was set
    // The file's axes form a left-handed frame (3DTK .3d scans: x right, y up, z forward), so
    // cloud/ mirrors one axis before levelling to keep plans unmirrored.
    bool left_handed = false;
    std::vector<ScanPart> scans;  // the scans of a multi-scan format (E57), even a single one
    // The up axis the file declares ("+y"), empty when it declares none: glTF is y up by its
    // specification, FBX names its up axis in GlobalSettings. cloud/ uses it as a strong prior.
    std::string declared_up;
    std::string declared_up_evidence;  // why declared_up was set
    // Axes the file stores mirrored (a negative LAS scale factor: x = X * scale + offset runs
    // against the integer grid): cloud/ negates them before levelling, which gives the scene
    // as recorded, the right way up. Takes the place of left_handed when any is set.
    std::array<bool, 3> mirrored_axes{};
};

struct ReadOptions {
    std::size_t chunk_points = 1u << 16;  // points per chunk delivered to a PointSink
    bool keep_normals = true;
    bool keep_colors = true;
    bool keep_intensities = true;
    void validate() const;
};

// Receives points in chunks while a file is read, so that a caller can filter or downsample
// without holding the whole file. Chunks share the attribute layout announced by begin().
class PointSink {
public:
    virtual ~PointSink() = default;
    virtual void begin(const FileInfo& /*info*/) {}
    virtual void consume(const PointCloud& chunk) = 0;
    // Meshes are delivered whole after their vertices have been streamed through consume().
    virtual void mesh(TriangleMesh&& /*mesh*/) {}
    // Called once at the end with the final counts.
    virtual void end(const FileInfo& /*info*/) {}
};

// Throws InputError naming the file unless `path` is a regular file this process may read
// ("no such file", "is a folder, expected a scan file", "permission denied").
void check_input_file(const std::string& path);

// Chooses the format by content (magic bytes, header), falling back to the extension only for
// headerless text. Throws InputError for unreadable files, FormatError for unknown content.
Format detect_format(const std::string& path);

// Streams the points of any supported file into `sink`.
FileInfo read_points(const std::string& path, PointSink& sink, const ReadOptions& options = {});

// A whole file in memory.
struct Scan {
    FileInfo info;
    PointCloud cloud;                  // points, or a mesh's vertices
    std::optional<TriangleMesh> mesh;  // set when the file has faces
};
Scan read_scan(const std::string& path, const ReadOptions& options = {});

}  // namespace floorscan::io
