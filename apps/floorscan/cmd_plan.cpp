#include "commands.h"

namespace floorscan::app {

void define_plan(CLI::App& sub, Action& run) { define_not_built(sub, run); }

}  // namespace floorscan::app
