#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "floorscan/core/error.h"
#include "floorscan/core/log.h"
#include "floorscan/io/e57_pages.h"
#include "floorscan/io/e57_vector.h"
#include "floorscan/io/e57_xml.h"
#include "floorscan/io/formats.h"
#include "floorscan/io/ply_pcd_support.h"

// ASTM E2807 (E57): the file header (48 bytes at the start of page 0), the XML section it points
// to, and one compressed vector section per scan. Every scan's points are mapped through its pose
// into the file's frame and streamed to the sink in one cloud.
namespace floorscan::io::detail {

namespace {

using e57::FieldKind;
using e57::PagedFile;
using e57::ScanHeader;

// Coordinates beyond this magnitude (georeferenced scans) are kept relative to an origin so that
// float positions keep their millimetres.
constexpr double kOriginThreshold = 1e4;
// Records decoded per field at a time: bounded whatever the scan size.
constexpr std::size_t kBatch = 8192;

struct FileHeader {
    std::uint32_t major = 0, minor = 0;
    std::uint64_t physical_length = 0, xml_physical = 0, xml_length = 0, page_size = 0;
};

template <typename T>
T get(const char* p) {
    T v;
    std::memcpy(&v, p, sizeof v);
    return v;
}

FileHeader read_file_header(const PagedFile& file) {
    char h[e57::kFileHeaderSize];
    file.read(0, h, sizeof h, "file header");
    if (std::memcmp(h, "ASTM-E57", 8) != 0) file.fail(0, "E57 file header: no ASTM-E57 signature");
    FileHeader fh;
    fh.major = get<std::uint32_t>(h + 8);
    fh.minor = get<std::uint32_t>(h + 12);
    fh.physical_length = get<std::uint64_t>(h + 16);
    fh.xml_physical = get<std::uint64_t>(h + 24);
    fh.xml_length = get<std::uint64_t>(h + 32);
    fh.page_size = get<std::uint64_t>(h + 40);
    if (fh.major != 1) {
        file.fail(8, "E57 file header: version " + std::to_string(fh.major) + "." +
                         std::to_string(fh.minor) + " (1.x expected)");
    }
    if (fh.page_size != e57::kPageSize) {
        file.fail(
            40, "E57 file header: page size " + std::to_string(fh.page_size) + " (1024 expected)");
    }
    if (fh.physical_length > file.physical_size()) {
        file.fail(file.physical_size(), "E57 file header: truncated file: the header declares " +
                                            std::to_string(fh.physical_length) +
                                            " bytes, the file has " +
                                            std::to_string(file.physical_size()));
    }
    const std::uint64_t logical_size = file.logical_size();
    if (!e57::is_payload_offset(fh.xml_physical) || fh.xml_physical >= file.physical_size() ||
        fh.xml_length == 0 ||
        fh.xml_length > logical_size - e57::physical_to_logical(fh.xml_physical)) {
        file.fail(24, "E57 file header: the XML section (offset " +
                          std::to_string(fh.xml_physical) + ", " + std::to_string(fh.xml_length) +
                          " bytes) lies outside the file (" + std::to_string(file.physical_size()) +
                          " bytes)");
    }
    return fh;
}

// The indices of the prototype fields a scan's points are built from (-1: absent).
struct FieldMap {
    bool spherical = false;
    std::array<int, 3> coord{-1, -1, -1};
    int state = -1;
    int intensity = -1;
    std::array<int, 3> color{-1, -1, -1};
    std::array<int, 3> normal{-1, -1, -1};

    explicit FieldMap(const ScanHeader& s) {
        coord = {s.find("cartesianX"), s.find("cartesianY"), s.find("cartesianZ")};
        state = s.find("cartesianInvalidState");
        if (coord[0] < 0 || coord[1] < 0 || coord[2] < 0) {
            spherical = true;
            coord = {s.find("sphericalRange"), s.find("sphericalAzimuth"),
                     s.find("sphericalElevation")};
            state = s.find("sphericalInvalidState");
        }
        intensity = s.find("intensity");
        color = {s.find("colorRed"), s.find("colorGreen"), s.find("colorBlue")};
        normal = {s.find("nor:normalX"), s.find("nor:normalY"), s.find("nor:normalZ")};
    }
    bool has_color() const { return color[0] >= 0 && color[1] >= 0 && color[2] >= 0; }
    bool has_normal() const { return normal[0] >= 0 && normal[1] >= 0 && normal[2] >= 0; }
};

// The range a colour channel's values span: colorLimits, else the field's own limits.
std::array<double, 2> color_range(const ScanHeader& s, int channel, const e57::Field& f) {
    if (s.has_color_limits) return {s.color_minimum[channel], s.color_maximum[channel]};
    if (f.kind == FieldKind::kFloat) {
        if (f.has_float_limits && f.float_maximum > f.float_minimum)
            return {f.float_minimum, f.float_maximum};
        return {0.0, 255.0};
    }
    const double scale = f.kind == FieldKind::kScaledInteger ? f.scale : 1.0;
    const double offset = f.kind == FieldKind::kScaledInteger ? f.offset : 0.0;
    double lo = static_cast<double>(f.minimum) * scale + offset;
    double hi = static_cast<double>(f.maximum) * scale + offset;
    if (hi < lo) std::swap(lo, hi);
    if (!(hi > lo)) return {0.0, 255.0};
    return {lo, hi};
}

class E57Reader {
public:
    E57Reader(const std::string& path, PointSink& sink, const ReadOptions& options, FileInfo& info)
        : path_(path), sink_(sink), options_(options), info_(info), file_(path) {}

    void run() {
        if (file_.physical_size() == 0) throw InputError("io", path_, "", "the file is empty");
        const FileHeader fh = read_file_header(file_);
        std::string xml(fh.xml_length, '\0');
        file_.read(e57::physical_to_logical(fh.xml_physical), xml.data(), xml.size(),
                   "XML section");
        section_ = e57::parse_xml(xml, file_, fh.xml_physical);
        check_total_records(fh);
        describe(fh);
        reserve_chunk();
        sink_.begin(info_);
        for (std::size_t i = 0; i < section_.scans.size(); ++i) read_scan(i);
        flush();
        if (info_.points == 0) {
            throw InputError("io", path_, "",
                             "the E57 file holds no valid points (" +
                                 std::to_string(section_.scans.size()) + " scans, " +
                                 std::to_string(info_.dropped_invalid) + " invalid points)");
        }
        if (info_.dropped_invalid > 0) {
            log::verbose(log::str(path_, ": dropped ", info_.dropped_invalid,
                                  " points marked invalid or with NaN coordinates"));
        }
        sink_.end(info_);
    }

private:
    // Scans are read one by one, each checked against its own section; their records together
    // must fit in the file too (each record takes its fields' bits, a bit at least), or a
    // reserve of the declared total could exhaust memory.
    void check_total_records(const FileHeader& fh) const {
        double bits = 0.0;  // a bound, so double precision is enough and cannot overflow
        for (const auto& s : section_.scans) {
            std::uint64_t per_record = 0;
            for (const auto& f : s.fields) per_record += f.bits;
            bits += static_cast<double>(s.records) *
                    static_cast<double>(std::max<std::uint64_t>(per_record, 1));
        }
        if (bits > 8.0 * static_cast<double>(file_.physical_size())) {
            file_.fail(fh.xml_physical,
                       "E57 XML section: the scans' recordCounts add up to "
                       "more data than a file of " +
                           std::to_string(file_.physical_size()) + " bytes can hold");
        }
    }

    // FileInfo from the header and the XML: the scans, their fields, the attributes delivered.
    void describe(const FileHeader& fh) {
        info_.format = Format::kE57;
        info_.encoding = "E57 " + std::to_string(fh.major) + "." + std::to_string(fh.minor) + ", " +
                         std::to_string(section_.scans.size()) +
                         (section_.scans.size() == 1 ? " scan" : " scans");
        info_.unit_to_m = 1.0;
        info_.unit_evidence = "E57 stores coordinates in metres (ASTM E2807)";
        bool colors = true, intensities = true, normals = true, any = false;
        for (const auto& s : section_.scans) {
            ScanPart part;
            part.name = s.name;
            part.guid = s.guid;
            part.records = s.records;
            part.has_pose = s.has_pose;
            part.rotation_wxyz = {s.rotation.w(), s.rotation.x(), s.rotation.y(), s.rotation.z()};
            part.translation = {s.translation.x(), s.translation.y(), s.translation.z()};
            for (const auto& f : s.fields) {
                part.fields.push_back(f.name);
                if (std::find(info_.fields.begin(), info_.fields.end(), f.name) ==
                    info_.fields.end())
                    info_.fields.push_back(f.name);
            }
            info_.scans.push_back(std::move(part));
            info_.declared_points += s.records;
            if (s.records == 0) continue;
            // An attribute is delivered only when every scan with points has it.
            FieldMap map(s);
            any = true;
            colors = colors && map.has_color();
            normals = normals && map.has_normal();
            intensities = intensities && map.intensity >= 0;
        }
        attributes_.colors = any && colors && options_.keep_colors;
        attributes_.intensities = any && intensities && options_.keep_intensities;
        attributes_.normals = any && normals && options_.keep_normals;
    }

    void read_scan(std::size_t index);
    void place_batch(const FieldMap& map, std::size_t n);
    void emit_batch(const FieldMap& map, std::size_t n, ScanPart& part);
    void flush();
    // The reader fills its chunk itself rather than through PointEmitter: its batches are
    // columns, appended in one loop.
    void reserve_chunk() {
        const std::size_t n = options_.chunk_points;
        chunk_.positions.reserve(n);
        if (attributes_.normals) chunk_.normals.reserve(n);
        if (attributes_.colors) chunk_.colors.reserve(n);
        if (attributes_.intensities) chunk_.intensities.reserve(n);
    }

    std::string path_;
    PointSink& sink_;
    const ReadOptions& options_;
    FileInfo& info_;
    PagedFile file_;
    e57::XmlSection section_;
    Attributes attributes_;
    PointCloud chunk_;
    bool origin_set_ = false;
    Eigen::Matrix3d rotation_;
    Eigen::Vector3d translation_;
    std::array<std::vector<double>, 11> columns_;  // xyz, state, intensity, rgb, normal xyz
    std::array<std::array<double, 2>, 3> color_range_{};
    std::array<double, 3> color_scale_{};
    bool color_identity_ = false;
};

void E57Reader::read_scan(std::size_t index) {
    const ScanHeader& s = section_.scans[index];
    ScanPart& part = info_.scans[index];
    const std::string label = "scan " + std::to_string(index) + " \"" + s.name + "\"";
    e57::VectorReader vector(file_, s, label);
    if (s.records == 0) return;
    const FieldMap map(s);
    rotation_ = s.rotation.toRotationMatrix();
    translation_ = s.translation;
    if (attributes_.colors) {
        for (int c = 0; c < 3; ++c) {
            color_range_[c] = color_range(s, c, s.fields[static_cast<std::size_t>(map.color[c])]);
            color_scale_[c] = 255.0 / (color_range_[c][1] - color_range_[c][0]);
        }
        color_identity_ = true;
        for (const auto& range : color_range_)
            color_identity_ = color_identity_ && range[0] == 0.0 && range[1] == 255.0;
    }
    // The fields this reader uses, each decoded into its column; the others are never read.
    std::vector<std::pair<int, std::size_t>> wanted;
    wanted.reserve(11);  // xyz, state, intensity, colours, normals
    for (int k = 0; k < 3; ++k) wanted.emplace_back(map.coord[k], k);
    if (map.state >= 0) wanted.emplace_back(map.state, 3);
    if (attributes_.intensities) wanted.emplace_back(map.intensity, 4);
    for (int k = 0; k < 3 && attributes_.colors; ++k) wanted.emplace_back(map.color[k], 5 + k);
    for (int k = 0; k < 3 && attributes_.normals; ++k) wanted.emplace_back(map.normal[k], 8 + k);
    for (auto& c : columns_) c.resize(kBatch);
    for (std::uint64_t done = 0; done < s.records;) {
        const auto n = static_cast<std::size_t>(std::min<std::uint64_t>(kBatch, s.records - done));
        for (const auto& [field, column] : wanted) {
            vector.read(static_cast<std::size_t>(field), columns_[column].data(), n);
        }
        emit_batch(map, n, part);
        done += n;
    }
}

// Columns 0..2 become the batch's coordinates in the file frame, relative to the cloud's origin
// (set from the first valid point, to the metre on axes beyond 10 km).
void E57Reader::place_batch(const FieldMap& map, std::size_t n) {
    double* x = columns_[0].data();
    double* y = columns_[1].data();
    double* z = columns_[2].data();
    if (map.spherical) {  // range, azimuth, elevation (ASTM E2807, 8.4.2)
        for (std::size_t i = 0; i < n; ++i) {
            const double r = x[i], az = y[i], el = z[i], horizontal = r * std::cos(el);
            x[i] = horizontal * std::cos(az);
            y[i] = horizontal * std::sin(az);
            z[i] = r * std::sin(el);
        }
    }
    const Eigen::Matrix3d& r = rotation_;
    const Eigen::Vector3d& t = translation_;
    for (std::size_t i = 0; i < n; ++i) {
        const double a = x[i], b = y[i], c = z[i];
        x[i] = r(0, 0) * a + r(0, 1) * b + r(0, 2) * c + t.x();
        y[i] = r(1, 0) * a + r(1, 1) * b + r(1, 2) * c + t.y();
        z[i] = r(2, 0) * a + r(2, 1) * b + r(2, 2) * c + t.z();
    }
    const double* state = map.state >= 0 ? columns_[3].data() : nullptr;
    for (std::size_t i = 0; i < n && !origin_set_; ++i) {
        const Vec3d q(x[i], y[i], z[i]);
        if ((state && state[i] != 0.0) || !q.allFinite()) continue;
        origin_set_ = true;
        for (int k = 0; k < 3; ++k) {
            chunk_.origin[k] = std::abs(q[k]) > kOriginThreshold ? std::round(q[k]) : 0.0;
        }
    }
    const Vec3d& o = chunk_.origin;
    for (std::size_t i = 0; i < n; ++i) {
        x[i] -= o.x();
        y[i] -= o.y();
        z[i] -= o.z();
    }
}

void E57Reader::emit_batch(const FieldMap& map, std::size_t n, ScanPart& part) {
    place_batch(map, n);
    const double* x = columns_[0].data();
    const double* y = columns_[1].data();
    const double* z = columns_[2].data();
    const double* state = map.state >= 0 ? columns_[3].data() : nullptr;
    for (std::size_t i = 0; i < n; ++i) {
        // Invalid states (ASTM E2807, 8.4.3): 0 valid, 1 a direction only, 2 no measurement.
        const Vec3f p(to_float(x[i]), to_float(y[i]), to_float(z[i]));
        if ((state && state[i] != 0.0) || !finite3(p.x(), p.y(), p.z())) {
            ++info_.dropped_invalid;
            continue;
        }
        chunk_.positions.push_back(p);
        ++part.points;
        if (attributes_.normals) {
            chunk_.normals.push_back(
                (rotation_ * Eigen::Vector3d(columns_[8][i], columns_[9][i], columns_[10][i]))
                    .cast<float>());
        }
        if (attributes_.colors) {
            Rgb8 color;
            for (int k = 0; k < 3; ++k) {
                const double v = columns_[5 + k][i];
                // 8-bit colours (limits 0..255) as they are, others scaled to 0..255.
                color[k] = color_identity_ && v >= 0.0 && v <= 255.0
                               ? static_cast<std::uint8_t>(v)
                               : clamp_u8((v - color_range_[k][0]) * color_scale_[k]);
            }
            chunk_.colors.push_back(color);
        }
        if (attributes_.intensities) chunk_.intensities.push_back(to_float(columns_[4][i]));
        if (chunk_.positions.size() >= options_.chunk_points) flush();
    }
}

void E57Reader::flush() {
    if (chunk_.empty()) return;
    info_.points += chunk_.size();
    sink_.consume(chunk_);
    const Vec3d origin = chunk_.origin;
    chunk_.clear();
    chunk_.origin = origin;
}

}  // namespace

void read_e57(const std::string& path, PointSink& sink, const ReadOptions& options,
              FileInfo& info) {
    E57Reader reader(path, sink, options, info);
    reader.run();
}

}  // namespace floorscan::io::detail
