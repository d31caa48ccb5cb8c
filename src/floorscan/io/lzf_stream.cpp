#include "floorscan/io/lzf_stream.h"

#include <algorithm>
#include <cstring>

namespace floorscan::io::detail {

namespace {

// The longest output of one instruction: a back reference of 7 + 255 + 2 bytes.
constexpr std::size_t kMaxInstruction = 264;
constexpr std::size_t kStep = std::size_t{64} << 10;

}  // namespace

LzfStream::LzfStream(const unsigned char* in, std::size_t in_size, std::uint64_t out_size)
    : in_(in),
      in_size_(in_size),
      out_size_(out_size),
      buf_(kMaxDistance + kStep + kMaxInstruction) {}

void LzfStream::read(char* dst, std::uint64_t n) {
    if (n > out_size_ - delivered_) {
        throw LzfCorrupt(
            ip_, "read past the declared " + std::to_string(out_size_) + " bytes of output");
    }
    while (n > 0) {
        if (delivered_ == produced_) decode_more();
        const std::uint64_t take = std::min<std::uint64_t>(n, produced_ - delivered_);
        if (dst) {
            std::memcpy(dst, buf_.data() + (delivered_ - buf_base_), take);
            dst += take;
        }
        delivered_ += take;
        n -= take;
    }
}

void LzfStream::decode_more() {
    // Keep the window a back reference may reach; everything older is delivered already.
    const std::uint64_t keep = produced_ - std::min<std::uint64_t>(produced_, kMaxDistance);
    if (keep > buf_base_) {
        const std::size_t drop = static_cast<std::size_t>(keep - buf_base_);
        const std::size_t live = static_cast<std::size_t>(produced_ - keep);
        std::memmove(buf_.data(), buf_.data() + drop, live);
        buf_base_ = keep;
    }
    char* const begin = buf_.data();
    char* out = begin + (produced_ - buf_base_);
    char* const stop = out + kStep;
    const unsigned char* ip = in_ + ip_;
    const unsigned char* const end = in_ + in_size_;
    const std::uint64_t room = out_size_ - produced_;
    char* const out_end = out + std::min<std::uint64_t>(room, kStep + kMaxInstruction);
    const unsigned char* instruction = ip;
    auto fail = [&](const char* what) {
        throw LzfCorrupt(static_cast<std::size_t>(instruction - in_), what);
    };
    if (ip == end) fail("the compressed data ends before the declared output size");
    while (out < stop && ip < end) {
        instruction = ip;
        const unsigned ctrl = *ip++;
        if (ctrl < 32) {
            const std::size_t len = ctrl + 1;
            if (static_cast<std::size_t>(end - ip) < len) fail("a literal run passes the end");
            if (static_cast<std::size_t>(out_end - out) < len) {
                fail("the data decodes to more than the declared size");
            }
            std::memcpy(out, ip, len);
            out += len;
            ip += len;
        } else {
            std::size_t len = ctrl >> 5;
            if (ip == end) fail("a back reference passes the end");
            if (len == 7) {
                len += *ip++;
                if (ip == end) fail("a back reference passes the end");
            }
            const std::size_t distance = ((ctrl & 31u) << 8) + *ip++ + 1;
            len += 2;
            const std::uint64_t at = buf_base_ + static_cast<std::uint64_t>(out - begin);
            if (distance > at) fail("a back reference points before the start of the data");
            if (static_cast<std::size_t>(out_end - out) < len) {
                fail("the data decodes to more than the declared size");
            }
            const char* ref = out - distance;
            if (distance >= len) {
                std::memcpy(out, ref, len);
                out += len;
            } else {
                // Overlapping: each byte may be one this reference just wrote (runs).
                for (std::size_t i = 0; i < len; ++i) *out++ = *ref++;
            }
        }
    }
    ip_ = static_cast<std::size_t>(ip - in_);
    produced_ = buf_base_ + static_cast<std::uint64_t>(out - begin);
}

}  // namespace floorscan::io::detail
