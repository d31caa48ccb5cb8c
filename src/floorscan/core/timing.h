#pragma once

#include <chrono>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace floorscan {

// Runs the numbered, named steps of a pipeline: logs "[i/n] name" and its wall and CPU time, and
// keeps the (wall) seconds per step for the run's statistics.
class StepRunner {
public:
    explicit StepRunner(int total_steps) : total_(total_steps) {}

    template <typename F>
    auto run(const std::string& name, F&& step) -> decltype(step()) {
        Scope scope(*this, name);
        return step();
    }

    const std::vector<std::pair<std::string, double>>& seconds() const { return seconds_; }

private:
    struct Scope {
        Scope(StepRunner& runner, std::string name);
        ~Scope();
        StepRunner& runner;
        std::string name;
        std::chrono::steady_clock::time_point start;
        double cpu_start;  // s, process CPU time
    };

    int total_;
    int index_ = 0;
    std::vector<std::pair<std::string, double>> seconds_;
};

// Seconds since construction.
class Stopwatch {
public:
    Stopwatch() : start_(std::chrono::steady_clock::now()) {}
    double seconds() const {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    }

private:
    std::chrono::steady_clock::time_point start_;
};

}  // namespace floorscan
