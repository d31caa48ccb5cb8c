#pragma once

#include <fstream>
#include <string>

namespace floorscan {

// Writes an output file under a temporary name in the same folder and renames it over the final
// path only on commit(), so a failed or interrupted run never leaves a half file over a good one.
// Destroying an uncommitted AtomicFile removes the temporary.
class AtomicFile {
public:
    explicit AtomicFile(std::string path, bool binary = true);
    ~AtomicFile();
    AtomicFile(const AtomicFile&) = delete;
    AtomicFile& operator=(const AtomicFile&) = delete;

    std::ostream& stream() { return out_; }
    const std::string& temp_path() const { return temp_path_; }
    // Flushes, checks the stream and renames; throws OutputError on failure.
    void commit();

private:
    std::string path_;
    std::string temp_path_;
    std::ofstream out_;
    bool committed_ = false;
};

// One-shot helper for small outputs (JSON, SVG text).
void write_file_atomic(const std::string& path, const std::string& content);

// For libraries that write files themselves by name (cairo): call write(temp_path), then commit.
class AtomicPath {
public:
    explicit AtomicPath(std::string path);
    ~AtomicPath();
    AtomicPath(const AtomicPath&) = delete;
    AtomicPath& operator=(const AtomicPath&) = delete;
    const std::string& temp_path() const { return temp_path_; }
    void commit();

private:
    std::string path_;
    std::string temp_path_;
    bool committed_ = false;
};

}  // namespace floorscan
