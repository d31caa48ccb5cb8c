#include "floorscan/plan/outputs.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "floorscan/core/error.h"
#include "support/test_support.h"

namespace floorscan::plan {
namespace {

namespace fs = std::filesystem;
using Files = std::map<std::string, std::string>;  // relative name -> content

// Stages `files` into a fresh OutputSet and publishes them.
void run_set(const std::string& out, const Files& files, bool debug = false) {
    OutputSet set(out, debug);
    for (const auto& [name, content] : files) {
        fs::create_directories((fs::path(set.staging()) / name).parent_path());
        std::ofstream(fs::path(set.staging()) / name) << content;
    }
    set.publish();
}

// Every regular file under `dir` except the manifest, with its content.
Files listing(const std::string& dir) {
    Files out;
    for (const auto& e : fs::recursive_directory_iterator(dir)) {
        if (!e.is_regular_file()) continue;
        const std::string name = fs::relative(e.path(), dir).string();
        if (name == OutputSet::manifest_name()) continue;
        out[name] = testing::read_text(e.path().string());
    }
    return out;
}

bool staging_left(const std::string& dir) {
    for (const auto& e : fs::directory_iterator(dir)) {
        if (e.path().filename().string().rfind(".plan-staging-", 0) == 0) return true;
    }
    return false;
}

const Files kOld = {{"plan.json", "old json"},
                    {"plan.svg", "old svg"},
                    {"plan.png", "old png"},
                    {"plan.dxf", "old dxf"},
                    {"options.json", "old options"}};
const Files kNew = {
    {"plan.json", "new json"}, {"plan.dxf", "new dxf"}, {"options.json", "new options"}};

TEST(OutputSet, ASmallerSetRemovesTheStaleOutputsButNotTheUsersFiles) {
    const std::string out = testing::temp_dir("sets");
    std::ofstream(out + "/notes.txt") << "mine";
    run_set(out, kOld);
    run_set(out, kNew);
    Files expected = kNew;
    expected["notes.txt"] = "mine";
    EXPECT_EQ(listing(out), expected);
    EXPECT_FALSE(staging_left(out));
}

TEST(OutputSet, AFolderWithoutManifestTreatsTheKnownNamesAsTheEarlierSet) {
    const std::string out = testing::temp_dir("legacy");
    for (const auto& [name, content] : kOld) std::ofstream(out + "/" + name) << content;
    std::ofstream(out + "/other.png") << "not ours";
    run_set(out, kNew);
    Files expected = kNew;
    expected["other.png"] = "not ours";
    EXPECT_EQ(listing(out), expected);
}

TEST(OutputSet, DebugFilesNeverCostTheUsersDebugFolder) {
    const std::string out = testing::temp_dir("debug");
    fs::create_directories(out + "/debug");
    std::ofstream(out + "/debug/mine.txt") << "user data";
    Files with_debug = kNew;
    with_debug["debug/level1_rooms.png"] = "rooms";
    run_set(out, with_debug, true);
    EXPECT_EQ(testing::read_text(out + "/debug/mine.txt"), "user data");
    EXPECT_EQ(testing::read_text(out + "/debug/level1_rooms.png"), "rooms");
    run_set(out, kNew);  // no debug: its own debug files go, the folder and mine.txt stay
    EXPECT_EQ(testing::read_text(out + "/debug/mine.txt"), "user data");
    EXPECT_FALSE(fs::exists(out + "/debug/level1_rooms.png"));

    // A debug/ folder floorscan made goes when it is empty again.
    const std::string fresh = testing::temp_dir("made");
    run_set(fresh, with_debug, true);
    run_set(fresh, kNew);
    EXPECT_FALSE(fs::exists(fresh + "/debug"));
}

TEST(OutputSet, AFailedRunPublishesOnlyItsDebugFiles) {
    const std::string out = testing::temp_dir("failed");
    run_set(out, kOld);
    {
        OutputSet set(out, true);
        std::ofstream(set.debug_dir() + "/level1_free.png") << "why";
        std::ofstream(set.staging() + "/plan.json") << "must not appear";
        set.publish_debug_only();
    }
    Files expected = kOld;
    expected["debug/level1_free.png"] = "why";
    EXPECT_EQ(listing(out), expected);
}

TEST(OutputSet, AnAbandonedSetLeavesNothing) {
    const std::string out = testing::temp_dir("abandoned");
    run_set(out, kOld);
    {
        OutputSet set(out, true);
        std::ofstream(set.staging() + "/plan.json") << "never published";
    }
    EXPECT_EQ(listing(out), kOld);
    EXPECT_FALSE(staging_left(out));
}

// The set is replaced with a failure injected at each of its renames in turn (3 moves, 2 stale
// outputs moved away, the manifest): every time the folder holds the whole old set.
TEST(OutputSet, AFailureAtAnyRenameLeavesTheWholeOldSet) {
    for (int k = 1; k <= 6; ++k) {
        const std::string out = testing::temp_dir("fault" + std::to_string(k));
        run_set(out, kOld);
        const std::string manifest = testing::read_text(out + "/" + OutputSet::manifest_name());
        ::setenv("FLOORSCAN_TEST_RENAME_FAULT", std::to_string(k).c_str(), 1);
        EXPECT_THROW(run_set(out, kNew), OutputError) << k;
        ::unsetenv("FLOORSCAN_TEST_RENAME_FAULT");
        EXPECT_EQ(listing(out), kOld) << "fault at rename " << k;
        EXPECT_EQ(testing::read_text(out + "/" + OutputSet::manifest_name()), manifest) << k;
        EXPECT_FALSE(staging_left(out)) << k;
    }
}

// The same with the process killed there. SIGTERM is held until the set is complete: the whole
// new set, no staging folder. SIGKILL cannot be held: the journal lets the next run into the
// folder finish the set first, so it then holds the whole new set.
TEST(OutputSet, AKillAtAnyRenameEndsWithOneWholeSet) {
    for (const char* mode : {"term", "kill"}) {
        for (int k = 1; k <= 6; ++k) {
            const std::string out = testing::temp_dir(std::string(mode) + std::to_string(k));
            run_set(out, kOld);
            const pid_t pid = ::fork();
            if (pid == 0) {
                ::setenv("FLOORSCAN_TEST_RENAME_FAULT", (std::to_string(k) + ":" + mode).c_str(),
                         1);
                try {
                    run_set(out, kNew);
                } catch (...) {
                    ::_exit(2);
                }
                ::_exit(0);
            }
            int status = 0;
            ::waitpid(pid, &status, 0);
            ASSERT_TRUE(WIFSIGNALED(status)) << mode << " " << k;
            if (std::string(mode) == "term") {
                EXPECT_FALSE(staging_left(out)) << k;
                EXPECT_EQ(listing(out), kNew) << "SIGTERM at rename " << k;
                continue;
            }
            { OutputSet next(out, false); }  // the next run's start finishes the set
            EXPECT_FALSE(staging_left(out)) << k;
            EXPECT_EQ(listing(out), kNew) << "SIGKILL at rename " << k;
        }
    }
}

TEST(OutputSet, StagingFoldersOfDeadRunsAreRemoved) {
    const std::string out = testing::temp_dir("stale");
    run_set(out, kOld);
    const pid_t pid = ::fork();
    if (pid == 0) ::_exit(0);
    ::waitpid(pid, nullptr, 0);
    const std::string dead = out + "/.plan-staging-" + std::to_string(pid);
    fs::create_directories(dead + "/debug");
    std::ofstream(dead + "/plan.json") << "half";
    const std::string alive = out + "/.plan-staging-" + std::to_string(::getppid());
    fs::create_directories(alive);
    { OutputSet next(out, false); }
    EXPECT_FALSE(fs::exists(dead));
    EXPECT_TRUE(fs::exists(alive));  // a live process's folder is not ours to remove
    EXPECT_EQ(testing::read_text(out + "/plan.json"), "old json");
    fs::remove_all(alive);
}

TEST(OutputSet, AnOutputFolderThatCannotBeMadeIsAnOutputError) {
    const std::string dir = testing::temp_dir("file");
    std::ofstream(dir + "/a-file") << "x";
    EXPECT_THROW(OutputSet(dir + "/a-file", false), OutputError);
    EXPECT_THROW(OutputSet(dir + "/a-file/below", false), OutputError);
}

}  // namespace
}  // namespace floorscan::plan
