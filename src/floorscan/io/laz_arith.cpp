#include "floorscan/io/laz_arith.h"

namespace floorscan::io::laz {

namespace {
// LASzip's BM__LengthShift / BM__MaxCount and DM__LengthShift / DM__MaxCount.
constexpr std::uint32_t kBitLengthShift = 13;
constexpr std::uint32_t kBitMaxCount = 1u << kBitLengthShift;
constexpr std::uint32_t kSymbolLengthShift = 15;
constexpr std::uint32_t kSymbolMaxCount = 1u << kSymbolLengthShift;
// Zero bytes a decoder may read past its stream (its four-byte look-ahead) before the stream is
// taken to be cut short.
constexpr std::uint32_t kSlackBytes = 4;
}  // namespace

std::uint32_t ByteInput::past_end() {
    if (++overrun_ > kSlackBytes) {
        throw DecodeError(file_offset(), "the compressed stream ends before its points do");
    }
    return 0;
}

void BitModel::reset() {
    bit_0_count_ = 1;
    bit_count_ = 2;
    bit_0_prob_ = 1u << (kBitLengthShift - 1);
    update_cycle_ = bits_until_update_ = 4;
}

void BitModel::update() {
    if ((bit_count_ += update_cycle_) > kBitMaxCount) {
        bit_count_ = (bit_count_ + 1) >> 1;
        bit_0_count_ = (bit_0_count_ + 1) >> 1;
        if (bit_0_count_ == bit_count_) ++bit_count_;
    }
    const std::uint32_t scale = 0x80000000u / bit_count_;
    bit_0_prob_ = (bit_0_count_ * scale) >> (31 - kBitLengthShift);
    update_cycle_ = (5 * update_cycle_) >> 2;
    if (update_cycle_ > 64) update_cycle_ = 64;
    bits_until_update_ = update_cycle_;
}

void SymbolModel::init(std::uint32_t symbols) {
    if (symbols < 2 || symbols > 2048) throw std::logic_error("LAZ symbol model size out of range");
    symbols_ = symbols;
    last_symbol_ = symbols - 1;
    table_size_ = table_shift_ = 0;
    if (symbols > 16) {
        std::uint32_t table_bits = 3;
        while (symbols > (1u << (table_bits + 2))) ++table_bits;
        table_size_ = 1u << table_bits;
        table_shift_ = kSymbolLengthShift - table_bits;
    }
    data_.assign(2 * symbols + (table_size_ ? table_size_ + 2 : 0), 0);
    reset();
}

void SymbolModel::reset() {
    std::uint32_t* count = counts();
    for (std::uint32_t k = 0; k < symbols_; ++k) count[k] = 1;
    total_count_ = 0;
    update_cycle_ = symbols_;
    update();
    symbols_until_update_ = update_cycle_ = (symbols_ + 6) >> 1;
}

void SymbolModel::update() {
    std::uint32_t* count = counts();
    std::uint32_t* dist = distribution();
    if ((total_count_ += update_cycle_) > kSymbolMaxCount) {
        total_count_ = 0;
        for (std::uint32_t n = 0; n < symbols_; ++n) {
            total_count_ += (count[n] = (count[n] + 1) >> 1);
        }
    }
    const std::uint32_t scale = 0x80000000u / total_count_;
    std::uint32_t sum = 0;
    if (table_size_ == 0) {
        for (std::uint32_t k = 0; k < symbols_; ++k) {
            dist[k] = (scale * sum) >> (31 - kSymbolLengthShift);
            sum += count[k];
        }
    } else {
        std::uint32_t* tab = table();
        std::uint32_t s = 0;
        for (std::uint32_t k = 0; k < symbols_; ++k) {
            dist[k] = (scale * sum) >> (31 - kSymbolLengthShift);
            sum += count[k];
            const std::uint32_t w = dist[k] >> table_shift_;
            while (s < w) tab[++s] = k - 1;
        }
        tab[0] = 0;
        while (s <= table_size_) tab[++s] = symbols_ - 1;
    }
    update_cycle_ = (5 * update_cycle_) >> 2;
    const std::uint32_t max_cycle = (symbols_ + 6) << 3;
    if (update_cycle_ > max_cycle) update_cycle_ = max_cycle;
    symbols_until_update_ = update_cycle_;
}

void IntegerDecoder::configure(std::uint32_t bits, std::uint32_t contexts,
                               std::uint32_t bits_high) {
    if (bits > 0 && bits < 32) {
        corr_bits_ = bits;
        corr_range_ = 1u << bits;
        corr_min_ = -static_cast<std::int32_t>(corr_range_ / 2);
    } else {
        corr_bits_ = 32;
        corr_range_ = 0;
        corr_min_ = INT32_MIN;
    }
    bits_high_ = bits_high;
    k_models_.assign(contexts, SymbolModel(corr_bits_ + 1));
    corr_models_.resize(corr_bits_ + 1);
    for (std::uint32_t i = 1; i <= corr_bits_; ++i) {
        corr_models_[i].init(i <= bits_high_ ? 1u << i : 1u << bits_high_);
    }
    zero_model_.reset();
    k_ = 0;
}

void IntegerDecoder::reset() {
    for (auto& m : k_models_) m.reset();
    for (std::uint32_t i = 1; i <= corr_bits_; ++i) corr_models_[i].reset();
    zero_model_.reset();
    k_ = 0;
}

}  // namespace floorscan::io::laz
