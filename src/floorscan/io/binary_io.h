#pragma once

#include <cstdint>
#include <cstring>
#include <ostream>
#include <string>
#include <type_traits>

// Little helpers shared by the binary readers and writers: unaligned loads with an optional byte
// swap, and a buffered appender that writes large blocks to an output stream.
namespace floorscan::io::binary {

// The host is little-endian (x86-64, arm64); the PLY big-endian encoding swaps.
static_assert(sizeof(float) == 4 && sizeof(double) == 8, "IEEE 754 float and double expected");

inline std::uint16_t byteswap(std::uint16_t v) { return __builtin_bswap16(v); }
inline std::uint32_t byteswap(std::uint32_t v) { return __builtin_bswap32(v); }
inline std::uint64_t byteswap(std::uint64_t v) { return __builtin_bswap64(v); }

// The unsigned integer of N bytes (1, 2, 4 or 8).
template <std::size_t N>
using UintOfSize = std::conditional_t<
    N == 1, std::uint8_t,
    std::conditional_t<N == 2, std::uint16_t,
                       std::conditional_t<N == 4, std::uint32_t, std::uint64_t>>>;

// Reads a T from possibly unaligned memory; `swap` reverses its bytes (big-endian data).
template <typename T>
inline T load(const char* p, bool swap) {
    static_assert(std::is_trivially_copyable_v<T>);
    using U = UintOfSize<sizeof(T)>;
    U u;
    std::memcpy(&u, p, sizeof u);
    if constexpr (sizeof(T) > 1) {
        if (swap) u = byteswap(u);
    }
    T v;
    std::memcpy(&v, &u, sizeof v);
    return v;
}

// Appends values to a buffer and hands it to the stream in blocks of about 1 MiB.
class BlockWriter {
public:
    BlockWriter(std::ostream& out, bool swap) : out_(out), swap_(swap) {
        buf_.reserve(kBlock + 64);
    }
    ~BlockWriter() = default;
    BlockWriter(const BlockWriter&) = delete;
    BlockWriter& operator=(const BlockWriter&) = delete;

    template <typename T>
    void put(T value) {
        static_assert(std::is_trivially_copyable_v<T>);
        using U = UintOfSize<sizeof(T)>;
        U u;
        std::memcpy(&u, &value, sizeof u);
        if constexpr (sizeof(T) > 1) {
            if (swap_) u = byteswap(u);
        }
        char bytes[sizeof u];
        std::memcpy(bytes, &u, sizeof u);
        buf_.append(bytes, sizeof u);
        maybe_flush();
    }
    void append(const char* data, std::size_t n) {
        buf_.append(data, n);
        maybe_flush();
    }
    void append(const std::string& s) { append(s.data(), s.size()); }
    void flush() {
        out_.write(buf_.data(), static_cast<std::streamsize>(buf_.size()));
        buf_.clear();
    }

private:
    static constexpr std::size_t kBlock = 1u << 20;
    void maybe_flush() {
        if (buf_.size() >= kBlock) flush();
    }
    std::ostream& out_;
    bool swap_;
    std::string buf_;
};

}  // namespace floorscan::io::binary
