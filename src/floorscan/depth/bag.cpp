#include "floorscan/depth/bag.h"

#include <lz4frame.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <deque>
#include <map>
#include <memory>
#include <string_view>

#include "floorscan/core/error.h"
#include "floorscan/core/log.h"
#include "floorscan/depth/file_bytes.h"

namespace floorscan::depth {

namespace {
constexpr char kMagic[] = "#ROSBAG V2.0\n";
constexpr std::size_t kMagicLen = sizeof(kMagic) - 1;
constexpr std::uint8_t kOpMessage = 0x02;
constexpr std::uint8_t kOpChunk = 0x05;
constexpr std::uint8_t kOpConnection = 0x07;
// A recording of a 1280x720 sensor at 90 fps for minutes stays below this per chunk.
constexpr std::size_t kMaxChunkBytes = std::size_t{1} << 30;

// Bounds-checked little-endian reads over one buffer; errors name the file and the byte in it
// (for chunk contents: the chunk's byte and the offset inside the decompressed chunk).
class Cursor {
public:
    Cursor(std::string_view data, const std::string& path, std::string where, std::size_t base)
        : data_(data), path_(path), where_(std::move(where)), base_(base) {}

    std::size_t pos() const { return pos_; }
    bool done() const { return pos_ >= data_.size(); }
    std::size_t left() const { return data_.size() - pos_; }

    [[noreturn]] void fail(const std::string& what) const {
        std::string position =
            where_.empty() ? at_byte(base_ + pos_) : where_ + ", offset " + std::to_string(pos_);
        throw FormatError("depth", path_, position, what);
    }
    std::string_view bytes(std::size_t n) {
        if (n > left())
            fail("truncated: needs " + std::to_string(n) + " bytes, " + std::to_string(left()) +
                 " left");
        std::string_view out = data_.substr(pos_, n);
        pos_ += n;
        return out;
    }
    std::uint8_t u8() { return static_cast<std::uint8_t>(bytes(1)[0]); }
    std::uint32_t u32() {
        auto b = bytes(4);
        std::uint32_t v;
        std::memcpy(&v, b.data(), 4);
        return v;
    }
    float f32() {
        auto b = bytes(4);
        float v;
        std::memcpy(&v, b.data(), 4);
        return v;
    }
    double f64() {
        auto b = bytes(8);
        double v;
        std::memcpy(&v, b.data(), 8);
        return v;
    }
    std::string_view string() { return bytes(u32()); }

private:
    std::string_view data_;
    const std::string& path_;
    std::string where_;
    std::size_t base_;
    std::size_t pos_ = 0;
};

using Fields = std::map<std::string, std::string_view, std::less<>>;

Fields parse_fields(std::string_view header, Cursor& context) {
    Fields fields;
    std::size_t p = 0;
    while (p < header.size()) {
        if (header.size() - p < 4) context.fail("bad record header: truncated field length");
        std::uint32_t len;
        std::memcpy(&len, header.data() + p, 4);
        p += 4;
        if (len > header.size() - p) context.fail("bad record header: field overruns header");
        std::string_view field = header.substr(p, len);
        p += len;
        auto eq = field.find('=');
        if (eq == std::string_view::npos) context.fail("bad record header: field without '='");
        fields.emplace(std::string(field.substr(0, eq)), field.substr(eq + 1));
    }
    return fields;
}

std::uint32_t field_u32(const Fields& f, const char* name, Cursor& context) {
    auto it = f.find(name);
    if (it == f.end() || it->second.size() != 4) {
        context.fail(std::string("record lacks a 4-byte \"") + name + "\" field");
    }
    std::uint32_t v;
    std::memcpy(&v, it->second.data(), 4);
    return v;
}

struct Record {
    Fields fields;
    std::string_view data;
    std::size_t offset;  // within the buffer the cursor walks
};

Record next_record(Cursor& c) {
    Record r;
    r.offset = c.pos();
    std::string_view header = c.string();
    r.fields = parse_fields(header, c);
    r.data = c.string();
    return r;
}

std::string decompress_lz4(std::string_view in, std::size_t size, Cursor& context) {
    std::string out(size, '\0');
    LZ4F_dctx* raw = nullptr;
    if (LZ4F_isError(LZ4F_createDecompressionContext(&raw, LZ4F_VERSION))) {
        context.fail("cannot create an LZ4 decompression context");
    }
    std::unique_ptr<LZ4F_dctx, decltype(&LZ4F_freeDecompressionContext)> ctx(
        raw, LZ4F_freeDecompressionContext);
    std::size_t in_pos = 0, out_pos = 0;
    std::size_t hint = 1;
    while (in_pos < in.size() && hint != 0) {
        std::size_t dst = out.size() - out_pos;
        std::size_t src = in.size() - in_pos;
        hint = LZ4F_decompress(ctx.get(), out.data() + out_pos, &dst, in.data() + in_pos, &src,
                               nullptr);
        if (LZ4F_isError(hint)) {
            context.fail(std::string("bad LZ4 chunk: ") + LZ4F_getErrorName(hint));
        }
        in_pos += src;
        out_pos += dst;
        if (src == 0 && dst == 0) break;
    }
    if (hint != 0 || out_pos != size) {
        context.fail("LZ4 chunk decompresses to " + std::to_string(out_pos) +
                     " bytes, its header says " + std::to_string(size));
    }
    return out;
}

struct Connection {
    std::string topic;
    std::string type;
};

struct Message {
    std::uint32_t conn;
    double time_s;
    std::string_view data;
    std::size_t chunk_offset;  // file byte of the chunk (or message) holding it
};

void skip_header(Cursor& c) {
    c.u32();     // seq
    c.u32();     // stamp sec
    c.u32();     // stamp nsec
    c.string();  // frame_id
}

struct BagState {
    const std::string& path;
    std::map<std::uint32_t, Connection> connections;
    std::vector<Message> messages;
    std::deque<std::string> chunks;  // decompressed contents; deque keeps messages' views valid
    BagRecording* rec;
};

double record_time(const Fields& fields) {
    auto time = fields.find("time");
    if (time == fields.end() || time->second.size() != 8) return 0.0;
    std::uint32_t sec, nsec;
    std::memcpy(&sec, time->second.data(), 4);
    std::memcpy(&nsec, time->second.data() + 4, 4);
    return sec + nsec * 1e-9;
}

// Walks the records of the file (top = true) or of one decompressed chunk. Connection and
// message records are collected; chunks are opened and walked once (chunks hold no chunks).
void scan_records(Cursor& c, std::size_t chunk_offset, bool top, BagState& state) {
    while (!c.done()) {
        Record r = next_record(c);
        auto op_it = r.fields.find("op");
        if (op_it == r.fields.end() || op_it->second.size() != 1) c.fail("record without op");
        auto op = static_cast<std::uint8_t>(op_it->second[0]);
        if (op == kOpConnection) {
            std::uint32_t id = field_u32(r.fields, "conn", c);
            Fields info = parse_fields(r.data, c);
            Connection conn;
            auto topic = r.fields.find("topic");
            if (topic != r.fields.end()) conn.topic = std::string(topic->second);
            auto type = info.find("type");
            if (type != info.end()) conn.type = std::string(type->second);
            state.connections[id] = conn;
        } else if (op == kOpMessage) {
            std::uint32_t conn = field_u32(r.fields, "conn", c);
            state.messages.push_back(
                {conn, record_time(r.fields), r.data, top ? kMagicLen + r.offset : chunk_offset});
        } else if (op == kOpChunk && top) {
            auto comp = r.fields.find("compression");
            std::string compression = comp == r.fields.end() ? "" : std::string(comp->second);
            std::uint32_t size = field_u32(r.fields, "size", c);
            if (size > kMaxChunkBytes) c.fail("chunk declares " + std::to_string(size) + " bytes");
            std::size_t file_offset = kMagicLen + r.offset;
            std::string where = "chunk at byte " + std::to_string(file_offset);
            Cursor chunk_ctx(r.data, state.path, where, 0);
            if (compression == "lz4") {
                // LZ4 cannot expand data more than about 255 times.
                if (size / 255 > r.data.size() + 64) c.fail("LZ4 chunk size is impossible");
                state.chunks.push_back(decompress_lz4(r.data, size, chunk_ctx));
            } else if (compression == "none") {
                if (size != r.data.size()) c.fail("uncompressed chunk size disagrees with data");
                state.chunks.emplace_back(r.data);
            } else {
                c.fail("unsupported chunk compression \"" + compression + "\" (lz4, none)");
            }
            state.rec->compressions.push_back(compression);
            ++state.rec->chunks;
            Cursor inner(state.chunks.back(), state.path, where, 0);
            scan_records(inner, file_offset, false, state);
        }
    }
}

bool topic_ends_with(const std::string& topic, std::string_view suffix) {
    return topic.size() >= suffix.size() &&
           topic.compare(topic.size() - suffix.size(), suffix.size(), suffix) == 0;
}

bool is_depth_encoding(std::string_view e) {
    return e == "mono16" || e == "16UC1" || e == "z16" || e == "Z16" || e == "32FC1";
}

DepthFrame decode_image(const Message& m, const BagRecording& rec, const std::string& path,
                        std::size_t index) {
    Cursor c(m.data, path,
             "depth message " + std::to_string(index) + " (chunk at byte " +
                 std::to_string(m.chunk_offset) + ")",
             0);
    skip_header(c);
    std::uint32_t height = c.u32();
    std::uint32_t width = c.u32();
    std::string encoding(c.string());
    std::uint8_t big = c.u8();
    std::uint32_t step = c.u32();
    std::uint32_t size = c.u32();
    if (width == 0 || height == 0 || width > 8192 || height > 8192) {
        c.fail("implausible image size " + std::to_string(width) + "x" + std::to_string(height));
    }
    if (!is_depth_encoding(encoding)) c.fail("image encoding \"" + encoding + "\" is not depth");
    std::size_t item = encoding == "32FC1" ? 4 : 2;
    if (step < width * item) c.fail("row step " + std::to_string(step) + " is too short");
    if (size < static_cast<std::uint64_t>(step) * height || size > c.left()) {
        c.fail("image data is shorter than height x step");
    }
    std::string_view data = c.bytes(size);
    DepthFrame frame;
    frame.source = path + "#" + std::to_string(index);
    frame.width = static_cast<int>(width);
    frame.height = static_cast<int>(height);
    frame.timestamp_s = m.time_s;
    frame.mm.resize(static_cast<std::size_t>(width) * height);
    const double unit_mm = rec.depth_units_m * 1000.0;
    frame.unit_mm = item == 2 ? unit_mm : 0.0;
    const auto* u = reinterpret_cast<const unsigned char*>(data.data());
    for (std::uint32_t y = 0; y < height; ++y) {
        const unsigned char* row = u + static_cast<std::size_t>(y) * step;
        float* out = frame.mm.data() + static_cast<std::size_t>(y) * width;
        for (std::size_t x = 0; x < width; ++x) {
            if (item == 2) {
                unsigned v =
                    big ? (row[2 * x] << 8) | row[2 * x + 1] : row[2 * x] | (row[2 * x + 1] << 8);
                out[x] = static_cast<float>(v * unit_mm);
            } else {
                unsigned char b[4];
                std::memcpy(b, row + 4 * x, 4);
                if (big) std::reverse(b, b + 4);
                float v;
                std::memcpy(&v, b, 4);
                out[x] = std::isfinite(v) && v > 0 ? static_cast<float>(v * 1000.0) : 0.0f;
            }
        }
    }
    return frame;
}

void decode_camera_info(const Message& m, Intrinsics* intr, const std::string& path) {
    Cursor c(m.data, path,
             "camera_info message (chunk at byte " + std::to_string(m.chunk_offset) + ")", 0);
    skip_header(c);
    c.u32();     // height
    c.u32();     // width
    c.string();  // distortion model
    std::uint32_t nd = c.u32();
    if (nd > 64) c.fail("too many distortion coefficients");
    for (std::uint32_t i = 0; i < nd; ++i) c.f64();
    double k[9];
    for (double& v : k) v = c.f64();
    if (!(k[0] > 0) || !(k[4] > 0) || !std::isfinite(k[0]) || !std::isfinite(k[4])) {
        c.fail("camera matrix has no positive focal length");
    }
    intr->fx = k[0];
    intr->cx = k[2];
    intr->fy = k[4];
    intr->cy = k[5];
    intr->known = true;
}
}  // namespace

namespace {
// The depth stream: a sensor_msgs/Image topic, preferring RealSense's ".../Depth_N/image/data".
std::uint32_t find_depth_topic(const BagState& state, BagRecording& rec, const std::string& path) {
    std::uint32_t depth_conn = 0;
    bool found = false;
    for (const auto& [id, conn] : state.connections) {
        if (conn.type != "sensor_msgs/Image") continue;
        bool named_depth = conn.topic.find("Depth") != std::string::npos ||
                           conn.topic.find("depth") != std::string::npos;
        if (named_depth || !found) {
            depth_conn = id;
            rec.depth_topic = conn.topic;
            found = true;
            if (named_depth) break;
        }
    }
    if (!found) {
        throw InputError("depth", path, "", "no sensor_msgs/Image depth topic in the bag");
    }
    return depth_conn;
}

// The camera info beside the depth topic, the Depth Units and Stereo Baseline options and the
// device name.
void read_metadata(const BagState& state, BagRecording& rec, const std::string& path) {
    // ".../Depth_0/image/data" -> ".../Depth_0/info/camera_info"
    std::string prefix = rec.depth_topic;
    auto image_pos = prefix.rfind("/image");
    if (image_pos != std::string::npos) prefix = prefix.substr(0, image_pos);
    for (const auto& m : state.messages) {
        auto it = state.connections.find(m.conn);
        if (it == state.connections.end()) continue;
        const Connection& conn = it->second;
        if (conn.type == "sensor_msgs/CameraInfo" && !rec.intrinsics.known &&
            conn.topic.rfind(prefix, 0) == 0) {
            decode_camera_info(m, &rec.intrinsics, path);
        } else if (conn.type == "std_msgs/Float32" && m.data.size() >= 4) {
            float v;
            std::memcpy(&v, m.data.data(), 4);
            if (topic_ends_with(conn.topic, "/option/Depth Units/value") && v > 0 &&
                std::isfinite(v)) {
                // A float32 (0.001f = 0.0010000000475 m): the decimal it stands for keeps
                // 16-bit depths whole multiples of the unit (2013 mm, not 2013.0001 mm).
                rec.depth_units_m = decimal_from_float(v);
                rec.depth_units_from_file = true;
            } else if (topic_ends_with(conn.topic, "/option/Stereo Baseline/value") && v > 0 &&
                       std::isfinite(v)) {
                rec.intrinsics.baseline_mm = decimal_from_float(v);
            }
        } else if (conn.type == "diagnostic_msgs/KeyValue" &&
                   topic_ends_with(conn.topic, "/info") && rec.device.empty()) {
            Cursor c(m.data, path, "info message", 0);
            std::string_view key = c.string();
            std::string_view value = c.string();
            if (key == "Name") rec.device = std::string(value);
        }
    }
}
}  // namespace

BagRecording read_bag(const std::string& path, std::size_t max_frames) {
    const std::string bytes = read_file_bytes(path);
    if (bytes.size() < kMagicLen || bytes.compare(0, kMagicLen, kMagic) != 0) {
        throw FormatError("depth", path, at_byte(0),
                          "not a ROS bag v2.0 file (#ROSBAG V2.0 missing)");
    }
    BagRecording rec;
    BagState state{path, {}, {}, {}, &rec};
    Cursor top(std::string_view(bytes).substr(kMagicLen), path, "", kMagicLen);
    scan_records(top, 0, true, state);

    const std::uint32_t depth_conn = find_depth_topic(state, rec, path);
    read_metadata(state, rec, path);
    rec.intrinsics.depth_scale_mm = rec.depth_units_m * 1000.0;
    std::size_t index = 0;
    for (const auto& m : state.messages) {
        if (m.conn != depth_conn) continue;
        DepthFrame frame = decode_image(m, rec, path, index++);
        if (rec.encoding.empty()) {
            Cursor c(m.data, path, "", 0);
            skip_header(c);
            c.u32();
            c.u32();
            rec.encoding = std::string(c.string());
        }
        if (!rec.frames.empty() &&
            (frame.width != rec.frames[0].width || frame.height != rec.frames[0].height)) {
            throw InputError("depth", frame.source, "",
                             "depth frame size changes inside the recording");
        }
        rec.frames.push_back(std::move(frame));
        if (max_frames && rec.frames.size() >= max_frames) break;
    }
    if (rec.frames.empty()) {
        throw InputError("depth", path, "",
                         "the depth topic " + rec.depth_topic + " has no frames");
    }
    if (!rec.depth_units_from_file) {
        log::warn(path + ": no Depth Units option in the bag, assuming 1 mm per unit");
    }
    return rec;
}

}  // namespace floorscan::depth
