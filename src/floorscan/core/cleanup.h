#pragma once

#include <string>

namespace floorscan {

// Files and folders that must not outlive an interrupted run: staging folders, temporaries.
// While a RemoveOnSignal exists, SIGINT, SIGTERM, SIGHUP or SIGQUIT remove its path (a folder
// recursively) and then end the process by the same signal with its default action, so the exit
// status still names the signal. The removal inside the handler is async-signal-safe (openat,
// getdents64, unlinkat; no allocation). Signals a parent set to be ignored (nohup, background
// jobs) stay ignored. SIGKILL cannot be caught: callers clean what dead processes left.
class RemoveOnSignal {
public:
    explicit RemoveOnSignal(const std::string& path);
    ~RemoveOnSignal();  // unregisters; does not remove
    RemoveOnSignal(const RemoveOnSignal&) = delete;
    RemoveOnSignal& operator=(const RemoveOnSignal&) = delete;

private:
    int slot_ = -1;
};

// Holds those signals back while it exists (on every thread: a handler that runs only notes the
// signal); the last one to end delivers a held signal, so a set of renames is never cut short.
class DeferSignals {
public:
    DeferSignals();
    ~DeferSignals();
    DeferSignals(const DeferSignals&) = delete;
    DeferSignals& operator=(const DeferSignals&) = delete;
};

// Removes `path` (recursively) with the same async-signal-safe code; true when nothing is left.
bool remove_tree_now(const std::string& path);

// True when `pid` names no running process (ESRCH): what a dead run left may be cleaned.
bool process_is_gone(long pid);

}  // namespace floorscan
