#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

// The entropy coder of LASzip: an adaptive arithmetic decoder with 32-bit state (A. Said's
// FastAC as adapted by LASzip), its bit and symbol models, and the integer decompressor that
// codes a value as a corrector against a prediction. The constants and update rules are those of
// LASzip's arithmeticdecoder.cpp, arithmeticmodel.cpp and integercompressor.cpp; a decoder must
// follow them bit for bit to stay in step with the encoder.
namespace floorscan::io::laz {

// A stream that cannot be decoded. `offset` is the file offset where it went wrong; the LAZ
// reader turns it into a FormatError naming the file.
class DecodeError : public std::runtime_error {
public:
    DecodeError(std::uint64_t offset, const std::string& what)
        : std::runtime_error(what), offset_(offset) {}
    std::uint64_t offset() const { return offset_; }

private:
    std::uint64_t offset_;
};

// The bytes of one coded stream, with their file offset for error messages. The decoder reads up
// to four bytes ahead of the data it decodes, so a few zero bytes past the end are normal at the
// end of a stream; more than that means the stream ended before its points did.
class ByteInput {
public:
    ByteInput() = default;
    ByteInput(const std::uint8_t* begin, const std::uint8_t* end, std::uint64_t file_offset)
        : begin_(begin), p_(begin), end_(end), file_offset_(file_offset) {}
    std::uint32_t byte() {
        if (p_ < end_) return *p_++;
        return past_end();
    }
    std::uint64_t file_offset() const {
        return file_offset_ + static_cast<std::uint64_t>(p_ - begin_);
    }

private:
    std::uint32_t past_end();
    const std::uint8_t* begin_ = nullptr;
    const std::uint8_t* p_ = nullptr;
    const std::uint8_t* end_ = nullptr;
    std::uint64_t file_offset_ = 0;
    std::uint32_t overrun_ = 0;
};

class BitModel {
public:
    BitModel() { reset(); }
    void reset();

private:
    friend class ArithmeticDecoder;
    void update();
    std::uint32_t bit_0_count_, bit_count_, bit_0_prob_, bits_until_update_, update_cycle_;
};

// An adaptive model of `symbols` symbols (2 to 2048). Models of more than 16 symbols keep a
// look-up table that narrows the decoder's search.
class SymbolModel {
public:
    SymbolModel() = default;
    explicit SymbolModel(std::uint32_t symbols) { init(symbols); }
    // Sets the alphabet size and resets the statistics to uniform.
    void init(std::uint32_t symbols);
    // Back to uniform statistics (the start of a chunk).
    void reset();
    std::uint32_t symbols() const { return symbols_; }

private:
    friend class ArithmeticDecoder;
    void update();
    std::uint32_t* distribution() { return data_.data(); }
    std::uint32_t* counts() { return data_.data() + symbols_; }
    std::uint32_t* table() { return data_.data() + std::size_t{2} * symbols_; }
    std::vector<std::uint32_t> data_;  // distribution, counts, decoder table
    std::uint32_t symbols_ = 0, last_symbol_ = 0, table_size_ = 0, table_shift_ = 0;
    std::uint32_t total_count_ = 0, update_cycle_ = 0, symbols_until_update_ = 0;
};

class ArithmeticDecoder {
public:
    static constexpr std::uint32_t kMinLength = 0x01000000u;
    static constexpr std::uint32_t kMaxLength = 0xFFFFFFFFu;

    // Starts decoding `in`: the first four bytes are the initial code value.
    void init(const ByteInput& in) {
        in_ = in;
        length_ = kMaxLength;
        value_ = in_.byte() << 24;
        value_ |= in_.byte() << 16;
        value_ |= in_.byte() << 8;
        value_ |= in_.byte();
    }

    std::uint32_t decode_bit(BitModel& m) {
        const std::uint32_t x = m.bit_0_prob_ * (length_ >> 13);
        const std::uint32_t bit = value_ >= x;
        if (bit == 0) {
            length_ = x;
            ++m.bit_0_count_;
        } else {
            value_ -= x;
            length_ -= x;
        }
        if (length_ < kMinLength) renormalize();
        if (--m.bits_until_update_ == 0) m.update();
        return bit;
    }

    std::uint32_t decode_symbol(SymbolModel& m) {
        std::uint32_t sym, x, y = length_;
        const std::uint32_t* dist = m.distribution();
        if (m.table_size_ != 0) {
            length_ >>= 15;
            const std::uint32_t dv = value_ / length_;
            std::uint32_t t = dv >> m.table_shift_;
            // A consistent stream keeps t <= table_size; a corrupt one must not index past it.
            if (t > m.table_size_) t = m.table_size_;
            const std::uint32_t* table = m.table();
            sym = table[t];
            std::uint32_t n = table[t + 1] + 1;
            while (n > sym + 1) {
                const std::uint32_t k = (sym + n) >> 1;
                if (dist[k] > dv) {
                    n = k;
                } else {
                    sym = k;
                }
            }
            x = dist[sym] * length_;
            if (sym != m.last_symbol_) y = dist[sym + 1] * length_;
        } else {
            x = sym = 0;
            length_ >>= 15;
            std::uint32_t n = m.symbols_;
            std::uint32_t k = n >> 1;
            do {
                const std::uint32_t z = length_ * dist[k];
                if (z > value_) {
                    n = k;
                    y = z;
                } else {
                    sym = k;
                    x = z;
                }
            } while ((k = (sym + n) >> 1) != sym);
        }
        value_ -= x;
        length_ = y - x;
        if (length_ < kMinLength) renormalize();
        ++m.counts()[sym];
        if (--m.symbols_until_update_ == 0) m.update();
        return sym;
    }

    // `bits` raw bits (1 to 32), coded with equal probabilities.
    std::uint32_t read_bits(std::uint32_t bits) {
        if (bits > 19) {
            const std::uint32_t low = read_short();
            return (read_bits(bits - 16) << 16) | low;
        }
        const std::uint32_t sym = value_ / (length_ >>= bits);
        value_ -= length_ * sym;
        if (length_ < kMinLength) renormalize();
        return sym;
    }
    std::uint32_t read_short() {
        const std::uint32_t sym = value_ / (length_ >>= 16);
        value_ -= length_ * sym;
        if (length_ < kMinLength) renormalize();
        return sym & 0xFFFFu;
    }
    std::uint32_t read_int() {
        const std::uint32_t low = read_short();
        return (read_short() << 16) | low;
    }

    std::uint64_t file_offset() const { return in_.file_offset(); }

private:
    void renormalize() {
        do {
            value_ = (value_ << 8) | in_.byte();
        } while ((length_ <<= 8) < kMinLength);
    }
    ByteInput in_;
    std::uint32_t value_ = 0, length_ = kMaxLength;
};

// LASzip's IntegerCompressor, decoding side: a value is its prediction plus a corrector whose
// bit length k is coded with a per-context model, and whose bits are coded with a model per k
// (the high `bits_high` bits) plus raw low bits.
class IntegerDecoder {
public:
    IntegerDecoder() = default;
    IntegerDecoder(std::uint32_t bits, std::uint32_t contexts, std::uint32_t bits_high = 8) {
        configure(bits, contexts, bits_high);
    }
    void configure(std::uint32_t bits, std::uint32_t contexts, std::uint32_t bits_high = 8);
    // Back to uniform statistics (the start of a chunk).
    void reset();

    std::int32_t decompress(ArithmeticDecoder& dec, std::int32_t pred, std::uint32_t context) {
        const std::int64_t corr = read_corrector(dec, k_models_[context]);
        if (corr_range_ == 0) {
            return static_cast<std::int32_t>(static_cast<std::uint32_t>(pred) +
                                             static_cast<std::uint32_t>(corr));
        }
        std::int64_t real = static_cast<std::int64_t>(pred) + corr;
        if (real < 0) {
            real += corr_range_;
        } else if (real >= static_cast<std::int64_t>(corr_range_)) {
            real -= corr_range_;
        }
        return static_cast<std::int32_t>(real);
    }
    // The bit length of the last corrector: a context for the next value.
    std::uint32_t k() const { return k_; }

private:
    std::int64_t read_corrector(ArithmeticDecoder& dec, SymbolModel& k_model) {
        k_ = dec.decode_symbol(k_model);
        if (k_ == 0) return dec.decode_bit(zero_model_);
        if (k_ >= 32) return corr_min_;
        std::int64_t c;
        if (k_ <= bits_high_) {
            c = dec.decode_symbol(corr_models_[k_]);
        } else {
            const std::uint32_t low_bits = k_ - bits_high_;
            const std::uint32_t high = dec.decode_symbol(corr_models_[k_]);
            c = (static_cast<std::int64_t>(high) << low_bits) | dec.read_bits(low_bits);
        }
        // c lies in [0, 2^k): the upper half maps to [2^(k-1) + 1, 2^k], the lower half to
        // [-(2^k - 1), -2^(k-1)].
        if (c >= (std::int64_t{1} << (k_ - 1))) return c + 1;
        return c - ((std::int64_t{1} << k_) - 1);
    }

    std::vector<SymbolModel> k_models_;     // one per context
    std::vector<SymbolModel> corr_models_;  // index k = 1 .. corr_bits (0 unused)
    BitModel zero_model_;
    std::uint32_t corr_bits_ = 0, bits_high_ = 8, corr_range_ = 0, k_ = 0;
    std::int32_t corr_min_ = 0;
};

// The running median of the last five values (LASzip's StreamingMedian5): the prediction of a
// coordinate difference.
class Median5 {
public:
    void reset() {
        for (auto& v : v_) v = 0;
        high_ = true;
    }
    std::int32_t get() const { return v_[2]; }
    void add(std::int32_t v);

private:
    std::int32_t v_[5] = {0, 0, 0, 0, 0};
    bool high_ = true;
};

inline void Median5::add(std::int32_t v) {
    if (high_) {
        if (v < v_[2]) {
            v_[4] = v_[3];
            v_[3] = v_[2];
            if (v < v_[0]) {
                v_[2] = v_[1];
                v_[1] = v_[0];
                v_[0] = v;
            } else if (v < v_[1]) {
                v_[2] = v_[1];
                v_[1] = v;
            } else {
                v_[2] = v;
            }
        } else {
            if (v < v_[3]) {
                v_[4] = v_[3];
                v_[3] = v;
            } else {
                v_[4] = v;
            }
            high_ = false;
        }
    } else {
        if (v_[2] < v) {
            v_[0] = v_[1];
            v_[1] = v_[2];
            if (v_[4] < v) {
                v_[2] = v_[3];
                v_[3] = v_[4];
                v_[4] = v;
            } else if (v_[3] < v) {
                v_[2] = v_[3];
                v_[3] = v;
            } else {
                v_[2] = v;
            }
        } else {
            if (v_[1] < v) {
                v_[0] = v_[1];
                v_[1] = v;
            } else {
                v_[0] = v;
            }
            high_ = true;
        }
    }
}

// LASzip's U8_FOLD and U8_CLAMP.
inline std::uint8_t fold_u8(std::int32_t n) { return static_cast<std::uint8_t>(n & 0xFF); }
inline std::int32_t clamp_u8(std::int32_t n) { return n <= 0 ? 0 : n >= 255 ? 255 : n; }

}  // namespace floorscan::io::laz
