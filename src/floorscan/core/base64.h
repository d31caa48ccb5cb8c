#pragma once

#include <string>
#include <string_view>

namespace floorscan {

// Standard base64 (RFC 4648, with padding), for data: URLs in SVG and HTML outputs.
std::string base64_encode(std::string_view bytes);

}  // namespace floorscan
