#include "floorscan/core/atomic_file.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "floorscan/core/error.h"

namespace floorscan {

namespace {
std::string make_temp_name(const std::string& path) {
    static int counter = 0;
    return path + ".tmp." + std::to_string(getpid()) + "." + std::to_string(++counter);
}

void rename_or_throw(const std::string& from, const std::string& to) {
    if (std::rename(from.c_str(), to.c_str()) != 0) {
        std::string why = std::strerror(errno);
        std::remove(from.c_str());
        throw OutputError("output", to, "", "cannot write: " + why);
    }
}
}  // namespace

AtomicFile::AtomicFile(std::string path, bool binary)
    : path_(std::move(path)), temp_path_(make_temp_name(path_)) {
    out_.open(temp_path_, binary ? std::ios::binary | std::ios::out : std::ios::out);
    if (!out_) {
        throw OutputError("output", path_, "",
                          std::string("cannot create: ") + std::strerror(errno));
    }
}

AtomicFile::~AtomicFile() {
    if (!committed_) {
        out_.close();
        std::remove(temp_path_.c_str());
    }
}

void AtomicFile::commit() {
    out_.flush();
    bool ok = static_cast<bool>(out_);
    out_.close();
    if (!ok || out_.fail()) {
        std::remove(temp_path_.c_str());
        committed_ = true;
        throw OutputError("output", path_, "", "write failed (disk full?)");
    }
    committed_ = true;
    rename_or_throw(temp_path_, path_);
}

void write_file_atomic(const std::string& path, const std::string& content) {
    AtomicFile file(path);
    file.stream().write(content.data(), static_cast<std::streamsize>(content.size()));
    file.commit();
}

AtomicPath::AtomicPath(std::string path)
    : path_(std::move(path)), temp_path_(make_temp_name(path_)) {}

AtomicPath::~AtomicPath() {
    if (!committed_) std::remove(temp_path_.c_str());
}

void AtomicPath::commit() {
    committed_ = true;
    rename_or_throw(temp_path_, path_);
}

}  // namespace floorscan
