#include "floorscan/io/gz_input.h"

#include <zlib.h>

#include <climits>
#include <cstring>

#include "floorscan/core/error.h"

namespace floorscan::io::detail {

bool is_gzip(std::string_view data) {
    return data.size() >= 2 && static_cast<unsigned char>(data[0]) == 0x1f &&
           static_cast<unsigned char>(data[1]) == 0x8b;
}

struct ByteSource::Inflater {
    z_stream z{};
    bool member_done = false;
    ~Inflater() { inflateEnd(&z); }
};

ByteSource::ByteSource(const std::string& path, std::size_t block_bytes) : file_(path) {
    gzip_ = is_gzip(std::string_view(file_.data(), file_.size()));
    if (!gzip_) return;
    out_.resize(block_bytes);
    inflater_ = std::make_unique<Inflater>();
    // 16 + MAX_WBITS: expect a gzip wrapper (zlib manual, inflateInit2).
    if (inflateInit2(&inflater_->z, 16 + MAX_WBITS) != Z_OK) {
        throw InputError("io", path, "", "cannot initialise zlib");
    }
    inflater_->z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(file_.data()));
    inflater_->z.avail_in = 0;
}

ByteSource::~ByteSource() = default;

std::string_view ByteSource::next() {
    if (done_) return {};
    if (!gzip_) {
        done_ = true;
        offset_ = file_.size();
        return {file_.data(), file_.size()};
    }
    z_stream& z = inflater_->z;
    const auto* base = reinterpret_cast<const Bytef*>(file_.data());
    std::size_t produced = 0;
    while (produced < out_.size()) {
        std::size_t consumed = static_cast<std::size_t>(z.next_in - base);
        if (z.avail_in == 0 && consumed < file_.size()) {
            std::size_t left = file_.size() - consumed;
            z.avail_in = static_cast<uInt>(std::min<std::size_t>(left, UINT_MAX / 2));
        }
        if (inflater_->member_done) {
            // Another gzip member may follow (RFC 1952 2.2); trailing zero padding is tolerated.
            std::size_t rest = file_.size() - consumed;
            std::string_view tail(file_.data() + consumed, rest);
            if (rest == 0 || tail.find_first_not_of('\0') == std::string_view::npos) {
                done_ = true;
                break;
            }
            if (!is_gzip(tail)) {
                throw FormatError("io", path(), at_byte(consumed),
                                  "unexpected data after the gzip stream");
            }
            inflateReset(&z);
            inflater_->member_done = false;
        }
        z.next_out = reinterpret_cast<Bytef*>(out_.data() + produced);
        z.avail_out = static_cast<uInt>(out_.size() - produced);
        int rc = inflate(&z, Z_NO_FLUSH);
        produced = out_.size() - z.avail_out;
        if (rc == Z_STREAM_END) {
            inflater_->member_done = true;
            continue;
        }
        if (rc == Z_BUF_ERROR && z.avail_in == 0) {
            throw FormatError("io", path(), at_byte(file_.size()),
                              "truncated gzip data (the compressed stream ends early)");
        }
        if (rc != Z_OK && rc != Z_BUF_ERROR) {
            std::size_t at = static_cast<std::size_t>(z.next_in - base);
            throw FormatError(
                "io", path(), at_byte(at),
                std::string("corrupt gzip data: ") + (z.msg ? z.msg : "inflate failed"));
        }
    }
    std::string_view block(out_.data(), produced);
    offset_ += produced;
    if (produced == 0) done_ = true;
    return block;
}

std::string read_head(const std::string& path, std::size_t max_bytes, bool* gzip) {
    ByteSource source(path, max_bytes);
    if (gzip) *gzip = source.gzip();
    std::string_view block = source.next();
    return std::string(block.substr(0, max_bytes));
}

}  // namespace floorscan::io::detail
