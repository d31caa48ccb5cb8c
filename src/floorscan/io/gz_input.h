#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "floorscan/io/mapped_file.h"

namespace floorscan::io::detail {

// True when `data` starts with the gzip magic bytes 1f 8b.
bool is_gzip(std::string_view data);

// A file's bytes as a sequence of blocks: a plain file is one block (the memory map); a gzip
// file (RFC 1952, concatenated members allowed) is inflated with zlib block by block, so only
// the compressed map and one block of output are held at a time.
class ByteSource {
public:
    explicit ByteSource(const std::string& path, std::size_t block_bytes = 4u << 20);
    ~ByteSource();
    ByteSource(const ByteSource&) = delete;
    ByteSource& operator=(const ByteSource&) = delete;

    bool gzip() const { return gzip_; }
    // Size of the file on disk (compressed, for gzip).
    std::size_t file_size() const { return file_.size(); }
    const std::string& path() const { return file_.path(); }
    // The next block; empty at the end. Valid until the next call. Throws FormatError for
    // corrupt or truncated gzip data, naming the compressed byte offset.
    std::string_view next();
    // Offset of the next block's first byte in the (decompressed) stream.
    std::uint64_t offset() const { return offset_; }

private:
    MappedFile file_;
    bool gzip_ = false;
    bool done_ = false;
    std::uint64_t offset_ = 0;
    std::string out_;
    struct Inflater;
    std::unique_ptr<Inflater> inflater_;
};

// Up to `max_bytes` from the start of the (decompressed) file, for format sniffing.
std::string read_head(const std::string& path, std::size_t max_bytes, bool* gzip = nullptr);

}  // namespace floorscan::io::detail
