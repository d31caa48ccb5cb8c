#include "floorscan/io/lzf_stream.h"

#include <gtest/gtest.h>
#include <lzf.h>

#include <random>
#include <string>
#include <vector>

namespace floorscan::io::detail {
namespace {

// Text-like data with long repeats (back references at every distance up to the window) mixed
// with random bytes (literal runs).
std::vector<char> sample_data(std::size_t n, unsigned seed) {
    std::mt19937 rng(seed);
    std::vector<char> out;
    out.reserve(n);
    while (out.size() < n) {
        const unsigned kind = rng() % 3;
        if (kind == 0 || out.size() < 16) {
            for (unsigned i = 0, len = 1 + rng() % 40; i < len; ++i)
                out.push_back(static_cast<char>(rng()));
        } else if (kind == 1) {
            const std::size_t dist = 1 + rng() % std::min<std::size_t>(out.size(), 9000);
            for (unsigned i = 0, len = 3 + rng() % 300; i < len; ++i)
                out.push_back(out[out.size() - dist]);
        } else {
            out.insert(out.end(), 1 + rng() % 100, static_cast<char>(rng() % 4));
        }
    }
    out.resize(n);
    return out;
}

std::vector<unsigned char> compress(const std::vector<char>& raw) {
    std::vector<unsigned char> packed(raw.size() + raw.size() / 16 + 64);
    const unsigned size = lzf_compress(raw.data(), static_cast<unsigned>(raw.size()), packed.data(),
                                       static_cast<unsigned>(packed.size()));
    packed.resize(size);
    return packed;
}

TEST(LzfStream, MatchesLiblzfInPiecesOfAnySize) {
    for (unsigned seed : {1u, 2u, 3u}) {
        const auto raw = sample_data(700000, seed);
        const auto packed = compress(raw);
        ASSERT_GT(packed.size(), 0u);
        ASSERT_LT(packed.size(), raw.size());
        LzfStream stream(packed.data(), packed.size(), raw.size());
        std::vector<char> got(raw.size());
        std::mt19937 rng(seed);
        std::size_t at = 0;
        while (at < raw.size()) {
            const std::size_t n = std::min<std::size_t>(raw.size() - at, 1 + rng() % 200000);
            stream.read(got.data() + at, n);
            at += n;
        }
        EXPECT_TRUE(stream.finished());
        EXPECT_EQ(got, raw) << "seed " << seed;
    }
}

TEST(LzfStream, CopiesResumeIndependently) {
    const auto raw = sample_data(300000, 9);
    const auto packed = compress(raw);
    LzfStream a(packed.data(), packed.size(), raw.size());
    a.skip(123457);
    LzfStream b = a;
    std::vector<char> from_a(50000), from_b(50000);
    a.read(from_a.data(), from_a.size());
    b.skip(10000);
    b.read(from_b.data(), from_b.size());
    EXPECT_TRUE(std::equal(from_a.begin(), from_a.end(), raw.begin() + 123457));
    EXPECT_TRUE(std::equal(from_b.begin(), from_b.end(), raw.begin() + 133457));
}

TEST(LzfStream, RejectsCorruptData) {
    const auto raw = sample_data(100000, 4);
    const auto packed = compress(raw);

    auto decode_all = [&](const std::vector<unsigned char>& data, std::uint64_t size) {
        LzfStream s(data.data(), data.size(), size);
        s.skip(size);
        return s.finished();
    };
    // Truncated input: the output runs out before the declared size.
    std::vector<unsigned char> cut(packed.begin(), packed.begin() + packed.size() / 2);
    EXPECT_THROW(decode_all(cut, raw.size()), LzfCorrupt);
    // A back reference as the first instruction reaches before the data.
    std::vector<unsigned char> early = {0xE0, 0x05, 0x00};
    try {
        decode_all(early, 100);
        ADD_FAILURE() << "no error";
    } catch (const LzfCorrupt& e) {
        EXPECT_EQ(e.input_offset, 0u);
        EXPECT_NE(std::string(e.what()).find("before the start"), std::string::npos);
    }
    // More output than declared.
    EXPECT_THROW(decode_all(packed, raw.size() - 1000), LzfCorrupt);
    // The last instruction crosses the declared size.
    EXPECT_THROW(decode_all(packed, raw.size() - 1), LzfCorrupt);
    // Compressed bytes left over after the declared size (one more literal byte): either an
    // error or an unfinished stream, never a clean end.
    auto longer = packed;
    longer.push_back(0x00);
    longer.push_back('x');
    bool clean = false;
    try {
        clean = decode_all(longer, raw.size());
    } catch (const LzfCorrupt&) {
    }
    EXPECT_FALSE(clean);
    EXPECT_TRUE(decode_all(packed, raw.size()));
    // Reading past the declared size is an error, not a silent short read.
    LzfStream s(packed.data(), packed.size(), raw.size());
    s.skip(raw.size());
    EXPECT_THROW(s.skip(1), LzfCorrupt);
}

}  // namespace
}  // namespace floorscan::io::detail
