#include "floorscan/core/error.h"

#include <cstdio>

namespace floorscan {

namespace {

// Length of the valid UTF-8 sequence at s[i] (1 to 4), or 0 when it is not one.
std::size_t utf8_length(const std::string& s, std::size_t i) {
    const auto c = static_cast<unsigned char>(s[i]);
    std::size_t n = c >= 0xF0 && c <= 0xF4 ? 4 : c >= 0xE0 ? 3 : c >= 0xC2 && c <= 0xDF ? 2 : 0;
    if (n == 0 || i + n > s.size()) return 0;
    for (std::size_t k = 1; k < n; ++k) {
        if ((static_cast<unsigned char>(s[i + k]) & 0xC0) != 0x80) return 0;
    }
    return n;
}

}  // namespace

std::string printable(const std::string& text) {
    std::string out;
    out.reserve(text.size());
    for (std::size_t i = 0; i < text.size();) {
        const auto c = static_cast<unsigned char>(text[i]);
        if (c >= 0x20 && c < 0x7F) {
            out += text[i++];
            continue;
        }
        if (c >= 0x80) {
            if (const std::size_t n = utf8_length(text, i)) {
                out.append(text, i, n);
                i += n;
                continue;
            }
        }
        char buf[8];
        std::snprintf(buf, sizeof buf, "\\x%02X", c);
        out += buf;
        ++i;
    }
    return out;
}

namespace {
std::string compose(const std::string& stage, const std::string& file, const std::string& position,
                    const std::string& what) {
    std::string out;
    if (!stage.empty()) out += stage + ": ";
    if (!file.empty()) out += file + ": ";
    if (!position.empty()) out += position + ": ";
    // File content quoted in a message (a token of a binary file) must not reach the terminal
    // as raw bytes: control characters and invalid UTF-8 are escaped.
    return printable(out + what);
}
}  // namespace

Error::Error(std::string stage, std::string file, std::string position, const std::string& what)
    : std::runtime_error(compose(stage, file, position, what)),
      stage_(std::move(stage)),
      file_(std::move(file)),
      position_(std::move(position)),
      detail_(what) {}

std::string at_byte(unsigned long long offset) { return "byte " + std::to_string(offset); }
std::string at_line(unsigned long long line) { return "line " + std::to_string(line); }

}  // namespace floorscan
