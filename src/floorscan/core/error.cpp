#include "floorscan/core/error.h"

namespace floorscan {

namespace {
std::string compose(const std::string& stage, const std::string& file, const std::string& position,
                    const std::string& what) {
    std::string out;
    if (!stage.empty()) out += stage + ": ";
    if (!file.empty()) out += file + ": ";
    if (!position.empty()) out += position + ": ";
    return out + what;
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
