#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace floorscan::testing {

inline std::string source_dir() { return FLOORSCAN_SOURCE_DIR; }

// Real recordings made by others live beside the project root, never in the repository.
inline std::string shared_data(const std::string& relative) {
    return source_dir() + "/../shared/data/" + relative;
}

inline bool have_shared_data(const std::string& relative) {
    return std::filesystem::exists(shared_data(relative));
}

// A fresh empty folder for one test, removed at the end of the test binary's run by the OS tmp.
inline std::string temp_dir(const std::string& name) {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string test = info ? std::string(info->test_suite_name()) + "_" + info->name() : "test";
    auto dir = std::filesystem::temp_directory_path() /
               ("floorscan_" + test + "_" + name + "_" + std::to_string(getpid()));
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir.string();
}

inline std::string read_text(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream out;
    out << in.rdbuf();
    return out.str();
}

inline void write_text(const std::string& path, const std::string& content) {
    std::ofstream out(path, std::ios::binary);
    out << content;
}

struct CommandResult {
    int exit_code = -1;
    std::string output;  // stdout and stderr together
};

// Runs the floorscan binary with `args` (already shell-quoted as needed).
inline CommandResult run_floorscan(const std::string& args) {
    std::string cmd = std::string("'") + FLOORSCAN_BINARY + "' " + args + " 2>&1";
    CommandResult result;
    FILE* pipe = popen(cmd.c_str(), "r");
    if (!pipe) return result;
    char buf[4096];
    std::size_t n;
    while ((n = fread(buf, 1, sizeof buf, pipe)) > 0) result.output.append(buf, n);
    int status = pclose(pipe);
    result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return result;
}

}  // namespace floorscan::testing

// Skips the test with a clear message when ../shared/data is not beside the project.
#define FLOORSCAN_REQUIRE_SHARED(relative)                         \
    do {                                                           \
        if (!::floorscan::testing::have_shared_data(relative)) {   \
            GTEST_SKIP() << "../shared/data/" << (relative)        \
                         << " is absent: skipping real-data test"; \
        }                                                          \
    } while (0)
