#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace floorscan::io::detail {

// Thrown for data that is not a valid LZF stream; `input_offset` is the byte within the
// compressed block where decoding failed.
struct LzfCorrupt : std::runtime_error {
    LzfCorrupt(std::size_t offset, const std::string& what)
        : std::runtime_error(what), input_offset(offset) {}
    std::size_t input_offset;
};

// Incremental decoder for liblzf's format (lzf_d.c): a control byte below 32 starts a literal
// run of ctrl + 1 bytes; any other is a back reference of length (ctrl >> 5) + 2 (a length
// field of 7 adds the next byte) at a distance of ((ctrl & 31) << 8) + next byte + 1, at most
// 8 KiB. It keeps only that window of output, so a block larger than memory allows decodes in
// bounded memory; liblzf's lzf_decompress needs the whole output at once. Copies are cheap
// (about 80 KB), which is how a caller reads one stream at several places.
class LzfStream {
public:
    static constexpr std::size_t kMaxDistance = 8192;

    LzfStream(const unsigned char* in, std::size_t in_size, std::uint64_t out_size);

    // Copies the next `n` bytes of output to `dst`, or skips them when `dst` is null. Throws
    // LzfCorrupt when the data ends early, refers before its start or exceeds `out_size`.
    void read(char* dst, std::uint64_t n);
    void skip(std::uint64_t n) { read(nullptr, n); }

    std::uint64_t position() const { return delivered_; }
    std::size_t input_position() const { return ip_; }
    // True when exactly `out_size` bytes came from exactly the whole input.
    bool finished() const { return delivered_ == out_size_ && ip_ == in_size_; }

private:
    void decode_more();

    const unsigned char* in_;
    std::size_t in_size_;
    std::uint64_t out_size_;
    std::size_t ip_ = 0;
    std::uint64_t produced_ = 0;   // output bytes decoded so far
    std::uint64_t delivered_ = 0;  // output bytes handed to the caller
    std::uint64_t buf_base_ = 0;   // output offset of buf_[0]
    std::vector<char> buf_;
};

}  // namespace floorscan::io::detail
