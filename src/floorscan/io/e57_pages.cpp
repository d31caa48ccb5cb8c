#include "floorscan/io/e57_pages.h"

#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstdio>
#include <cstring>

#include "floorscan/core/error.h"
#include "floorscan/io/mapped_file.h"

namespace floorscan::io::e57 {

namespace {

// Slicing-by-8 tables of the reflected Castagnoli polynomial 0x82F63B78.
struct CrcTables {
    std::array<std::array<std::uint32_t, 256>, 8> t{};
    CrcTables() {
        for (std::uint32_t i = 0; i < 256; ++i) {
            std::uint32_t c = i;
            for (int k = 0; k < 8; ++k) c = (c & 1) ? (c >> 1) ^ 0x82F63B78u : c >> 1;
            t[0][i] = c;
        }
        for (std::uint32_t i = 0; i < 256; ++i) {
            for (int s = 1; s < 8; ++s) t[s][i] = (t[s - 1][i] >> 8) ^ t[0][t[s - 1][i] & 0xFF];
        }
    }
};

std::uint32_t crc32c_table(const unsigned char* p, std::size_t n) {
    static const CrcTables tables;
    const auto& t = tables.t;
    std::uint32_t c = 0xFFFFFFFFu;
    for (; n >= 8; n -= 8, p += 8) {
        std::uint64_t w;
        std::memcpy(&w, p, 8);
        w ^= c;
        c = t[7][w & 0xFF] ^ t[6][(w >> 8) & 0xFF] ^ t[5][(w >> 16) & 0xFF] ^
            t[4][(w >> 24) & 0xFF] ^ t[3][(w >> 32) & 0xFF] ^ t[2][(w >> 40) & 0xFF] ^
            t[1][(w >> 48) & 0xFF] ^ t[0][w >> 56];
    }
    for (; n > 0; --n, ++p) c = t[0][(c ^ *p) & 0xFF] ^ (c >> 8);
    return c ^ 0xFFFFFFFFu;
}

#if defined(__x86_64__)
__attribute__((target("sse4.2"))) std::uint32_t crc32c_sse42(const unsigned char* p,
                                                             std::size_t n) {
    std::uint64_t c = 0xFFFFFFFFu;
    for (; n >= 8; n -= 8, p += 8) {
        std::uint64_t w;
        std::memcpy(&w, p, 8);
        c = __builtin_ia32_crc32di(c, w);
    }
    auto c32 = static_cast<std::uint32_t>(c);
    for (; n > 0; --n, ++p) c32 = __builtin_ia32_crc32qi(c32, *p);
    return c32 ^ 0xFFFFFFFFu;
}
#endif

std::uint32_t load_be32(const char* p) {
    std::uint32_t v;
    std::memcpy(&v, p, 4);
    return __builtin_bswap32(v);
}

}  // namespace

std::uint32_t crc32c(const void* data, std::size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
#if defined(__x86_64__)
    static const bool hardware = __builtin_cpu_supports("sse4.2");
    if (hardware) return crc32c_sse42(p, n);
#endif
    return crc32c_table(p, n);
}

PagedFile::PagedFile(const std::string& path) : path_(path) {
    fd_ = open_regular_file(path, size_);
}

PagedFile::~PagedFile() {
    if (fd_ >= 0) ::close(fd_);
}

void PagedFile::fail(std::uint64_t physical, const std::string& detail) const {
    throw FormatError("io", path_, at_byte(physical), detail);
}

void PagedFile::read(std::uint64_t logical, void* dst, std::size_t n, const char* what) const {
    if (n == 0) return;
    const std::uint64_t first = logical / kPagePayload;
    const std::uint64_t last = (logical + n - 1) / kPagePayload;
    if ((last + 1) * kPageSize > size_) {
        std::uint64_t end = logical_to_physical(logical + n - 1) + 1;
        fail(std::min(end, size_),
             std::string("E57 ") + what + ": truncated file: bytes up to " + std::to_string(end) +
                 " needed, the file has " + std::to_string(size_) +
                 (size_ % kPageSize ? " (not a whole number of 1024-byte pages)" : ""));
    }
    // Bounded reads: a long range goes through the scratch buffer in blocks of 64 pages.
    constexpr std::uint64_t kBlockPages = 64;
    auto* out = static_cast<char*>(dst);
    std::uint64_t pos = logical;
    std::size_t left = n;
    for (std::uint64_t page = first; page <= last; page += kBlockPages) {
        const std::uint64_t count = std::min(kBlockPages, last - page + 1);
        pages_.resize(count * kPageSize);
        std::size_t got = 0;
        while (got < pages_.size()) {
            ssize_t r = ::pread(fd_, pages_.data() + got, pages_.size() - got,
                                static_cast<off_t>(page * kPageSize + got));
            if (r < 0 && errno == EINTR) continue;
            if (r <= 0) {
                fail(page * kPageSize + got, std::string("E57 ") + what + ": cannot read: " +
                                                 (r < 0 ? std::strerror(errno) : "end of file"));
            }
            got += static_cast<std::size_t>(r);
        }
        for (std::uint64_t k = 0; k < count; ++k) {
            const char* p = pages_.data() + k * kPageSize;
            const std::uint32_t stored = load_be32(p + kPagePayload);
            const std::uint32_t computed = crc32c(p, kPagePayload);
            if (stored != computed) {
                char buf[96];
                std::snprintf(buf, sizeof buf, " (stored 0x%08x, computed 0x%08x)", stored,
                              computed);
                fail((page + k) * kPageSize + kPagePayload, std::string("E57 ") + what +
                                                                ": bad CRC-32C checksum of page " +
                                                                std::to_string(page + k) + buf);
            }
            const std::uint64_t in_page = pos - (page + k) * kPagePayload;
            const std::size_t take = std::min<std::uint64_t>(left, kPagePayload - in_page);
            std::memcpy(out, p + in_page, take);
            out += take;
            pos += take;
            left -= take;
        }
    }
}

PageWriter::PageWriter(std::ostream& out) : out_(out) { page_.reserve(kPagePayload); }

void PageWriter::write(const void* data, std::size_t n) {
    const auto* p = static_cast<const char*>(data);
    while (n > 0) {
        std::size_t take = std::min<std::size_t>(n, kPagePayload - page_.size());
        page_.insert(page_.end(), p, p + take);
        p += take;
        n -= take;
        position_ += take;
        if (page_.size() == kPagePayload) flush_page();
    }
}

void PageWriter::pad_to(std::uint64_t alignment) {
    static const char zeros[64] = {};
    while (position_ % alignment != 0) {
        write(zeros, std::min<std::uint64_t>(sizeof zeros, alignment - position_ % alignment));
    }
}

void PageWriter::flush_page() {
    page_.resize(kPagePayload, 0);
    std::uint32_t crc = __builtin_bswap32(crc32c(page_.data(), kPagePayload));
    const char* c = reinterpret_cast<const char*>(&crc);
    if (pages_written_ == 0 && first_page_.empty()) {
        // Page 0 waits for the header; its place in the file is reserved now.
        first_page_ = page_;
        static const char zeros[kPageSize] = {};
        out_.write(zeros, kPageSize);
    } else {
        out_.write(page_.data(), static_cast<std::streamsize>(kPagePayload));
        out_.write(c, 4);
    }
    ++pages_written_;
    page_.clear();
}

std::uint64_t PageWriter::final_physical_length() const {
    return (pages_written_ + (page_.empty() ? 0 : 1)) * kPageSize;
}

std::uint64_t PageWriter::finish(const char (&header)[kFileHeaderSize]) {
    if (!page_.empty() || pages_written_ == 0) flush_page();
    std::memcpy(first_page_.data(), header, kFileHeaderSize);
    std::uint32_t crc = __builtin_bswap32(crc32c(first_page_.data(), kPagePayload));
    out_.seekp(0);
    out_.write(first_page_.data(), static_cast<std::streamsize>(kPagePayload));
    out_.write(reinterpret_cast<const char*>(&crc), 4);
    out_.seekp(0, std::ios::end);
    return pages_written_ * kPageSize;
}

}  // namespace floorscan::io::e57
