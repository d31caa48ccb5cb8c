#include "floorscan/core/cleanup.h"

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <mutex>

#include "floorscan/core/error.h"

namespace floorscan {

namespace {

constexpr int kSlots = 32;
constexpr std::size_t kPathBytes = 4096;
constexpr int kSignals[] = {SIGINT, SIGTERM, SIGHUP, SIGQUIT};

// A slot is written only while `active` is false, and read by the handler only while it is true.
struct Slot {
    std::atomic<bool> active{false};
    char path[kPathBytes];
};
Slot g_slots[kSlots];
std::mutex g_slots_mutex;  // between registering threads; never taken by the handler
std::atomic<int> g_deferred{0};
std::atomic<int> g_pending{0};
std::once_flag g_installed;

// getdents64 records (linux_dirent64); glibc 2.36 has no wrapper.
struct Dirent64 {
    std::uint64_t ino;
    std::int64_t off;
    unsigned short reclen;
    unsigned char type;
    char name[1];
};

// Removes `name` under `dir_fd`: a file or link at once, a folder after its content. Depth is
// bounded (staging folders are two levels deep); a deeper tree is left rather than risk the
// stack of the thread the signal landed on.
void remove_at(int dir_fd, const char* name, int depth) {
    if (::unlinkat(dir_fd, name, 0) == 0 || errno == ENOENT) return;
    if (depth > 8) return;
    int fd = ::openat(dir_fd, name, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
    if (fd < 0) return;
    alignas(8) char buf[1024];
    // Entries removed while listing may shift the rest: list again until a pass finds nothing.
    for (int pass = 0; pass < 64; ++pass) {
        bool found = false;
        ::lseek(fd, 0, SEEK_SET);
        while (true) {
            long n = ::syscall(SYS_getdents64, fd, buf, sizeof buf);
            if (n <= 0) break;
            for (long at = 0; at < n;) {
                const auto* d = reinterpret_cast<const Dirent64*>(buf + at);
                at += d->reclen;
                if (std::strcmp(d->name, ".") == 0 || std::strcmp(d->name, "..") == 0) continue;
                found = true;
                remove_at(fd, d->name, depth + 1);
            }
        }
        if (!found) break;
    }
    ::close(fd);
    ::unlinkat(dir_fd, name, AT_REMOVEDIR);
}

void remove_registered() {
    for (auto& slot : g_slots) {
        if (slot.active.load(std::memory_order_acquire)) remove_at(AT_FDCWD, slot.path, 0);
    }
}

extern "C" void on_signal(int sig) {
    const int saved = errno;
    if (g_deferred.load() > 0) {
        g_pending.store(sig);
        errno = saved;
        return;
    }
    remove_registered();
    struct sigaction dfl {};
    dfl.sa_handler = SIG_DFL;
    ::sigemptyset(&dfl.sa_mask);
    ::sigaction(sig, &dfl, nullptr);
    // Blocked while the handler runs: delivered, with the default action, when it returns.
    ::raise(sig);
    errno = saved;
}

void install_handlers() {
    for (int sig : kSignals) {
        struct sigaction old {};
        if (::sigaction(sig, nullptr, &old) != 0 || old.sa_handler == SIG_IGN) continue;
        struct sigaction sa {};
        sa.sa_handler = on_signal;
        ::sigemptyset(&sa.sa_mask);
        for (int other : kSignals) ::sigaddset(&sa.sa_mask, other);
        sa.sa_flags = SA_RESTART;
        ::sigaction(sig, &sa, nullptr);
    }
}

}  // namespace

RemoveOnSignal::RemoveOnSignal(const std::string& path) {
    if (path.empty() || path.size() >= kPathBytes) {
        throw OutputError("cleanup", path, "", "path too long to register for removal");
    }
    std::call_once(g_installed, install_handlers);
    std::lock_guard<std::mutex> lock(g_slots_mutex);
    for (int i = 0; i < kSlots; ++i) {
        if (g_slots[i].active.load()) continue;
        std::memcpy(g_slots[i].path, path.c_str(), path.size() + 1);
        g_slots[i].active.store(true, std::memory_order_release);
        slot_ = i;
        return;
    }
    // All slots taken (many nested runs in one process): this path is cleaned on normal exits.
}

RemoveOnSignal::~RemoveOnSignal() {
    if (slot_ < 0) return;
    std::lock_guard<std::mutex> lock(g_slots_mutex);
    g_slots[slot_].active.store(false, std::memory_order_release);
}

DeferSignals::DeferSignals() { g_deferred.fetch_add(1); }

DeferSignals::~DeferSignals() {
    if (g_deferred.fetch_sub(1) != 1) return;
    const int sig = g_pending.exchange(0);
    if (sig != 0) ::raise(sig);
}

bool remove_tree_now(const std::string& path) {
    remove_at(AT_FDCWD, path.c_str(), 0);
    return ::access(path.c_str(), F_OK) != 0 && errno == ENOENT;
}

bool process_is_gone(long pid) {
    if (pid <= 0) return false;
    return ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH;
}

}  // namespace floorscan
