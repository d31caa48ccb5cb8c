#include <array>

#include "floorscan/io/laz_chunk.h"
#include "floorscan/io/laz_items.h"

// Pointwise chunks (compressor 2): the item decoders of LASzip's lasreaditemcompressed_v2.cpp
// (POINT10, GPSTIME11, RGB12 and BYTE, version 2), all in one arithmetic stream. Every field is
// decoded, whether the caller keeps it or not, because each one moves the shared stream on.
namespace floorscan::io::laz {

namespace {

std::uint32_t wrap_add(std::uint32_t a, std::int32_t b) {
    return a + static_cast<std::uint32_t>(b);
}

// LAS point format 0: x y z, intensity, the return bit byte, classification, scan angle rank,
// user data, point source ID. Each field is coded against the previous point.
class Point10 {
public:
    void init(const std::uint8_t* raw) {
        changed_.reset();
        intensity_ic_.reset();
        scan_angle_[0].reset();
        scan_angle_[1].reset();
        source_ic_.reset();
        bit_byte_.next_chunk();
        classification_.next_chunk();
        user_data_.next_chunk();
        dx_.reset();
        dy_.reset();
        dz_.reset();
        for (int i = 0; i < 16; ++i) {
            median_x_[i].reset();
            median_y_[i].reset();
            last_intensity_[i] = 0;
        }
        last_height_.fill(0);
        x_ = load_le<std::int32_t>(raw);
        y_ = load_le<std::int32_t>(raw + 4);
        z_ = load_le<std::int32_t>(raw + 8);
        intensity_ = 0;  // LASzip codes the first intensity against zero
        bits_ = raw[14];
        classification_byte_ = raw[15];
        scan_angle_byte_ = raw[16];
        user_data_byte_ = raw[17];
        source_ = load_le<std::uint16_t>(raw + 18);
    }

    void read(ArithmeticDecoder& dec, Record& out) {
        const std::uint32_t changed = dec.decode_symbol(changed_);
        std::uint32_t m;
        if (changed != 0) {
            m = read_attributes(dec, changed);
        } else {
            m = kReturnMap[(bits_ >> 3) & 7][bits_ & 7];
        }
        const std::uint32_t n = (bits_ >> 3) & 7;
        const std::uint32_t l = return_level(n, bits_ & 7);
        const std::uint32_t single = n == 1;
        std::int32_t diff = dx_.decompress(dec, median_x_[m].get(), single);
        x_ = static_cast<std::int32_t>(wrap_add(static_cast<std::uint32_t>(x_), diff));
        median_x_[m].add(diff);
        std::uint32_t k = dx_.k();
        diff = dy_.decompress(dec, median_y_[m].get(), single + (k < 20 ? k & ~1u : 20));
        y_ = static_cast<std::int32_t>(wrap_add(static_cast<std::uint32_t>(y_), diff));
        median_y_[m].add(diff);
        k = (dx_.k() + dy_.k()) / 2;
        z_ = dz_.decompress(dec, last_height_[l], single + (k < 18 ? k & ~1u : 18));
        last_height_[l] = z_;
        out.x = x_;
        out.y = y_;
        out.z = z_;
        out.intensity = intensity_;
    }

private:
    // The fields other than x y z flagged in `changed`; returns the return map context m.
    std::uint32_t read_attributes(ArithmeticDecoder& dec, std::uint32_t changed) {
        if (changed & 32) bits_ = static_cast<std::uint8_t>(dec.decode_symbol(bit_byte_[bits_]));
        const std::uint32_t m = kReturnMap[(bits_ >> 3) & 7][bits_ & 7];
        if (changed & 16) {
            intensity_ = static_cast<std::uint16_t>(
                intensity_ic_.decompress(dec, last_intensity_[m], m < 3 ? m : 3));
            last_intensity_[m] = intensity_;
        } else {
            intensity_ = last_intensity_[m];
        }
        if (changed & 8) {
            classification_byte_ =
                static_cast<std::uint8_t>(dec.decode_symbol(classification_[classification_byte_]));
        }
        if (changed & 4) {
            const std::uint32_t v = dec.decode_symbol(scan_angle_[(bits_ >> 6) & 1]);
            scan_angle_byte_ = fold_u8(static_cast<std::int32_t>(v + scan_angle_byte_));
        }
        if (changed & 2) {
            user_data_byte_ =
                static_cast<std::uint8_t>(dec.decode_symbol(user_data_[user_data_byte_]));
        }
        if (changed & 1) {
            source_ = static_cast<std::uint16_t>(source_ic_.decompress(dec, source_, 0));
        }
        return m;
    }

    SymbolModel changed_{64};
    IntegerDecoder intensity_ic_{16, 4};
    SymbolModel scan_angle_[2] = {SymbolModel(256), SymbolModel(256)};
    IntegerDecoder source_ic_{16, 1};
    LazyModels bit_byte_{256}, classification_{256}, user_data_{256};
    IntegerDecoder dx_{32, 2}, dy_{32, 22}, dz_{32, 20};
    Median5 median_x_[16], median_y_[16];
    std::uint16_t last_intensity_[16] = {};
    std::array<std::int32_t, 8> last_height_{};
    std::int32_t x_ = 0, y_ = 0, z_ = 0;
    std::uint16_t intensity_ = 0, source_ = 0;
    std::uint8_t bits_ = 0, classification_byte_ = 0, scan_angle_byte_ = 0, user_data_byte_ = 0;
};

// GPS time (version 2): the difference to the previous time as a multiple of the last
// difference, in up to four interleaved sequences.
class GpsTime11 {
public:
    void init(const std::uint8_t* raw) {
        multi_.reset();
        zero_diff_.reset();
        ic_.reset();
        last_ = next_ = 0;
        for (int i = 0; i < 4; ++i) {
            time_[i] = 0;
            diff_[i] = 0;
            extreme_[i] = 0;
        }
        time_[0] = load_le<std::uint64_t>(raw);
    }

    void read(ArithmeticDecoder& dec) {
        // A switch to another sequence codes the time again: a loop, not LASzip's recursion, so
        // a corrupt stream cannot exhaust the stack.
        for (int guard = 0; guard < 1 << 20; ++guard) {
            if (diff_[last_] == 0 ? read_after_zero(dec) : read_multiple(dec)) return;
        }
        throw DecodeError(dec.file_offset(), "GPS time sequence switches do not end");
    }

private:
    static constexpr std::int32_t kMulti = 500, kMultiMinus = -10;
    static constexpr std::uint32_t kUnchanged = kMulti - kMultiMinus + 1;  // 511
    static constexpr std::uint32_t kCodeFull = kMulti - kMultiMinus + 2;   // 512
    static constexpr std::uint32_t kTotal = kMulti - kMultiMinus + 6;      // 516

    static std::int32_t times(std::int32_t a, std::int32_t b) {
        return static_cast<std::int32_t>(static_cast<std::uint32_t>(a) *
                                         static_cast<std::uint32_t>(b));
    }
    void add(std::int32_t d) { time_[last_] += static_cast<std::uint64_t>(std::int64_t{d}); }
    void read_full(ArithmeticDecoder& dec) {
        next_ = (next_ + 1) & 3;
        const auto high = static_cast<std::uint32_t>(
            ic_.decompress(dec, static_cast<std::int32_t>(time_[last_] >> 32), 8));
        time_[next_] = (std::uint64_t{high} << 32) | dec.read_int();
        last_ = next_;
        diff_[last_] = 0;
        extreme_[last_] = 0;
    }
    void count_extreme(std::int32_t d) {
        if (++extreme_[last_] > 3) {
            diff_[last_] = d;
            extreme_[last_] = 0;
        }
    }
    // Returns false when the sequence changed and the time follows.
    bool read_after_zero(ArithmeticDecoder& dec) {
        const std::uint32_t multi = dec.decode_symbol(zero_diff_);
        if (multi == 1) {
            diff_[last_] = ic_.decompress(dec, 0, 0);
            add(diff_[last_]);
            extreme_[last_] = 0;
        } else if (multi == 2) {
            read_full(dec);
        } else if (multi > 2) {
            last_ = (last_ + multi - 2) & 3;
            return false;
        }
        return true;
    }
    bool read_multiple(ArithmeticDecoder& dec) {
        const std::uint32_t multi = dec.decode_symbol(multi_);
        const std::int32_t last_diff = diff_[last_];
        if (multi == 1) {
            add(ic_.decompress(dec, last_diff, 1));
            extreme_[last_] = 0;
        } else if (multi < kUnchanged) {
            std::int32_t d;
            const auto mi = static_cast<std::int32_t>(multi);
            if (multi == 0) {
                d = ic_.decompress(dec, 0, 7);
                count_extreme(d);
            } else if (mi < kMulti) {
                d = ic_.decompress(dec, times(mi, last_diff), mi < 10 ? 2 : 3);
            } else if (mi == kMulti) {
                d = ic_.decompress(dec, times(kMulti, last_diff), 4);
                count_extreme(d);
            } else if (kMulti - mi > kMultiMinus) {
                d = ic_.decompress(dec, times(kMulti - mi, last_diff), 5);
            } else {
                d = ic_.decompress(dec, times(kMultiMinus, last_diff), 6);
                count_extreme(d);
            }
            add(d);
        } else if (multi == kCodeFull) {
            read_full(dec);
        } else if (multi > kCodeFull) {
            last_ = (last_ + multi - kCodeFull) & 3;
            return false;
        }
        return true;
    }

    SymbolModel multi_{kTotal}, zero_diff_{6};
    IntegerDecoder ic_{32, 9};
    std::uint32_t last_ = 0, next_ = 0;
    std::uint64_t time_[4] = {};
    std::int32_t diff_[4] = {};
    std::int32_t extreme_[4] = {};
};

// Extra bytes (BYTE version 2): each byte against the previous point's.
class Bytes {
public:
    explicit Bytes(std::uint32_t n) : models_(n, SymbolModel(256)), last_(n, 0) {}
    void init(const std::uint8_t* raw) {
        for (auto& m : models_) m.reset();
        for (std::size_t i = 0; i < last_.size(); ++i) last_[i] = raw[i];
    }
    void read(ArithmeticDecoder& dec) {
        for (std::size_t i = 0; i < last_.size(); ++i) {
            last_[i] = fold_u8(static_cast<std::int32_t>(last_[i] + dec.decode_symbol(models_[i])));
        }
    }

private:
    std::vector<SymbolModel> models_;
    std::vector<std::uint8_t> last_;
};

class PointwiseDecoder : public ChunkDecoder {
public:
    explicit PointwiseDecoder(const PointLayout& layout) : layout_(layout) {
        rgb_offset_ = 20 + (layout.gps_time ? 8 : 0);
        bytes_offset_ = rgb_offset_ + (layout.rgb ? 6 : 0);
        if (layout.extra_bytes) bytes_ = std::make_unique<Bytes>(layout.extra_bytes);
    }

    void decode(const std::uint8_t* begin, const std::uint8_t* end, std::uint64_t file_offset,
                std::uint32_t count, Record* out) override {
        if (count == 0) return;
        if (static_cast<std::size_t>(end - begin) < layout_.point_size) {
            throw DecodeError(file_offset, "the chunk is shorter than its first point");
        }
        point_.init(begin);
        if (layout_.gps_time) gps_.init(begin + 20);
        if (layout_.rgb) rgb_.init(begin + rgb_offset_);
        if (bytes_) bytes_->init(begin + bytes_offset_);
        raw_record(begin, out[0]);
        ArithmeticDecoder dec;
        dec.init(ByteInput(begin + layout_.point_size, end, file_offset + layout_.point_size));
        for (std::uint32_t i = 1; i < count; ++i) {
            Record& r = out[i];
            point_.read(dec, r);
            if (layout_.gps_time) gps_.read(dec);
            if (layout_.rgb) {
                rgb_.read(dec, r.rgb);
            } else {
                r.rgb[0] = r.rgb[1] = r.rgb[2] = 0;
            }
            if (bytes_) bytes_->read(dec);
        }
    }

private:
    void raw_record(const std::uint8_t* raw, Record& r) const {
        r.x = load_le<std::int32_t>(raw);
        r.y = load_le<std::int32_t>(raw + 4);
        r.z = load_le<std::int32_t>(raw + 8);
        r.intensity = load_le<std::uint16_t>(raw + 12);
        for (int c = 0; c < 3; ++c) {
            r.rgb[c] =
                layout_.rgb ? load_le<std::uint16_t>(raw + rgb_offset_ + std::size_t{2} * c) : 0;
        }
    }

    PointLayout layout_;
    std::size_t rgb_offset_ = 0, bytes_offset_ = 0;
    Point10 point_;
    GpsTime11 gps_;
    RgbDecoder rgb_;
    std::unique_ptr<Bytes> bytes_;
};

}  // namespace

std::unique_ptr<ChunkDecoder> make_pointwise_decoder(const PointLayout& layout, Wanted) {
    return std::make_unique<PointwiseDecoder>(layout);
}

}  // namespace floorscan::io::laz
