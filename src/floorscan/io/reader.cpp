#include "floorscan/io/reader.h"

#include <cstring>
#include <fstream>

#include "floorscan/core/error.h"
#include "floorscan/io/formats.h"

namespace floorscan::io {

const char* format_name(Format format) {
    switch (format) {
        case Format::kPly: return "PLY";
        case Format::kPcd: return "PCD";
        case Format::kObj: return "OBJ";
        case Format::kXyz: return "XYZ";
        case Format::kLas: return "LAS";
        case Format::kLaz: return "LAZ";
        case Format::kE57: return "E57";
        case Format::kUnknown: break;
    }
    return "unknown";
}

void ReadOptions::validate() const {
    if (chunk_points == 0) throw UsageError("io", "", "", "chunk_points must be positive");
}

Format detect_format(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError("io", path, "", "cannot open file: " + std::string(std::strerror(errno)));
    char head[16] = {};
    in.read(head, sizeof head);
    auto n = static_cast<std::size_t>(in.gcount());
    if (n == 0) throw InputError("io", path, "", "the file is empty");
    auto starts = [&](const char* magic) { return n >= std::strlen(magic) && std::memcmp(head, magic, std::strlen(magic)) == 0; };
    if (starts("ply")) return Format::kPly;
    if (starts("LASF")) return Format::kLas;
    if (starts("ASTM-E57")) return Format::kE57;
    if (starts("# .PCD") || starts("VERSION") || starts("FIELDS")) return Format::kPcd;
    auto dot = path.find_last_of('.');
    std::string ext = dot == std::string::npos ? "" : path.substr(dot + 1);
    if (ext == "obj" || ext == "OBJ") return Format::kObj;
    return Format::kXyz;
}

FileInfo read_points(const std::string& path, PointSink& sink, const ReadOptions& options) {
    options.validate();
    FileInfo info;
    info.path = path;
    info.format = detect_format(path);
    switch (info.format) {
        case Format::kPly: detail::read_ply(path, sink, options, info); break;
        case Format::kPcd: detail::read_pcd(path, sink, options, info); break;
        case Format::kObj: detail::read_obj(path, sink, options, info); break;
        case Format::kXyz: detail::read_xyz(path, sink, options, info); break;
        case Format::kLas: detail::read_las(path, sink, options, info); break;
        case Format::kLaz: detail::refuse_laz(path);
        case Format::kE57: detail::refuse_e57(path);
        case Format::kUnknown: throw FormatError("io", path, "", "unrecognised file format");
    }
    return info;
}

namespace {
class CollectSink : public PointSink {
public:
    explicit CollectSink(Scan& scan) : scan_(scan) {}
    // Reserving the declared count keeps peak memory at the final cloud (no doubling on growth).
    void begin(const FileInfo& info) override {
        if (info.declared_points > 0) scan_.cloud.positions.reserve(info.declared_points);
    }
    void consume(const PointCloud& chunk) override {
        auto& c = scan_.cloud;
        if (c.empty()) c.origin = chunk.origin;
        c.positions.insert(c.positions.end(), chunk.positions.begin(), chunk.positions.end());
        c.normals.insert(c.normals.end(), chunk.normals.begin(), chunk.normals.end());
        c.colors.insert(c.colors.end(), chunk.colors.begin(), chunk.colors.end());
        c.intensities.insert(c.intensities.end(), chunk.intensities.begin(), chunk.intensities.end());
    }
    void mesh(TriangleMesh&& m) override { scan_.mesh = std::move(m); }

private:
    Scan& scan_;
};
}  // namespace

Scan read_scan(const std::string& path, const ReadOptions& options) {
    Scan scan;
    CollectSink sink(scan);
    scan.info = read_points(path, sink, options);
    return scan;
}

}  // namespace floorscan::io
