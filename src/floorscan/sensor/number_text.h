#pragma once

#include <string>

namespace floorscan::sensor {

// A number with `decimals` digits after the point for the report's tables and plots; "NA" when it
// is not finite (a metric that could not be measured).
std::string number_text(double v, int decimals);

}  // namespace floorscan::sensor
