#pragma once

#include <chrono>
#include <cstdint>
#include <string>

namespace floorscan {

// A progress bar on stderr for long steps. It draws only when stderr is a terminal and the log
// level is not quiet, and redraws at most ten times a second so that calling update() from a
// hot loop costs one clock read.
class Progress {
public:
    Progress(std::string label, std::uint64_t total);
    ~Progress();
    Progress(const Progress&) = delete;
    Progress& operator=(const Progress&) = delete;

    void update(std::uint64_t done);
    void finish();

private:
    void draw(std::uint64_t done);

    std::string label_;
    std::uint64_t total_;
    bool enabled_;
    bool drawn_ = false;
    std::chrono::steady_clock::time_point last_;
};

}  // namespace floorscan
