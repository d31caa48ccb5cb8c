#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace floorscan::io {

// Opens a regular file read-only and returns its descriptor (the caller closes it) and, in `size`,
// its size in bytes. Throws InputError naming the file when it cannot be opened or is no regular
// file.
int open_regular_file(const std::string& path, std::uint64_t& size);

// A read-only memory map of a whole file (the fastest way to parse large binary scans, and the
// input is never modified). Throws InputError naming the file when it cannot be opened.
class MappedFile {
public:
    explicit MappedFile(const std::string& path);
    ~MappedFile();
    MappedFile(const MappedFile&) = delete;
    MappedFile& operator=(const MappedFile&) = delete;

    const char* data() const { return data_; }
    std::size_t size() const { return size_; }
    const std::string& path() const { return path_; }

private:
    std::string path_;
    const char* data_ = nullptr;
    std::size_t size_ = 0;
};

}  // namespace floorscan::io
