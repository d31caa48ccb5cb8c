#include "floorscan/core/timing.h"

#include <ctime>

#include "floorscan/core/log.h"

namespace floorscan {

namespace {
// CPU time of all threads of the process: beside the wall time it shows how parallel a step ran,
// and it stays meaningful on a machine shared with other work.
double process_cpu_seconds() {
    timespec t{};
    if (clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t) != 0) return 0.0;
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}
}  // namespace

StepRunner::Scope::Scope(StepRunner& r, std::string n)
    : runner(r),
      name(std::move(n)),
      start(std::chrono::steady_clock::now()),
      cpu_start(process_cpu_seconds()) {
    ++runner.index_;
    log::verbose(log::str("[", runner.index_, "/", runner.total_, "] ", name, " ..."));
}

StepRunner::Scope::~Scope() {
    double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    runner.seconds_.emplace_back(name, s);
    double cpu = process_cpu_seconds() - cpu_start;
    log::verbose(log::str("[", runner.index_, "/", runner.total_, "] ", name, ": ", s, " s (CPU ",
                          cpu, " s)"));
}

}  // namespace floorscan
