#include "floorscan/sensor/number_text.h"

#include <cmath>
#include <cstdio>

namespace floorscan::sensor {

std::string number_text(double v, int decimals) {
    if (!std::isfinite(v)) return "NA";
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
    return buf;
}

}  // namespace floorscan::sensor
