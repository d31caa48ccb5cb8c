#include <array>

#include "floorscan/io/laz_chunk.h"
#include "floorscan/io/laz_items.h"

// Layered chunks (compressor 3): the POINT14 and RGB14/RGBNIR14 decoders of LASzip's
// lasreaditemcompressed_v3.cpp. A chunk holds the raw first point, its point count, the byte size
// of every layer, then the layers. Only the layers the reader needs are decoded: returns and
// x y (which every other layer's contexts come from), z, and the intensity and colour layers when
// asked; classification, flags, scan angle, user data, point source, GPS time, NIR and extra
// bytes are skipped. Each of the four scanner channels keeps its own contexts.
namespace floorscan::io::laz {

namespace {

constexpr int kPoint14Layers =
    9;  // xy, z, classification, flags, intensity, angle, user, source, gps
constexpr int kLayerXy = 0, kLayerZ = 1, kLayerIntensity = 4;

// The state of one scanner channel for the returns, x y, z and intensity layers.
struct Channel {
    Channel() {
        for (auto& m : changed) m.init(128);
        for (auto& m : number_of_returns) m.init(16);
        for (auto& m : return_number) m.init(16);
    }
    void start(const Channel& from) {
        start(from.x, from.y, from.z, from.intensity, from.r, from.n);
    }
    void start(std::int32_t px, std::int32_t py, std::int32_t pz, std::uint16_t pi,
               std::uint32_t pr, std::uint32_t pn) {
        for (auto& m : changed) m.reset();
        scanner_channel.reset();
        for (auto& m : number_of_returns) m.reset();
        for (auto& m : return_number) m.reset();
        return_gps_same.reset();
        dx.reset();
        dy.reset();
        dz.reset();
        di.reset();
        for (int i = 0; i < 12; ++i) {
            median_x[i].reset();
            median_y[i].reset();
        }
        last_z.fill(pz);
        last_intensity.fill(pi);
        x = px;
        y = py;
        z = pz;
        intensity = pi;
        r = pr;
        n = pn;
        gps_changed = false;
        unused = false;
    }

    bool unused = true;
    std::int32_t x = 0, y = 0, z = 0;
    std::uint16_t intensity = 0;
    std::uint32_t r = 0, n = 0;
    bool gps_changed = false;
    SymbolModel changed[8];
    SymbolModel scanner_channel{3};
    SymbolModel number_of_returns[16], return_number[16];
    SymbolModel return_gps_same{13};
    IntegerDecoder dx{32, 2}, dy{32, 22}, dz{32, 20}, di{16, 4};
    Median5 median_x[12], median_y[12];
    std::array<std::int32_t, 8> last_z{};
    std::array<std::uint16_t, 8> last_intensity{};
};

struct RgbChannel {
    bool unused = true;
    RgbDecoder rgb;
};

class LayeredDecoder : public ChunkDecoder {
public:
    LayeredDecoder(const PointLayout& layout, Wanted wanted) : layout_(layout), wanted_(wanted) {
        layers_ = kPoint14Layers + (layout.rgb ? (layout.nir ? 2 : 1) : 0) +
                  static_cast<int>(layout.extra_bytes);
    }

    void decode(const std::uint8_t* begin, const std::uint8_t* end, std::uint64_t file_offset,
                std::uint32_t count, Record* out) override {
        if (count == 0) return;
        if (count == 1 && static_cast<std::size_t>(end - begin) >= layout_.point_size) {
            start_chunk(begin, out[0]);  // a lone point is stored raw; its layers are empty
            return;
        }
        const std::size_t header = layout_.point_size + 4 + 4 * static_cast<std::size_t>(layers_);
        if (static_cast<std::size_t>(end - begin) < header) {
            throw DecodeError(file_offset, "the chunk is shorter than its first point and its " +
                                               std::to_string(layers_) + " layer sizes");
        }
        start_chunk(begin, out[0]);
        open_layers(begin, end, file_offset);
        for (std::uint32_t i = 1; i < count; ++i) {
            Record& rec = out[i];
            read_point(rec);
            if (layout_.rgb && wanted_.rgb) {
                read_rgb(rec.rgb);
            } else {
                rec.rgb[0] = rec.rgb[1] = rec.rgb[2] = 0;
            }
        }
    }

private:
    void start_chunk(const std::uint8_t* raw, Record& first) {
        first.x = load_le<std::int32_t>(raw);
        first.y = load_le<std::int32_t>(raw + 4);
        first.z = load_le<std::int32_t>(raw + 8);
        first.intensity = load_le<std::uint16_t>(raw + 12);
        const std::uint32_t r = raw[14] & 15, n = raw[14] >> 4;
        current_ = (raw[15] >> 4) & 3;
        for (auto& c : channels_) c.unused = true;
        channels_[current_].start(first.x, first.y, first.z, first.intensity, r, n);
        for (auto& c : rgb_channels_) c.unused = true;
        for (int c = 0; c < 3; ++c) first.rgb[c] = 0;
        if (layout_.rgb) {
            const std::uint8_t* rgb = raw + 30;
            RgbChannel& ch = rgb_channels_[current_];
            ch.rgb.init(rgb);
            ch.unused = false;
            rgb_current_ = current_;
            for (int c = 0; c < 3; ++c) first.rgb[c] = ch.rgb.last[c];
        }
    }

    // Reads the layer sizes and starts a decoder on each layer this reader uses.
    void open_layers(const std::uint8_t* begin, const std::uint8_t* end,
                     std::uint64_t file_offset) {
        const std::uint8_t* sizes = begin + layout_.point_size + 4;
        const std::uint8_t* data = sizes + std::size_t{4} * layers_;
        auto offset = [&](const std::uint8_t* p) { return file_offset + (p - begin); };
        const std::uint8_t* layer[kPoint14Layers + 2];
        std::uint32_t size[kPoint14Layers + 2];
        for (int i = 0; i < layers_; ++i) {
            const std::uint32_t s = load_le<std::uint32_t>(sizes + std::size_t{4} * i);
            if (static_cast<std::uint64_t>(end - data) < s) {
                throw DecodeError(offset(sizes + std::size_t{4} * i),
                                  "layer " + std::to_string(i) + " of " + std::to_string(s) +
                                      " bytes runs past the end of its chunk");
            }
            if (i < kPoint14Layers + 2) {
                layer[i] = data;
                size[i] = s;
            }
            data += s;
        }
        auto open = [&](ArithmeticDecoder& dec, int i) {
            dec.init(ByteInput(layer[i], layer[i] + size[i], offset(layer[i])));
        };
        open(xy_, kLayerXy);
        z_changes_ = size[kLayerZ] != 0;
        if (z_changes_) open(z_, kLayerZ);
        intensity_changes_ = wanted_.intensity && size[kLayerIntensity] != 0;
        if (intensity_changes_) open(intensity_, kLayerIntensity);
        rgb_changes_ = layout_.rgb && wanted_.rgb && size[kPoint14Layers] != 0;
        if (rgb_changes_) open(rgb_, kPoint14Layers);
    }

    // The returns and x y layer, then z and intensity.
    void read_point(Record& rec) {
        Channel* c = &channels_[current_];
        const std::uint32_t last_context =
            (c->r == 1 ? 1 : 0) + (c->r >= c->n ? 2 : 0) + (c->gps_changed ? 4 : 0);
        const std::uint32_t changed = xy_.decode_symbol(c->changed[last_context]);
        if (changed & (1 << 6)) c = switch_channel(*c);
        const bool gps_changed = (changed & (1 << 4)) != 0;
        const std::uint32_t n =
            changed & (1 << 2) ? xy_.decode_symbol(c->number_of_returns[c->n]) : c->n;
        c->n = n;
        c->r = read_return_number(*c, changed & 3, gps_changed);
        const std::uint32_t r = c->r;
        const std::uint32_t m = kReturnMap6[n][r];
        const std::uint32_t l = return_level(n, r);
        const std::uint32_t cpr = (r == 1 ? 2 : 0) + (r >= n ? 1 : 0);
        const std::uint32_t single = n == 1;
        const std::uint32_t mi = (m << 1) | (gps_changed ? 1 : 0);
        std::int32_t diff = c->dx.decompress(xy_, c->median_x[mi].get(), single);
        c->x = static_cast<std::int32_t>(static_cast<std::uint32_t>(c->x) +
                                         static_cast<std::uint32_t>(diff));
        c->median_x[mi].add(diff);
        std::uint32_t k = c->dx.k();
        diff = c->dy.decompress(xy_, c->median_y[mi].get(), single + (k < 20 ? k & ~1u : 20));
        c->y = static_cast<std::int32_t>(static_cast<std::uint32_t>(c->y) +
                                         static_cast<std::uint32_t>(diff));
        c->median_y[mi].add(diff);
        if (z_changes_) {
            k = (c->dx.k() + c->dy.k()) / 2;
            c->z = c->dz.decompress(z_, c->last_z[l], single + (k < 18 ? k & ~1u : 18));
            c->last_z[l] = c->z;
        }
        if (intensity_changes_) {
            const std::uint32_t ii = (cpr << 1) | (gps_changed ? 1 : 0);
            c->intensity = static_cast<std::uint16_t>(
                c->di.decompress(intensity_, c->last_intensity[ii], cpr));
            c->last_intensity[ii] = c->intensity;
        }
        rec.x = c->x;
        rec.y = c->y;
        rec.z = c->z;
        rec.intensity = c->intensity;
        c->gps_changed = gps_changed;
    }

    Channel* switch_channel(const Channel& from) {
        const std::uint32_t diff = xy_.decode_symbol(channels_[current_].scanner_channel);
        const std::uint32_t next = (current_ + diff + 1) % 4;
        if (channels_[next].unused) channels_[next].start(from);
        current_ = next;
        return &channels_[next];
    }

    std::uint32_t read_return_number(Channel& c, std::uint32_t how, bool gps_changed) {
        const std::uint32_t last_r = c.r;
        if (how == 0) return last_r;
        if (how == 1) return (last_r + 1) % 16;
        if (how == 2) return (last_r + 15) % 16;
        if (gps_changed) return xy_.decode_symbol(c.return_number[last_r]);
        return (last_r + xy_.decode_symbol(c.return_gps_same) + 2) % 16;
    }

    // Version 3 keeps coding against the previous channel's colour after a switch to a channel
    // already seen in the chunk (LASzip's behaviour, which its version 4 corrects).
    void read_rgb(std::uint16_t out[3]) {
        std::uint16_t* last = rgb_channels_[rgb_current_].rgb.last;
        if (rgb_current_ != current_) {
            rgb_current_ = current_;
            RgbChannel& ch = rgb_channels_[current_];
            if (ch.unused) {
                ch.rgb.reset_models();
                for (int i = 0; i < 3; ++i) ch.rgb.last[i] = last[i];
                ch.unused = false;
                last = ch.rgb.last;
            }
        }
        if (rgb_changes_) rgb_channels_[rgb_current_].rgb.decode(rgb_, last, last);
        for (int i = 0; i < 3; ++i) out[i] = last[i];
    }

    PointLayout layout_;
    Wanted wanted_;
    int layers_ = kPoint14Layers;
    ArithmeticDecoder xy_, z_, intensity_, rgb_;
    bool z_changes_ = false, intensity_changes_ = false, rgb_changes_ = false;
    std::array<Channel, 4> channels_;
    std::array<RgbChannel, 4> rgb_channels_;
    std::uint32_t current_ = 0, rgb_current_ = 0;
};

}  // namespace

std::unique_ptr<ChunkDecoder> make_layered_decoder(const PointLayout& layout, Wanted wanted) {
    return std::make_unique<LayeredDecoder>(layout, wanted);
}

}  // namespace floorscan::io::laz
