#include "commands.h"

namespace floorscan::app {

void define_sensor(CLI::App& sub, Action& run) { define_not_built(sub, run); }

}  // namespace floorscan::app
