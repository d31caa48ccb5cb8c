#include "floorscan/core/timing.h"

#include "floorscan/core/log.h"

namespace floorscan {

StepRunner::Scope::Scope(StepRunner& r, std::string n)
    : runner(r), name(std::move(n)), start(std::chrono::steady_clock::now()) {
    ++runner.index_;
    log::verbose(log::str("[", runner.index_, "/", runner.total_, "] ", name, " ..."));
}

StepRunner::Scope::~Scope() {
    double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    runner.seconds_.emplace_back(name, s);
    log::verbose(log::str("[", runner.index_, "/", runner.total_, "] ", name, ": ", s, " s"));
}

double StepRunner::total_seconds() const {
    double sum = 0;
    for (const auto& [name, s] : seconds_) sum += s;
    return sum;
}

}  // namespace floorscan
