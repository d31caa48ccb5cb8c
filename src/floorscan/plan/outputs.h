#pragma once

#include <memory>
#include <string>
#include <vector>

namespace floorscan::plan {

// The files one `floorscan plan` run writes into OUTDIR, replaced as one set.
//
// Everything is written into a staging folder OUTDIR/.plan-staging-PID first (removed on every
// exit path: errors, SIGINT/SIGTERM/SIGHUP/SIGQUIT; staging folders of dead processes are
// cleaned by the next run). publish() then, holding an flock on OUTDIR and with those signals
// deferred, writes a journal into the staging folder, moves every staged file over its target
// (plan.json last; the old file is kept as a hard link in the staging folder), moves the outputs
// of the previous set that this run did not write (listed in OUTDIR/.floorscan-outputs.json, the
// manifest) out of the way, and writes the new manifest. A failed rename rolls every step back,
// so the folder holds the whole old set; a SIGKILL between the journal and the manifest leaves
// the journal, and the next run into OUTDIR finishes that set before it starts.
//
// Files not in a manifest are never touched, unless this run writes a file of the same name;
// folders are removed only when the manifest says floorscan made them and they are empty. The
// debug files are a set of their own: a failed run publishes only them and keeps the last plan.
class OutputSet {
public:
    // Creates OUTDIR when needed, finishes or removes what dead runs left, makes the staging
    // folder (and its debug/ folder when `debug`). Throws OutputError naming the folder.
    OutputSet(const std::string& out_dir, bool debug);
    ~OutputSet();
    OutputSet(const OutputSet&) = delete;
    OutputSet& operator=(const OutputSet&) = delete;

    const std::string& staging() const { return staging_; }
    // Where the debug files go; empty without debug.
    const std::string& debug_dir() const { return debug_dir_; }
    // Publishes everything staged (and removes the previous set's other outputs).
    void publish();
    // A run that made no plan: publishes only the staged debug files, in place of the earlier
    // debug files; the earlier plan outputs stay. Does nothing without debug.
    void publish_debug_only();

    // Names of the manifest and the journal (for tests and docs).
    static const char* manifest_name();
    static const char* journal_name();

private:
    struct Guard;
    void publish_groups(bool plan_group);

    std::string out_dir_;
    std::string staging_;
    std::string debug_dir_;
    bool published_ = false;
    std::unique_ptr<Guard> guard_;
};

}  // namespace floorscan::plan
