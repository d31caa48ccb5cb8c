#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace floorscan::app {

// A subcommand: `define` adds its options to `sub` and sets `run`, which is called after parsing
// and returns the exit code. Library errors propagate out of `run` to main(), which prints them.
using Action = std::function<int()>;
using DefineFn = void (*)(CLI::App& sub, Action& run);

struct CommandSpec {
    const char* name;
    const char* summary;
    DefineFn define;
};

void define_plan(CLI::App& sub, Action& run);
void define_sensor(CLI::App& sub, Action& run);
void define_simulate(CLI::App& sub, Action& run);
void define_eval(CLI::App& sub, Action& run);
void define_info(CLI::App& sub, Action& run);

// For subcommands that are not built yet: accepts anything, says so, exits 2.
void define_not_built(CLI::App& sub, Action& run);

}  // namespace floorscan::app
