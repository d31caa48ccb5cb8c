#pragma once

namespace floorscan {
inline constexpr const char* kVersion = "0.1.0";
}
