#include "floorscan/plan/outputs.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>

#include "floorscan/core/cleanup.h"
#include "floorscan/core/error.h"
#include "floorscan/core/log.h"

namespace floorscan::plan {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr const char* kManifest = ".floorscan-outputs.json";
constexpr const char* kJournal = ".publish-journal.json";
constexpr const char* kStagingPrefix = ".plan-staging-";
constexpr const char* kBackup = ".old";
// What `floorscan plan` wrote before it kept a manifest: treated as the previous set.
constexpr const char* kKnownOutputs[] = {"plan.json", "plan.svg", "plan.png",
                                         "plan.pdf",  "plan.dxf", "options.json"};

using Names = std::vector<std::string>;

struct Manifest {
    Names files;        // the plan outputs
    Names debug_files;  // debug/..., a set of their own
    Names made_dirs;    // folders floorscan created (removed when empty and unused)
};

json to_json(const Manifest& m) {
    return {{"schema", "floorscan.outputs/1"},
            {"files", m.files},
            {"debug_files", m.debug_files},
            {"made_dirs", m.made_dirs}};
}

// A name from a manifest or journal is used only when it stays inside OUTDIR.
bool safe_name(const std::string& name) {
    if (name.empty() || name.front() == '/') return false;
    for (const auto& part : fs::path(name)) {
        if (part == ".." || part == ".") return false;
    }
    return true;
}

Names names_of(const json& j, const char* key) {
    Names out;
    if (!j.is_object() || !j.contains(key) || !j.at(key).is_array()) return out;
    for (const auto& v : j.at(key)) {
        if (v.is_string() && safe_name(v.get<std::string>())) out.push_back(v.get<std::string>());
    }
    return out;
}

std::optional<json> read_json(const fs::path& path) {
    std::ifstream in(path);
    if (!in) return std::nullopt;
    json j = json::parse(in, nullptr, false);
    if (j.is_discarded() || !j.is_object()) return std::nullopt;
    return j;
}

bool exists_no_follow(const fs::path& p) {
    std::error_code ec;
    return fs::symlink_status(p, ec).type() != fs::file_type::not_found && !ec;
}

Manifest read_manifest(const fs::path& out_dir) {
    Manifest m;
    if (auto j = read_json(out_dir / kManifest)) {
        m.files = names_of(*j, "files");
        m.debug_files = names_of(*j, "debug_files");
        m.made_dirs = names_of(*j, "made_dirs");
        return m;
    }
    std::error_code ec;
    for (const char* name : kKnownOutputs) {
        if (fs::is_regular_file(out_dir / name, ec)) m.files.push_back(name);
    }
    return m;
}

// Regular files under `dir`, relative to `base`, skipping the journal and the backups.
void list_files(const fs::path& base, const fs::path& dir, Names* out) {
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(dir, ec)) {
        const std::string name = entry.path().filename().string();
        if (name == kJournal || name == kBackup || name.rfind(".manifest", 0) == 0) continue;
        if (entry.is_directory(ec)) {
            list_files(base, entry.path(), out);
        } else if (entry.is_regular_file(ec)) {
            out->push_back(fs::relative(entry.path(), base, ec).string());
        }
    }
}

Names minus(const Names& a, const Names& b) {
    Names out;
    for (const auto& x : a) {
        if (std::find(b.begin(), b.end(), x) == b.end()) out.push_back(x);
    }
    return out;
}

[[noreturn]] void fail(const fs::path& path, const std::string& what, int err) {
    throw OutputError("plan", path.string(), "", what + ": " + std::strerror(err));
}

// The test hook: FLOORSCAN_TEST_RENAME_FAULT=K makes the K-th rename of a publication fail,
// K:kill ends the process there by SIGKILL, K:term sends SIGTERM (held until the set is done).
void maybe_inject_fault(int rename_number, const fs::path& target) {
    const char* spec = std::getenv("FLOORSCAN_TEST_RENAME_FAULT");
    if (!spec) return;
    const int at = std::atoi(spec);
    if (at != rename_number) return;
    const std::string mode = std::strchr(spec, ':') ? std::strchr(spec, ':') + 1 : "";
    if (mode == "kill") std::raise(SIGKILL);
    if (mode == "term") {
        std::raise(SIGTERM);
        return;
    }
    throw OutputError("plan", target.string(), "", "injected rename fault (test hook)");
}

// An exclusive flock on OUTDIR itself (no lock file left behind), released by the kernel when
// the process ends however it ends.
class FolderLock {
public:
    explicit FolderLock(const fs::path& dir) {
        fd_ = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
        if (fd_ >= 0 && ::flock(fd_, LOCK_EX) != 0) {
            ::close(fd_);
            fd_ = -1;
        }
    }
    ~FolderLock() {
        if (fd_ >= 0) ::close(fd_);
    }
    FolderLock(const FolderLock&) = delete;
    FolderLock& operator=(const FolderLock&) = delete;

private:
    int fd_ = -1;
};

void make_parents(const fs::path& out_dir, const std::string& name, Manifest* manifest) {
    fs::path parent = fs::path(name).parent_path();
    if (parent.empty()) return;
    fs::path built;
    for (const auto& part : parent) {
        built /= part;
        const fs::path dir = out_dir / built;
        std::error_code ec;
        auto status = fs::symlink_status(dir, ec);
        if (status.type() == fs::file_type::directory) continue;
        if (status.type() != fs::file_type::not_found) {
            throw OutputError("plan", dir.string(), "",
                              "exists and is not a folder; cannot write the outputs under it");
        }
        if (!fs::create_directory(dir, ec) && ec) fail(dir, "cannot create the folder", EIO);
        manifest->made_dirs.push_back(built.string());
    }
}

// The renames of one publication, undone in reverse order when a later one fails.
class Transaction {
public:
    Transaction(fs::path out_dir, fs::path staging)
        : out_dir_(std::move(out_dir)), staging_(std::move(staging)) {}

    // Moves staging/name over OUTDIR/name, keeping the old file as a hard link for the rollback.
    void replace(const std::string& name) {
        const fs::path target = out_dir_ / name;
        const fs::path backup = staging_ / kBackup / name;
        Step step{name, false, false};
        if (exists_no_follow(target)) {
            std::error_code ec;
            fs::create_directories(backup.parent_path(), ec);
            if (::link(target.c_str(), backup.c_str()) != 0) fail(target, "cannot keep", errno);
            step.had_old = true;
        }
        steps_.push_back(step);
        maybe_inject_fault(++renames_, target);
        if (::rename((staging_ / name).c_str(), target.c_str()) != 0)
            fail(target, "cannot move the output into place", errno);
        steps_.back().done = true;
    }
    // Moves an output of the previous set out of OUTDIR (into the backups).
    void remove(const std::string& name) {
        const fs::path target = out_dir_ / name;
        if (!exists_no_follow(target)) return;
        const fs::path backup = staging_ / kBackup / name;
        std::error_code ec;
        fs::create_directories(backup.parent_path(), ec);
        maybe_inject_fault(++renames_, target);
        if (::rename(target.c_str(), backup.c_str()) != 0)
            fail(target, "cannot remove the earlier output", errno);
        steps_.push_back({name, true, true, true});
    }
    void write_manifest(const Manifest& manifest) {
        const fs::path temp = staging_ / ".manifest.tmp";
        {
            std::ofstream out(temp);
            out << to_json(manifest).dump(2) << "\n";
            out.close();
            if (!out) fail(temp, "cannot write the output manifest", errno ? errno : EIO);
        }
        const fs::path target = out_dir_ / kManifest;
        maybe_inject_fault(++renames_, target);
        if (::rename(temp.c_str(), target.c_str()) != 0)
            fail(target, "cannot write the output manifest", errno);
    }
    void rollback() noexcept {
        for (auto it = steps_.rbegin(); it != steps_.rend(); ++it) {
            const fs::path target = out_dir_ / it->name;
            const fs::path backup = staging_ / kBackup / it->name;
            if (it->removed || (it->done && it->had_old)) {
                ::rename(backup.c_str(), target.c_str());
            } else if (it->done) {
                ::unlink(target.c_str());
            }
        }
        steps_.clear();
    }

private:
    struct Step {
        std::string name;
        bool had_old;
        bool done;
        bool removed = false;
    };
    fs::path out_dir_;
    fs::path staging_;
    std::vector<Step> steps_;
    int renames_ = 0;
};

void remove_empty_made_dirs(const fs::path& out_dir, Manifest* manifest,
                            const std::vector<std::string>& keep_for) {
    Names kept;
    // Deepest first, so a parent can go after its child.
    Names dirs = manifest->made_dirs;
    std::sort(dirs.begin(), dirs.end(), [](const auto& a, const auto& b) { return a > b; });
    for (const auto& dir : dirs) {
        bool used = false;
        for (const auto& name : keep_for) used = used || name.rfind(dir + "/", 0) == 0;
        std::error_code ec;
        if (!used && fs::is_directory(out_dir / dir, ec) && fs::is_empty(out_dir / dir, ec) &&
            ::rmdir((out_dir / dir).c_str()) == 0) {
            continue;
        }
        if (fs::is_directory(out_dir / dir, ec)) kept.push_back(dir);
    }
    std::sort(kept.begin(), kept.end());
    kept.erase(std::unique(kept.begin(), kept.end()), kept.end());
    manifest->made_dirs = kept;
}

// Folders this publication made, when a rollback left them empty.
void remove_new_dirs(const fs::path& out_dir, const Names& made_now) {
    Names dirs = made_now;
    std::sort(dirs.begin(), dirs.end(), [](const auto& a, const auto& b) { return a > b; });
    for (const auto& dir : dirs) ::rmdir((out_dir / dir).c_str());
}

// Finishes the publication a dead run had journalled, or drops its staging folder.
void recover(const fs::path& out_dir, const fs::path& staging) {
    if (auto journal = read_json(staging / kJournal)) {
        Manifest next;
        next.files = names_of(*journal, "files");
        next.debug_files = names_of(*journal, "debug_files");
        next.made_dirs = names_of(*journal, "made_dirs");
        std::error_code ec;
        for (const auto& name : names_of(*journal, "moves")) {
            if (!fs::is_regular_file(staging / name, ec)) continue;
            make_parents(out_dir, name, &next);
            fs::rename(staging / name, out_dir / name, ec);
        }
        for (const auto& name : names_of(*journal, "stale")) fs::remove(out_dir / name, ec);
        std::ofstream(out_dir / kManifest) << to_json(next).dump(2) << "\n";
        log::warn(log::str(out_dir.string(),
                           ": finished the set of outputs of an interrupted run (",
                           staging.filename().string(), ")"));
    }
    remove_tree_now(staging.string());
}

void recover_dead_runs(const fs::path& out_dir) {
    std::error_code ec;
    std::vector<fs::path> dead;
    for (const auto& entry : fs::directory_iterator(out_dir, ec)) {
        const std::string name = entry.path().filename().string();
        if (name.rfind(kStagingPrefix, 0) != 0) continue;
        const long pid = std::atol(name.c_str() + std::strlen(kStagingPrefix));
        if (process_is_gone(pid)) dead.push_back(entry.path());
    }
    for (const auto& staging : dead) {
        try {
            recover(out_dir, staging);
        } catch (const std::exception& e) {
            log::warn(
                log::str(staging.string(), ": cannot clean up after an earlier run: ", e.what()));
        }
    }
}

}  // namespace

struct OutputSet::Guard {
    explicit Guard(const std::string& path) : on_signal(path) {}
    RemoveOnSignal on_signal;
};

const char* OutputSet::manifest_name() { return kManifest; }
const char* OutputSet::journal_name() { return kJournal; }

OutputSet::OutputSet(const std::string& out_dir, bool debug) : out_dir_(out_dir) {
    std::error_code ec;
    fs::create_directories(out_dir, ec);
    if (ec || !fs::is_directory(out_dir)) {
        throw OutputError("plan", out_dir, "",
                          "cannot create the output folder" + (ec ? ": " + ec.message() : ""));
    }
    {
        FolderLock lock(out_dir);
        recover_dead_runs(out_dir);
    }
    static std::atomic<int> counter{0};
    staging_ = (fs::path(out_dir) /
                (kStagingPrefix + std::to_string(::getpid()) + "-" + std::to_string(++counter)))
                   .string();
    guard_ = std::make_unique<Guard>(staging_);
    if (!fs::create_directory(staging_, ec) || ec) {
        throw OutputError(
            "plan", out_dir, "",
            "cannot write into the output folder" + (ec ? ": " + ec.message() : std::string()));
    }
    if (debug) {
        debug_dir_ = staging_ + "/debug";
        fs::create_directory(debug_dir_, ec);
        if (ec) throw OutputError("plan", debug_dir_, "", "cannot create: " + ec.message());
    }
}

OutputSet::~OutputSet() {
    remove_tree_now(staging_);
    guard_.reset();
}

void OutputSet::publish() { publish_groups(true); }

void OutputSet::publish_debug_only() {
    if (!debug_dir_.empty()) publish_groups(false);
}

void OutputSet::publish_groups(bool plan_group) {
    if (published_) return;
    const fs::path out_dir(out_dir_), staging(staging_);
    FolderLock lock(out_dir);
    const Manifest old = read_manifest(out_dir);
    Names staged;
    list_files(staging, staging, &staged);
    Manifest next = old;
    next.debug_files.clear();
    Names plan_files;
    for (const auto& name : staged) {
        (name.rfind("debug/", 0) == 0 ? next.debug_files : plan_files).push_back(name);
    }
    if (plan_group) next.files = plan_files;
    Names stale = minus(old.debug_files, next.debug_files);
    if (plan_group) {
        for (const auto& name : minus(old.files, next.files)) stale.push_back(name);
    }
    // Debug files first, plan.json last: its date and presence come with a complete set.
    Names moves = next.debug_files;
    Names top = plan_group ? next.files : Names{};
    std::sort(top.begin(), top.end(), [](const std::string& a, const std::string& b) {
        return std::make_pair(a == "plan.json", a) < std::make_pair(b == "plan.json", b);
    });
    moves.insert(moves.end(), top.begin(), top.end());

    DeferSignals defer;
    Transaction transaction(out_dir, staging);
    try {
        for (const auto& name : moves) make_parents(out_dir, name, &next);
        json journal = to_json(next);
        journal["moves"] = moves;
        journal["stale"] = stale;
        std::ofstream out(staging / kJournal);
        out << journal.dump() << "\n";
        out.close();
        if (!out) fail(staging / kJournal, "cannot write the publication journal", EIO);
        for (const auto& name : moves) transaction.replace(name);
        for (const auto& name : stale) transaction.remove(name);
        Names listed = next.files;
        listed.insert(listed.end(), next.debug_files.begin(), next.debug_files.end());
        remove_empty_made_dirs(out_dir, &next, listed);
        transaction.write_manifest(next);
    } catch (...) {
        transaction.rollback();
        remove_new_dirs(out_dir, minus(next.made_dirs, old.made_dirs));
        std::error_code ec;
        fs::remove(staging / kJournal, ec);
        throw;
    }
    std::error_code ec;
    fs::remove(staging / kJournal, ec);
    published_ = true;
}

}  // namespace floorscan::plan
