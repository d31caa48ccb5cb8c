#pragma once

#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/time.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include "support/test_support.h"

// The floorscan binary as a child process the test can time, measure and signal (popen in
// test_support.h gives neither the peak memory nor the pid).
namespace floorscan::testing {

struct ChildResult {
    int exit_code = -1;      // -1 when ended by a signal
    int signal = 0;          // the signal that ended it, else 0
    double seconds = 0;      // wall time
    double cpu_seconds = 0;  // user + system time of the child
    double peak_mb = 0;      // peak resident set (ru_maxrss)
    std::string output;      // stdout and stderr together
};

class Child {
public:
    // Starts FLOORSCAN_BINARY with `args` (one argument each, no shell), output to a file.
    explicit Child(const std::vector<std::string>& args, const std::string& output_file)
        : output_file_(output_file), start_(std::chrono::steady_clock::now()) {
        pid_ = ::fork();
        if (pid_ == 0) {
            int fd = ::open(output_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
            if (fd >= 0) {
                ::dup2(fd, 1);
                ::dup2(fd, 2);
            }
            std::vector<char*> argv;
            std::string binary = FLOORSCAN_BINARY;
            argv.push_back(binary.data());
            std::vector<std::string> copy = args;
            for (auto& a : copy) argv.push_back(a.data());
            argv.push_back(nullptr);
            ::execv(binary.c_str(), argv.data());
            ::_exit(127);
        }
    }
    pid_t pid() const { return pid_; }
    void send(int sig) const { ::kill(pid_, sig); }

    ChildResult wait() {
        ChildResult r;
        int status = 0;
        struct rusage usage {};
        ::wait4(pid_, &status, 0, &usage);
        r.seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
        r.peak_mb = static_cast<double>(usage.ru_maxrss) / 1024.0;
        auto secs = [](const timeval& t) { return t.tv_sec + 1e-6 * t.tv_usec; };
        r.cpu_seconds = secs(usage.ru_utime) + secs(usage.ru_stime);
        if (WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
        if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
        r.output = read_text(output_file_);
        return r;
    }

private:
    pid_t pid_ = -1;
    std::string output_file_;
    std::chrono::steady_clock::time_point start_;
};

inline ChildResult run_measured(const std::vector<std::string>& args, const std::string& output) {
    return Child(args, output).wait();
}

}  // namespace floorscan::testing
