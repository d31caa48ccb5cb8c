#pragma once

#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

// The physical layer of an E57 file (ASTM E2807, 5.2): the file is a sequence of 1,024-byte pages,
// each holding 1,020 bytes of payload followed by the big-endian CRC-32C (Castagnoli) of those
// bytes. Offsets in the file header and the XML are physical (counting the CRC words); the data
// itself is a logical byte stream with the CRC words removed.
namespace floorscan::io::e57 {

constexpr std::uint64_t kPageSize = 1024;
constexpr std::uint64_t kPagePayload = 1020;
constexpr std::size_t kFileHeaderSize = 48;

// CRC-32C of `n` bytes (the SSE4.2 instruction where the CPU has it, else a table).
std::uint32_t crc32c(const void* data, std::size_t n);

inline std::uint64_t logical_to_physical(std::uint64_t logical) {
    return logical / kPagePayload * kPageSize + logical % kPagePayload;
}
// Only meaningful for an offset inside a page's payload (offset % 1024 < 1020).
inline std::uint64_t physical_to_logical(std::uint64_t physical) {
    return physical / kPageSize * kPagePayload + physical % kPageSize;
}
inline bool is_payload_offset(std::uint64_t physical) {
    return physical % kPageSize < kPagePayload;
}

// Reads logical bytes of an E57 file through pread, checking the CRC of every page it touches.
// Nothing is mapped, so memory stays at the caller's buffers whatever the file size.
class PagedFile {
public:
    explicit PagedFile(const std::string& path);
    ~PagedFile();
    PagedFile(const PagedFile&) = delete;
    PagedFile& operator=(const PagedFile&) = delete;

    const std::string& path() const { return path_; }
    std::uint64_t physical_size() const { return size_; }
    // Bytes of payload in the whole pages of the file.
    std::uint64_t logical_size() const { return size_ / kPageSize * kPagePayload; }

    // Copies `n` logical bytes from `logical` into `dst`. `what` names the part being read for
    // the error message (a bad CRC, a read past the end of the file).
    void read(std::uint64_t logical, void* dst, std::size_t n, const char* what) const;

    // Throws FormatError naming the file and the physical byte offset.
    [[noreturn]] void fail(std::uint64_t physical, const std::string& detail) const;

private:
    std::string path_;
    int fd_ = -1;
    std::uint64_t size_ = 0;
    mutable std::vector<char> pages_;
};

// Writes a logical byte stream as CRC-checked pages. Page 0, which holds the file header, is kept
// and written last by finish(), once the header's offsets are known.
class PageWriter {
public:
    explicit PageWriter(std::ostream& out);
    std::uint64_t logical_position() const { return position_; }
    void write(const void* data, std::size_t n);
    void pad_to(std::uint64_t logical_alignment);
    // Pads the last page, writes it and page 0 with `header` (48 bytes) in its first bytes.
    // Returns the physical file length.
    std::uint64_t finish(const char (&header)[kFileHeaderSize]);
    // The physical length the file will have once finish() has written the last page.
    std::uint64_t final_physical_length() const;

private:
    void flush_page();
    std::ostream& out_;
    std::uint64_t position_ = 0;
    std::vector<char> page_;
    std::vector<char> first_page_;
    std::uint64_t pages_written_ = 0;
};

}  // namespace floorscan::io::e57
