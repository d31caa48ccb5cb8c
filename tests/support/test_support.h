#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace floorscan::testing {

inline std::string source_dir() { return FLOORSCAN_SOURCE_DIR; }

// Real recordings made by others live beside the project root, never in the repository.
inline std::string shared_data(const std::string& relative) {
    return source_dir() + "/../shared/data/" + relative;
}

inline bool have_shared_data(const std::string& relative) {
    return std::filesystem::exists(shared_data(relative));
}

// The folders temp_dir made, removed when the test binary exits.
class TempFolders {
public:
    static TempFolders& instance() {
        static TempFolders folders;
        return folders;
    }
    void add(const std::filesystem::path& dir) { dirs_.push_back(dir); }
    ~TempFolders() {
        if (std::getenv("FLOORSCAN_KEEP_TEMP")) return;  // to look at a failed test's files
        for (const auto& dir : dirs_) {
            std::error_code ignored;
            std::filesystem::remove_all(dir, ignored);
        }
    }

private:
    std::vector<std::filesystem::path> dirs_;
};

// A fresh empty folder for one test, removed when the test binary exits (kept with
// FLOORSCAN_KEEP_TEMP set).
inline std::string temp_dir(const std::string& name) {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string test = info ? std::string(info->test_suite_name()) + "_" + info->name() : "test";
    auto dir = std::filesystem::temp_directory_path() /
               ("floorscan_" + test + "_" + name + "_" + std::to_string(getpid()));
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    TempFolders::instance().add(dir);
    return dir.string();
}

// The folder the npm test oracles are installed into (under the build tree).
inline std::string npm_dir() { return FLOORSCAN_NPM_DIR; }

// Installs an npm package the tests use as an independent oracle (scripts/npm-oracles.sh), once
// per build tree; false when node, npm or the registry cannot be reached (the test then skips).
inline bool npm_oracle(const std::string& package_at_version) {
    const std::string cmd = "'" + source_dir() + "/scripts/npm-oracles.sh' '" + npm_dir() + "' '" +
                            package_at_version + "'";
    const int rc = std::system(cmd.c_str());
    return WIFEXITED(rc) && WEXITSTATUS(rc) == 0;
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
