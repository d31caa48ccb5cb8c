#include <cstdio>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "commands.h"
#include "floorscan/core/error.h"
#include "floorscan/core/log.h"
#include "floorscan/core/threads.h"
#include "floorscan/core/version.h"

namespace floorscan::app {

namespace {
const CommandSpec kCommands[] = {
    {"plan", "Make a measured 2D floor plan from an indoor scan", define_plan},
    {"sensor", "Evaluate depth sensors from recorded frames of a wall", define_sensor},
    {"simulate", "Generate a scan with exact ground truth from a layout", define_simulate},
    {"eval", "Score a floor plan against ground truth", define_eval},
    {"info", "Describe scan files: format, points, fields, bounds, units, up axis", define_info},
};
}  // namespace

void define_not_built(CLI::App& sub, Action& run) {
    sub.allow_extras();
    std::string name = sub.get_name();
    run = [name] {
        std::fprintf(stderr, "floorscan %s: not built yet\n", name.c_str());
        return 2;
    };
}

int main_impl(int argc, char** argv) {
    CLI::App app{"floorscan: measured floor plans from 3D scans, and depth-sensor evaluation"};
    app.require_subcommand(1);
    app.set_version_flag("--version", std::string("floorscan ") + kVersion);
    bool quiet = false;
    bool verbose = false;
    int threads = 0;
    app.add_flag("-q,--quiet", quiet, "Print only results and errors");
    app.add_flag("-v,--verbose", verbose, "Print each step and its time");
    app.add_option("--threads", threads, "Worker threads (0 = all cores)")
        ->check(CLI::NonNegativeNumber);
    std::map<std::string, Action> actions;
    for (const auto& spec : kCommands) {
        CLI::App* sub = app.add_subcommand(spec.name, spec.summary);
        spec.define(*sub, actions[spec.name]);
    }
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        int code = app.exit(e);
        return code == 0 ? 0 : 2;
    }
    log::set_level(quiet ? log::Level::kQuiet : verbose ? log::Level::kVerbose : log::Level::kInfo);
    set_thread_count(threads);
    for (const auto& spec : kCommands) {
        CLI::App* sub = app.get_subcommand(spec.name);
        if (sub->parsed()) {
            try {
                return actions[spec.name]();
            } catch (const UsageError& e) {
                std::fprintf(stderr, "floorscan %s: %s\n", spec.name, e.what());
                return 2;
            } catch (const Error& e) {
                std::fprintf(stderr, "floorscan %s: %s\n", spec.name, e.what());
                return 1;
            } catch (const std::filesystem::filesystem_error& e) {
                // A folder that cannot be made or written: bad input, named, not a crash.
                std::string paths = e.path1().string();
                if (!e.path2().empty()) paths += ", " + e.path2().string();
                std::fprintf(stderr, "floorscan %s: output: %s: %s\n", spec.name,
                             printable(paths).c_str(), printable(e.code().message()).c_str());
                return 1;
            } catch (const nlohmann::json::exception& e) {
                std::fprintf(stderr, "floorscan %s: invalid JSON content: %s\n", spec.name,
                             printable(e.what()).c_str());
                return 1;
            } catch (const std::bad_alloc&) {
                std::fprintf(stderr, "floorscan %s: out of memory\n", spec.name);
                return 1;
            } catch (const std::exception& e) {
                std::fprintf(stderr, "floorscan %s: internal error: %s\n", spec.name,
                             printable(e.what()).c_str());
                return 1;
            }
        }
    }
    return 2;
}

}  // namespace floorscan::app

// main_impl reports every error of a command; this catches what its set-up could throw.
int main(int argc, char** argv) {
    try {
        return floorscan::app::main_impl(argc, argv);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "floorscan: internal error: %s\n", e.what());
    } catch (...) {
        std::fprintf(stderr, "floorscan: internal error\n");
    }
    return 1;
}
