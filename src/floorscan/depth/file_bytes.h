#pragma once

#include <string>

namespace floorscan::depth {

// The whole file as bytes; throws InputError naming the file when it cannot be read.
std::string read_file_bytes(const std::string& path, const std::string& stage = "depth");

std::string lower_extension(const std::string& path);

}  // namespace floorscan::depth
