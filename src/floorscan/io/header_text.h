#pragma once

#include <charconv>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

// The text headers of PLY and PCD files: lines read from the start of a memory-mapped buffer,
// split into words, numbers parsed whole.
namespace floorscan::io::detail {

class HeaderLines {
public:
    HeaderLines(const char* data, std::size_t size) : data_(data), size_(size) {}

    // The next line without its "\n" or "\r\n"; false when the buffer has no more bytes.
    bool next(std::string_view* line) {
        if (pos_ >= size_) return false;
        ++line_no_;
        const void* nl = std::memchr(data_ + pos_, '\n', size_ - pos_);
        const std::size_t end =
            nl ? static_cast<std::size_t>(static_cast<const char*>(nl) - data_) : size_;
        *line = std::string_view(data_ + pos_, end - pos_);
        pos_ = nl ? end + 1 : size_;
        if (!line->empty() && line->back() == '\r') line->remove_suffix(1);
        return true;
    }
    std::uint64_t line_no() const { return line_no_; }  // of the last line read, from 1
    std::size_t offset() const { return pos_; }         // where the next line starts

private:
    const char* data_;
    std::size_t size_;
    std::size_t pos_ = 0;
    std::uint64_t line_no_ = 0;
};

// The words of `line`, separated by spaces and tabs.
inline std::vector<std::string_view> split_words(std::string_view line) {
    std::vector<std::string_view> out;
    std::size_t i = 0;
    while (i < line.size()) {
        while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
        std::size_t b = i;
        while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
        if (i > b) out.push_back(line.substr(b, i - b));
    }
    return out;
}

// `s` as a number when all of it is one.
template <typename T>
bool parse_whole(std::string_view s, T& out) {
    auto res = std::from_chars(s.data(), s.data() + s.size(), out);
    return res.ec == std::errc() && res.ptr == s.data() + s.size();
}

// The value `word` names in `table` ({name, value} pairs); false when it names none.
template <typename T, std::size_t N>
bool lookup_name(std::string_view word, const std::pair<const char*, T> (&table)[N], T& out) {
    for (const auto& [name, value] : table) {
        if (word == name) {
            out = value;
            return true;
        }
    }
    return false;
}

}  // namespace floorscan::io::detail
