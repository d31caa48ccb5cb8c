#include "floorscan/io/laz_arith.h"

#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "floorscan/io/laz.h"
#include "floorscan/io/mapped_file.h"
#include "floorscan/io/reader.h"
#include "support/test_support.h"

namespace floorscan::io::laz {
namespace {

using floorscan::testing::read_text;
using floorscan::testing::shared_data;
using floorscan::testing::temp_dir;
using floorscan::testing::write_text;

// A test-only encoder after LASzip's arithmeticencoder.cpp and IntegerCompressor::compress:
// streams it writes must decode to the same values.
class Encoder {
public:
    struct Model {
        explicit Model(std::uint32_t n) : dist(n), count(n, 1), symbols(n) {
            cycle = n;
            update();
            until = cycle = (n + 6) >> 1;
        }
        void update() {
            if ((total += cycle) > (1u << 15)) {
                total = 0;
                for (auto& c : count) total += (c = (c + 1) >> 1);
            }
            const std::uint32_t scale = 0x80000000u / total;
            std::uint32_t sum = 0;
            for (std::uint32_t k = 0; k < symbols; ++k) {
                dist[k] = (scale * sum) >> 16;
                sum += count[k];
            }
            cycle = (5 * cycle) >> 2;
            if (cycle > (symbols + 6) << 3) cycle = (symbols + 6) << 3;
            until = cycle;
        }
        std::vector<std::uint32_t> dist, count;
        std::uint32_t symbols, total = 0, cycle = 0, until = 0;
    };
    struct Bit {
        std::uint32_t zeros = 1, all = 2, p0 = 1u << 12, until = 4, cycle = 4;
    };

    void symbol(Model& m, std::uint32_t s) {
        const std::uint32_t before = base_;
        std::uint32_t x;
        if (s == m.symbols - 1) {
            x = m.dist[s] * (length_ >> 15);
            base_ += x;
            length_ -= x;
        } else {
            x = m.dist[s] * (length_ >>= 15);
            base_ += x;
            length_ = m.dist[s + 1] * length_ - x;
        }
        if (before > base_) carry();
        if (length_ < (1u << 24)) renormalize();
        ++m.count[s];
        if (--m.until == 0) m.update();
    }
    void bit(Bit& m, std::uint32_t b) {
        const std::uint32_t x = m.p0 * (length_ >> 13);
        if (b == 0) {
            length_ = x;
            ++m.zeros;
        } else {
            const std::uint32_t before = base_;
            base_ += x;
            length_ -= x;
            if (before > base_) carry();
        }
        if (length_ < (1u << 24)) renormalize();
        if (--m.until == 0) {
            if ((m.all += m.cycle) > (1u << 13)) {
                m.all = (m.all + 1) >> 1;
                m.zeros = (m.zeros + 1) >> 1;
                if (m.zeros == m.all) ++m.all;
            }
            m.p0 = (m.zeros * (0x80000000u / m.all)) >> 18;
            m.cycle = (5 * m.cycle) >> 2;
            if (m.cycle > 64) m.cycle = 64;
            m.until = m.cycle;
        }
    }
    void bits(std::uint32_t n, std::uint32_t v) {
        if (n > 19) {
            bits(16, v & 0xFFFF);
            v >>= 16;
            n -= 16;
        }
        const std::uint32_t before = base_;
        base_ += v * (length_ >>= n);
        if (before > base_) carry();
        if (length_ < (1u << 24)) renormalize();
    }
    std::vector<std::uint8_t> done() {
        const std::uint32_t before = base_;
        if (length_ > 2 * (1u << 24)) {
            base_ += 1u << 24;
            length_ = 1u << 23;
        } else {
            base_ += 1u << 23;
            length_ = 1u << 15;
        }
        if (before > base_) carry();
        renormalize();
        out_.insert(out_.end(), 3, 0);
        return out_;
    }

private:
    void carry() {
        std::size_t i = out_.size();
        while (out_[--i] == 0xFF) out_[i] = 0;
        ++out_[i];
    }
    void renormalize() {
        do {
            out_.push_back(static_cast<std::uint8_t>(base_ >> 24));
            base_ <<= 8;
        } while ((length_ <<= 8) < (1u << 24));
    }
    std::vector<std::uint8_t> out_;
    std::uint32_t base_ = 0, length_ = 0xFFFFFFFFu;
};

// IntegerCompressor::compress with bits_high 8.
class IntegerEncoder {
public:
    IntegerEncoder(std::uint32_t bits, std::uint32_t contexts) {
        corr_bits_ = bits > 0 && bits < 32 ? bits : 32;
        range_ = corr_bits_ < 32 ? 1u << corr_bits_ : 0;
        for (std::uint32_t i = 0; i < contexts; ++i) k_.emplace_back(corr_bits_ + 1);
        corr_.emplace_back(2);
        for (std::uint32_t i = 1; i <= corr_bits_; ++i) corr_.emplace_back(1u << (i < 8 ? i : 8));
    }
    void compress(Encoder& enc, std::int32_t pred, std::int32_t real, std::uint32_t context) {
        std::int64_t c = static_cast<std::int64_t>(real) - pred;
        if (range_) {
            const std::int64_t lo = -static_cast<std::int64_t>(range_ / 2), hi = lo + range_ - 1;
            if (c < lo) c += range_;
            if (c > hi) c -= range_;
        } else {
            c = static_cast<std::int32_t>(static_cast<std::uint32_t>(real) -
                                          static_cast<std::uint32_t>(pred));
        }
        std::uint32_t k = 0;
        for (std::int64_t a = c <= 0 ? -c : c - 1; a; a >>= 1) ++k;
        enc.symbol(k_[context], k);
        if (k == 0) {
            enc.bit(zero_, static_cast<std::uint32_t>(c));
            return;
        }
        c += c < 0 ? (std::int64_t{1} << k) - 1 : -1;
        if (k <= 8) {
            enc.symbol(corr_[k], static_cast<std::uint32_t>(c));
        } else {
            const std::uint32_t low = k - 8;
            enc.symbol(corr_[k], static_cast<std::uint32_t>(c >> low));
            enc.bits(low, static_cast<std::uint32_t>(c & ((std::int64_t{1} << low) - 1)));
        }
    }

private:
    std::vector<Encoder::Model> k_, corr_;
    Encoder::Bit zero_;
    std::uint32_t corr_bits_, range_;
};

TEST(LazArith, RandomStreamsDecodeToWhatWasEncoded) {
    std::mt19937 rng(7);
    for (int trial = 0; trial < 20; ++trial) {
        SCOPED_TRACE(trial);
        const std::uint32_t sizes[] = {2, 3, 13, 16, 17, 64, 128, 256, 516, 2048};
        std::vector<Encoder::Model> models;
        for (auto n : sizes) models.emplace_back(n);
        Encoder::Bit bit_model;
        IntegerEncoder ic16(16, 4), ic32(32, 3);
        struct Op {
            int kind;
            std::uint32_t a, b;
            std::int32_t pred, real;
        };
        std::vector<Op> ops;
        Encoder enc;
        for (int i = 0; i < 3000; ++i) {
            Op op{static_cast<int>(rng() % 5), 0, 0, 0, 0};
            // Skewed values, so that the models adapt and halve their counts.
            const std::uint32_t skew = rng() % 8 == 0 ? rng() : rng() % 4;
            if (op.kind == 0) {
                op.a = rng() % 10;
                op.b = skew % sizes[op.a];
                enc.symbol(models[op.a], op.b);
            } else if (op.kind == 1) {
                op.b = skew % 2;
                enc.bit(bit_model, op.b);
            } else if (op.kind == 2) {
                op.a = 1 + rng() % 32;
                op.b = op.a == 32 ? rng() : rng() & ((1u << op.a) - 1);
                enc.bits(op.a, op.b);
            } else {
                op.a = rng() % 3;
                op.pred = static_cast<std::int32_t>(rng());
                op.real = static_cast<std::int32_t>(op.pred + (skew % 2 ? rng() % 3000 : skew));
                if (op.kind == 3) {
                    op.pred &= 0xFFFF;
                    op.real &= 0xFFFF;
                    ic16.compress(enc, op.pred, op.real, op.a);
                } else {
                    ic32.compress(enc, op.pred, op.real, op.a);
                }
            }
            ops.push_back(op);
        }
        const std::vector<std::uint8_t> bytes = enc.done();
        ArithmeticDecoder dec;
        dec.init(ByteInput(bytes.data(), bytes.data() + bytes.size(), 0));
        std::vector<SymbolModel> dmodels;
        for (auto n : sizes) dmodels.emplace_back(n);
        BitModel dbit;
        IntegerDecoder d16(16, 4), d32(32, 3);
        for (std::size_t i = 0; i < ops.size(); ++i) {
            const Op& op = ops[i];
            if (op.kind == 0) {
                ASSERT_EQ(dec.decode_symbol(dmodels[op.a]), op.b) << "op " << i;
            } else if (op.kind == 1) {
                ASSERT_EQ(dec.decode_bit(dbit), op.b) << "op " << i;
            } else if (op.kind == 2) {
                ASSERT_EQ(dec.read_bits(op.a), op.b) << "op " << i;
            } else {
                IntegerDecoder& d = op.kind == 3 ? d16 : d32;
                ASSERT_EQ(d.decompress(dec, op.pred, op.a), op.real) << "op " << i;
            }
        }
    }
}

TEST(LazArith, ReadingFarPastTheEndIsAnError) {
    const std::uint8_t bytes[6] = {1, 2, 3, 4, 5, 6};
    ArithmeticDecoder dec;
    dec.init(ByteInput(bytes, bytes + 6, 1000));
    EXPECT_THROW(
        {
            for (int i = 0; i < 100; ++i) dec.read_bits(16);
        },
        DecodeError);
}

// autzen_trim.laz rewritten with a variable-chunk table (counts coded beside the sizes, chunk
// size 0xFFFFFFFF) and, in a second copy, with the table offset -1 and the real one in the file's
// last 8 bytes: both give the original points.
TEST(LazArith, VariableChunksAndATableOffsetAtTheEnd) {
    const std::string rel = "laz-las-test-files/autzen_trim.laz";
    FLOORSCAN_REQUIRE_SHARED(rel);
    const std::string path = shared_data(rel);
    std::string bytes = read_text(path);
    std::vector<detail::LazChunk> chunks;
    std::size_t data_offset, table;
    {
        MappedFile file(path);
        const auto header = detail::parse_las_header(path, file.data(), file.size());
        const auto vlr = detail::parse_laszip_vlr(path, file.data(), file.size(), header);
        chunks = detail::read_chunk_table(path, file.data(), file.size(), header, vlr);
        data_offset = header.data_offset;
        std::memcpy(&table, file.data() + data_offset, 8);
    }
    ASSERT_GT(chunks.size(), 1u);
    Encoder enc;
    IntegerEncoder ic(32, 2);
    std::int32_t prev_points = 0, prev_bytes = 0;
    for (const auto& c : chunks) {
        ic.compress(enc, prev_points, static_cast<std::int32_t>(c.points), 0);
        ic.compress(enc, prev_bytes, static_cast<std::int32_t>(c.bytes), 1);
        prev_points = static_cast<std::int32_t>(c.points);
        prev_bytes = static_cast<std::int32_t>(c.bytes);
    }
    const auto stream = enc.done();
    std::string variable = bytes.substr(0, table);
    const std::uint32_t head[2] = {0, static_cast<std::uint32_t>(chunks.size())};
    variable.append(reinterpret_cast<const char*>(head), 8);
    variable.append(stream.begin(), stream.end());
    const std::size_t vlr = variable.find("laszip encoded") - 2 + 54;
    const std::uint32_t all = 0xFFFFFFFFu;
    std::memcpy(&variable[vlr + 12], &all, 4);
    const auto dir = temp_dir("variable");
    write_text(dir + "/variable.laz", variable);
    const Scan original = read_scan(path);
    const Scan rewritten = read_scan(dir + "/variable.laz");
    EXPECT_NE(rewritten.info.compression.find("variable chunks"), std::string::npos);
    EXPECT_TRUE(rewritten.cloud.positions == original.cloud.positions);

    std::string at_end = bytes;
    const std::int64_t minus_one = -1;
    std::memcpy(&at_end[data_offset], &minus_one, 8);
    at_end.append(reinterpret_cast<const char*>(&table), 8);
    write_text(dir + "/at_end.laz", at_end);
    EXPECT_TRUE(read_scan(dir + "/at_end.laz").cloud.positions == original.cloud.positions);
}

}  // namespace
}  // namespace floorscan::io::laz
