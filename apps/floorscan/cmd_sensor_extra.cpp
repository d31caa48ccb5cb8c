#include <string>
#include <utility>
#include <vector>

#include "commands.h"

namespace floorscan::app {

void define_sensor_extra(CLI::App&, std::vector<std::pair<CLI::App*, Action>>&) {}

}  // namespace floorscan::app
