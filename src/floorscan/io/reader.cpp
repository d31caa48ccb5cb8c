#include "floorscan/io/reader.h"

#include <fcntl.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string_view>

#include "floorscan/core/error.h"
#include "floorscan/core/memory.h"
#include "floorscan/io/formats.h"
#include "floorscan/io/gz_input.h"

namespace floorscan::io {

const char* format_name(Format format) {
    switch (format) {
        case Format::kPly:
            return "PLY";
        case Format::kPcd:
            return "PCD";
        case Format::kObj:
            return "OBJ";
        case Format::kXyz:
            return "XYZ";
        case Format::kLas:
            return "LAS";
        case Format::kLaz:
            return "LAZ";
        case Format::kE57:
            return "E57";
        case Format::kGltf:
            return "glTF";
        case Format::kGlb:
            return "GLB";
        case Format::kFbx:
            return "FBX";
        case Format::kStl:
            return "STL";
        case Format::kDae:
            return "COLLADA";
        case Format::k3ds:
            return "3DS";
        case Format::kUnknown:
            break;
    }
    return "unknown";
}

void ReadOptions::validate() const {
    if (chunk_points == 0) throw UsageError("io", "", "", "chunk_points must be positive");
}

namespace {

constexpr std::size_t kSniffBytes = 64u << 10;

std::string lower_extension(const std::string& path, bool strip_gz) {
    std::string name = std::filesystem::path(path).filename().string();
    for (auto& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (strip_gz && name.size() > 3 && name.compare(name.size() - 3, 3, ".gz") == 0) {
        name.resize(name.size() - 3);
    }
    auto dot = name.find_last_of('.');
    return dot == std::string::npos ? "" : name.substr(dot + 1);
}

bool starts_with(std::string_view s, std::string_view prefix) {
    return s.size() >= prefix.size() && s.compare(0, prefix.size(), prefix) == 0;
}

// The first word of each of the first non-empty, non-comment lines.
std::vector<std::string_view> first_words(std::string_view head, char comment, std::size_t lines) {
    std::vector<std::string_view> words;
    std::size_t pos = 0;
    while (pos < head.size() && words.size() < lines) {
        std::size_t eol = head.find('\n', pos);
        std::string_view line = head.substr(pos, eol == std::string_view::npos ? eol : eol - pos);
        pos = eol == std::string_view::npos ? head.size() : eol + 1;
        std::size_t a = line.find_first_not_of(" \t\r");
        if (a == std::string_view::npos || line[a] == comment) continue;
        std::size_t b = line.find_first_of(" \t\r", a);
        words.push_back(line.substr(a, b == std::string_view::npos ? b : b - a));
    }
    return words;
}

bool looks_like_text(std::string_view head) {
    if (head.empty()) return false;
    std::size_t bad = 0;
    for (char ch : head) {
        auto c = static_cast<unsigned char>(ch);
        if (c == 0) return false;
        if (c < 0x20 && c != '\n' && c != '\r' && c != '\t' && c != '\f' && c != '\v') ++bad;
    }
    return bad * 100 <= head.size();
}

std::uint32_t le32(std::string_view s, std::size_t at) {
    std::uint32_t v = 0;
    for (int k = 3; k >= 0; --k) v = (v << 8) | static_cast<unsigned char>(s[at + k]);
    return v;
}

// Binary mesh formats by their magic or structure; `size` is the content's size (0: unknown).
Format detect_binary_mesh(std::string_view head, std::uint64_t size, const std::string& ext) {
    // GLB: "glTF" and the container version (2; 1 is the KHR_binary_glTF form).
    if (starts_with(head, "glTF") && head.size() >= 12 && le32(head, 4) <= 2) return Format::kGlb;
    if (starts_with(head, std::string_view("Kaydara FBX Binary  \0", 21))) return Format::kFbx;
    // Binary STL: an 80-byte header, a triangle count and 50 bytes per triangle, nothing else.
    if (head.size() >= 84 && (size == 84 + 50ull * le32(head, 80) || (size == 0 && ext == "stl")))
        return Format::kStl;
    // 3DS: the main chunk 0x4D4D whose length is the file's, opening with its version (0x0002)
    // or editor (0x3D3D) chunk.
    if (head.size() >= 8 && static_cast<unsigned char>(head[0]) == 0x4D &&
        static_cast<unsigned char>(head[1]) == 0x4D && (size == 0 || le32(head, 2) == size)) {
        const unsigned first = static_cast<unsigned char>(head[6]) |
                               (static_cast<unsigned>(static_cast<unsigned char>(head[7])) << 8);
        if (first == 0x0002 || first == 0x3D3D) return Format::k3ds;
    }
    return Format::kUnknown;
}

// Text mesh formats by their opening: ASCII STL "solid ... facet", glTF JSON with its "asset"
// object, COLLADA XML, ASCII FBX.
Format detect_text_mesh(std::string_view head, const std::string& ext) {
    std::size_t a = head.find_first_not_of(" \t\r\n");
    if (a == std::string_view::npos) return Format::kUnknown;
    if (head.compare(a, 3, "\xEF\xBB\xBF") == 0) a += 3;  // UTF-8 byte order mark
    std::string_view body = head.substr(a);
    if (starts_with(body, "solid") && (body.find("facet") != std::string_view::npos ||
                                       (ext == "stl" && body.find('\n') == std::string_view::npos)))
        return Format::kStl;
    if (starts_with(body, "{") &&
        (body.find("\"asset\"") != std::string_view::npos || ext == "gltf"))
        return Format::kGltf;
    if (starts_with(body, "<") && body.find("<COLLADA") != std::string_view::npos)
        return Format::kDae;
    if (starts_with(body, "; FBX") || body.find("FBXHeaderExtension:") != std::string_view::npos)
        return Format::kFbx;
    return Format::kUnknown;
}

// A PCD header may start with any of its keywords, with or without comment lines first (PCL
// writes "# .PCD v0.7", other writers begin at VERSION or FIELDS): the first line that is not
// blank or a comment is text and starts with a keyword.
bool starts_like_pcd(std::string_view head) {
    static constexpr const char* kKeys[] = {"VERSION", "FIELDS", "COLUMNS", "SIZE",      "TYPE",
                                            "COUNT",   "WIDTH",  "HEIGHT",  "VIEWPOINT", "POINTS"};
    std::size_t pos = 0;
    const std::size_t limit = std::min<std::size_t>(head.size(), 4096);
    while (pos < limit) {
        std::size_t eol = head.find('\n', pos);
        if (eol == std::string_view::npos || eol > limit) eol = limit;
        std::string_view line = head.substr(pos, eol - pos);
        pos = eol + 1;
        const std::size_t a = line.find_first_not_of(" \t\r");
        if (a == std::string_view::npos || line[a] == '#') continue;
        if (!looks_like_text(line)) return false;
        const std::size_t b = line.find_first_of(" \t\r", a);
        const std::string_view word = line.substr(a, b == std::string_view::npos ? b : b - a);
        for (const char* key : kKeys) {
            if (word == key && b != std::string_view::npos) return true;
        }
        return false;
    }
    return false;
}

// Decides the format from the first bytes of the (decompressed) content; `ext` is only used
// to tell apart text formats with no magic; `size` (0: unknown) checks binary STL and 3DS.
Format detect_content(std::string_view head, const std::string& ext, std::uint64_t size) {
    if (starts_with(head, "ply\n") || starts_with(head, "ply\r\n") || starts_with(head, "ply ")) {
        return Format::kPly;
    }
    if (starts_with(head, "LASF")) {
        // Point data format byte at offset 104 (LAS 1.0-1.4); LAZ sets bit 7 (and often 6).
        if (head.size() > 104 && (static_cast<unsigned char>(head[104]) & 0xC0) != 0)
            return Format::kLaz;
        if (ext == "laz") return Format::kLaz;
        return Format::kLas;
    }
    if (starts_with(head, "ASTM-E57")) return Format::kE57;
    // PCD headers are text even when the data after them is binary, which may start within a
    // few hundred bytes: only the header's first line is looked at.
    if (starts_with(head, "# .PCD") || starts_like_pcd(head)) return Format::kPcd;
    if (Format mesh = detect_binary_mesh(head, size, ext); mesh != Format::kUnknown) return mesh;
    if (!looks_like_text(head.substr(0, std::min<std::size_t>(head.size(), 256)))) {
        return Format::kUnknown;
    }
    if (Format mesh = detect_text_mesh(head, ext); mesh != Format::kUnknown) return mesh;
    if (!looks_like_text(head.substr(0, 4096))) return Format::kUnknown;
    static constexpr const char* kObjKeys[] = {"v", "vn", "vt", "vp",     "f",     "o",
                                               "g", "s",  "l",  "mtllib", "usemtl"};
    auto words = first_words(head, '#', 8);
    bool obj = !words.empty();
    for (auto w : words) {
        bool key = false;
        for (const char* k : kObjKeys) key = key || w == k;
        obj = obj && key;
    }
    if (obj || ext == "obj") return Format::kObj;
    return Format::kXyz;
}

// Rethrows a reader's error for a decompressed temporary copy under the original name.
[[noreturn]] void rethrow_for(const std::string& path) {
    try {
        throw;
    } catch (const FormatError& e) {
        throw FormatError(e.stage(), path, e.position(),
                          e.detail() + " (in the gzip-decompressed data)");
    } catch (const InputError& e) {
        throw InputError(e.stage(), path, e.position(), e.detail());
    }
}

// A gzip-compressed PLY, PCD or LAS, inflated to a temporary file for the format's own reader,
// which maps its input (LAS reads its tables at offsets, PLY and PCD check the declared sizes
// against the whole body before parsing). The file has no name (O_TMPFILE, or unlinked at once
// where the file system lacks it), so it is gone when the process ends, however it ends:
// SIGKILL included. The reader opens it as /proc/self/fd/N. It may use at most the free space
// of TMPDIR less a reserve: a small archive that inflates to terabytes is refused, not allowed to
// fill the disk.
class TempInflated {
public:
    explicit TempInflated(const std::string& path) {
        const std::string dir = std::filesystem::temp_directory_path().string();
        fd_ = ::open(dir.c_str(), O_TMPFILE | O_RDWR | O_CLOEXEC, 0600);
        if (fd_ < 0) {
            std::string templ = dir + "/floorscan-gz-XXXXXX";
            std::vector<char> name(templ.begin(), templ.end());
            name.push_back('\0');
            fd_ = ::mkstemp(name.data());
            if (fd_ >= 0) ::unlink(name.data());
        }
        if (fd_ < 0) {
            throw InputError("io", path, "",
                             "cannot create a temporary file in " + dir +
                                 " to decompress into: " + std::strerror(errno));
        }
        path_ = "/proc/self/fd/" + std::to_string(fd_);
        detail::ByteSource source(path);
        std::uint64_t written = 0, allowed = 0;
        for (auto block = source.next(); !block.empty(); block = source.next()) {
            if (written + block.size() > allowed) {
                allowed = written + room_in(dir);
                if (written + block.size() > allowed) refuse(path, dir, written);
            }
            write_all(path, dir, block);
            written += block.size();
        }
    }
    ~TempInflated() {
        if (fd_ >= 0) ::close(fd_);
    }
    TempInflated(const TempInflated&) = delete;
    TempInflated& operator=(const TempInflated&) = delete;
    const std::string& path() const { return path_; }

private:
    // Free bytes a decompression may take: all but 5 % of the file system, and 256 MB.
    static std::uint64_t room_in(const std::string& dir) {
        struct statvfs st {};
        if (::statvfs(dir.c_str(), &st) != 0) return 0;
        const std::uint64_t free = static_cast<std::uint64_t>(st.f_bavail) * st.f_frsize;
        const std::uint64_t total = static_cast<std::uint64_t>(st.f_blocks) * st.f_frsize;
        const std::uint64_t reserve = std::max<std::uint64_t>(total / 20, 256ull << 20);
        return free > reserve ? free - reserve : 0;
    }
    [[noreturn]] static void refuse(const std::string& path, const std::string& dir,
                                    std::uint64_t written) {
        throw InputError("io", path, "",
                         "the decompressed data exceeds the free space of " + dir + " after " +
                             std::to_string(written >> 20) +
                             " MB (set TMPDIR to a larger folder, or decompress the file first)");
    }
    void write_all(const std::string& path, const std::string& dir, std::string_view block) {
        std::size_t done = 0;
        while (done < block.size()) {
            ssize_t n = ::write(fd_, block.data() + done, block.size() - done);
            if (n < 0 && errno == EINTR) continue;
            if (n <= 0) {
                throw InputError(
                    "io", path, "",
                    std::string("cannot decompress to ") + dir + ": " + std::strerror(errno));
            }
            done += static_cast<std::size_t>(n);
        }
    }

    int fd_ = -1;
    std::string path_;
};

// The Assimp formats: a gzipped file is inflated first (Assimp reads only plain files).
void read_mesh_file(const std::string& path, bool gzip, PointSink& sink, const ReadOptions& options,
                    FileInfo& info) {
    std::string head = detail::read_head(path, 96);
    std::error_code ec;
    const std::uint64_t size = gzip ? 0 : std::filesystem::file_size(path, ec);
    const bool binary =
        detect_binary_mesh(head, ec ? 0 : size, lower_extension(path, gzip)) == info.format;
    switch (info.format) {
        case Format::kGltf:
            info.encoding = "JSON";
            break;
        case Format::kDae:
            info.encoding = "XML";
            break;
        default:
            info.encoding = binary ? "binary" : "ascii";
    }
    if (!gzip) {
        detail::read_assimp(path, path, sink, options, info);
        return;
    }
    TempInflated temp(path);
    try {
        detail::read_assimp(path, temp.path(), sink, options, info);
    } catch (const InputError&) {
        rethrow_for(path);
    }
    info.gzip = true;
}

}  // namespace

void check_input_file(const std::string& path) {
    std::error_code ec;
    const auto status = std::filesystem::status(path, ec);
    if (status.type() == std::filesystem::file_type::not_found)
        throw InputError("io", path, "", "no such file");
    if (status.type() == std::filesystem::file_type::directory)
        throw InputError("io", path, "", "is a folder, expected a scan file");
    if (ec) throw InputError("io", path, "", "cannot read: " + ec.message());
    if (::access(path.c_str(), R_OK) != 0)
        throw InputError("io", path, "", std::string("cannot read: ") + std::strerror(errno));
}

Format detect_format(const std::string& path) {
    check_input_file(path);
    bool gzip = false;
    std::string head = detail::read_head(path, kSniffBytes, &gzip);
    if (head.empty()) {
        throw InputError("io", path, "",
                         gzip ? "the gzip file decompresses to nothing" : "the file is empty");
    }
    std::error_code ec;
    const std::uint64_t size = gzip ? 0 : std::filesystem::file_size(path, ec);
    Format f = detect_content(head, lower_extension(path, gzip), ec ? 0 : size);
    if (f == Format::kUnknown && !gzip) {
        std::string ext = lower_extension(path, false);
        if (ext == "laz") return Format::kLaz;
        if (ext == "e57") return Format::kE57;
    }
    return f;
}

namespace {

// The readers that seek in their file: a gzipped one is inflated to a temporary file first (the
// others read gzip as a stream).
bool reads_inflated_copy(Format f) {
    return f == Format::kPly || f == Format::kPcd || f == Format::kLas || f == Format::kLaz ||
           f == Format::kE57;
}

// Reads `file` with the reader of info.format; `gzip` tells the streaming readers to inflate.
void read_by_format(const std::string& file, bool gzip, PointSink& sink, const ReadOptions& options,
                    FileInfo& info) {
    switch (info.format) {
        case Format::kPly:
            return detail::read_ply(file, sink, options, info);
        case Format::kPcd:
            return detail::read_pcd(file, sink, options, info);
        case Format::kLas:
        case Format::kLaz:  // read_las decodes the LASzip-compressed points
            return detail::read_las(file, sink, options, info);
        case Format::kObj:
            return detail::read_obj(file, sink, options, info);
        case Format::kXyz:
            return detail::read_xyz(file, sink, options, info);
        case Format::kGltf:
        case Format::kGlb:
        case Format::kFbx:
        case Format::kStl:
        case Format::kDae:
        case Format::k3ds:
            return read_mesh_file(file, gzip, sink, options, info);
        case Format::kE57:
            return detail::read_e57(file, sink, options, info);
        case Format::kUnknown:
            break;
    }
    throw FormatError("io", file, at_byte(0),
                      "unrecognised file format (expected PLY, PCD, OBJ, LAS, E57, LAZ, "
                      "glTF/GLB, FBX, STL, COLLADA, 3DS or a text point list, optionally "
                      "gzipped)");
}

}  // namespace

FileInfo read_points(const std::string& path, PointSink& sink, const ReadOptions& options) {
    options.validate();
    check_input_file(path);
    FileInfo info;
    info.path = path;
    bool gzip = false;
    detail::read_head(path, 4, &gzip);
    info.format = detect_format(path);
    if (!gzip || !reads_inflated_copy(info.format)) {
        read_by_format(path, gzip, sink, options, info);
        return info;
    }
    TempInflated temp(path);
    try {
        read_by_format(temp.path(), false, sink, options, info);
    } catch (const InputError&) {
        rethrow_for(path);
    }
    info.path = path;
    info.gzip = true;
    return info;
}

namespace {
class CollectSink : public PointSink {
public:
    explicit CollectSink(Scan& scan) : scan_(scan) {}
    // Reserving the declared count keeps peak memory at the final cloud (no doubling on growth).
    void begin(const FileInfo& info) override {
        if (info.declared_points > 0 && info.declared_points < (1ull << 32)) {
            reserve_huge(scan_.cloud.positions, info.declared_points);
        }
    }
    void consume(const PointCloud& chunk) override {
        auto& c = scan_.cloud;
        if (c.empty()) c.origin = chunk.origin;
        c.positions.insert(c.positions.end(), chunk.positions.begin(), chunk.positions.end());
        c.normals.insert(c.normals.end(), chunk.normals.begin(), chunk.normals.end());
        c.colors.insert(c.colors.end(), chunk.colors.begin(), chunk.colors.end());
        c.intensities.insert(c.intensities.end(), chunk.intensities.begin(),
                             chunk.intensities.end());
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
