#include <gtest/gtest.h>

#include "support/test_support.h"

namespace floorscan::testing {
namespace {

TEST(Cli, VersionAndHelp) {
    auto version = run_floorscan("--version");
    EXPECT_EQ(version.exit_code, 0);
    EXPECT_NE(version.output.find("floorscan 0."), std::string::npos);
    auto help = run_floorscan("--help");
    EXPECT_EQ(help.exit_code, 0);
    for (const char* sub : {"plan", "sensor", "simulate", "eval", "info"}) {
        EXPECT_NE(help.output.find(sub), std::string::npos) << sub;
    }
}

TEST(Cli, UsageErrorsExitTwo) {
    EXPECT_EQ(run_floorscan("").exit_code, 2);
    EXPECT_EQ(run_floorscan("no-such-command").exit_code, 2);
    EXPECT_EQ(run_floorscan("--threads -3 info x").exit_code, 2);
}

}  // namespace
}  // namespace floorscan::testing
