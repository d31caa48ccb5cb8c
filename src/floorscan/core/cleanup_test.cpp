#include "floorscan/core/cleanup.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>

#include "floorscan/core/error.h"
#include "support/test_support.h"

namespace floorscan {
namespace {

namespace fs = std::filesystem;

void make_tree(const fs::path& dir) {
    fs::create_directories(dir / "debug" / "deeper");
    std::ofstream(dir / "a.txt") << "a";
    std::ofstream(dir / "debug" / "b.png") << "b";
    std::ofstream(dir / "debug" / "deeper" / "c.ply") << "c";
}

// Runs `body` in a child process and returns its wait status.
template <typename F>
int in_child(F&& body) {
    const pid_t pid = ::fork();
    if (pid == 0) {
        body();
        ::_exit(0);
    }
    int status = 0;
    ::waitpid(pid, &status, 0);
    return status;
}

TEST(RemoveOnSignal, SigtermRemovesTheFolderAndEndsBySigterm) {
    for (int sig : {SIGTERM, SIGINT}) {
        const fs::path dir = fs::path(testing::temp_dir("term")) / "staging";
        make_tree(dir);
        const int status = in_child([&] {
            RemoveOnSignal guard(dir.string());
            std::raise(sig);
            ::_exit(3);  // not reached: the signal ends the process
        });
        ASSERT_TRUE(WIFSIGNALED(status)) << sig;
        EXPECT_EQ(WTERMSIG(status), sig);
        EXPECT_FALSE(fs::exists(dir)) << sig;
    }
}

TEST(RemoveOnSignal, UnregisteredPathsStay) {
    const fs::path dir = fs::path(testing::temp_dir("kept")) / "staging";
    make_tree(dir);
    const int status = in_child([&] {
        { RemoveOnSignal guard(dir.string()); }
        std::raise(SIGTERM);
    });
    EXPECT_TRUE(WIFSIGNALED(status));
    EXPECT_TRUE(fs::exists(dir / "debug" / "deeper" / "c.ply"));
}

TEST(DeferSignals, ASignalWaitsForTheEndOfTheSection) {
    const fs::path dir = fs::path(testing::temp_dir("defer"));
    const fs::path staging = dir / "staging";
    make_tree(staging);
    const int status = in_child([&] {
        RemoveOnSignal guard(staging.string());
        {
            DeferSignals defer;
            std::raise(SIGTERM);
            std::ofstream(dir / "finished") << "the section ran to its end";
        }
        std::ofstream(dir / "after") << "not reached";
    });
    ASSERT_TRUE(WIFSIGNALED(status));
    EXPECT_EQ(WTERMSIG(status), SIGTERM);
    EXPECT_TRUE(fs::exists(dir / "finished"));
    EXPECT_FALSE(fs::exists(dir / "after"));
    EXPECT_FALSE(fs::exists(staging));
}

TEST(RemoveTree, RemovesNestedFoldersAndReportsIt) {
    const fs::path dir = fs::path(testing::temp_dir("tree")) / "x";
    make_tree(dir);
    EXPECT_TRUE(remove_tree_now(dir.string()));
    EXPECT_FALSE(fs::exists(dir));
    EXPECT_TRUE(remove_tree_now(dir.string()));  // nothing there: nothing left
}

TEST(ProcessIsGone, OwnPidLivesAndAReapedChildIsGone) {
    EXPECT_FALSE(process_is_gone(::getpid()));
    const pid_t pid = ::fork();
    if (pid == 0) ::_exit(0);
    ::waitpid(pid, nullptr, 0);
    EXPECT_TRUE(process_is_gone(pid));
    EXPECT_FALSE(process_is_gone(0));
}

TEST(Printable, EscapesControlBytesAndInvalidUtf8ButKeepsText) {
    EXPECT_EQ(printable("plain text, 2.5 m\xC2\xB2"), "plain text, 2.5 m\xC2\xB2");
    EXPECT_EQ(printable(std::string("a\x01\x1B[31m\n\xFF", 9)), "a\\x01\\x1B[31m\\x0A\\xFF");
    const Error e("depth", "f.csv", "line 3", std::string("not a number: \"\x89PNG\x0D\x0A\"", 22));
    EXPECT_EQ(std::string(e.what()), "depth: f.csv: line 3: not a number: \"\\x89PNG\\x0D\\x0A\"");
}

}  // namespace
}  // namespace floorscan
