#include "tests/app/cli/cli_test_helpers.h"

#include <gtest/gtest.h>

namespace pomeseg::test {
namespace {

TEST(CliUsage, HelpListsTheCommands) {
  const ProcessResult r = runCli({"--help"});
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find("info"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("pomeseg-cli"), std::string::npos) << r.out;
}

TEST(CliUsage, SubcommandHelp) {
  const ProcessResult r = runCli({"info", "--help"});
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find("--json"), std::string::npos) << r.out;
}

TEST(CliUsage, Version) {
  const ProcessResult r = runCli({"--version"});
  EXPECT_EQ(r.exitCode, 0);
  EXPECT_NE(r.out.find("pomeseg-cli "), std::string::npos) << r.out;
}

TEST(CliUsage, NoCommand) {
  expectCliError({}, {"subcommand", "--help"});
}

TEST(CliUsage, UnknownCommand) {
  expectCliError({"frobnicate"}, {"unknown command 'frobnicate'"});
}

TEST(CliUsage, MissingArgument) {
  expectCliError({"info"}, {"FILE", "required"});
}

TEST(CliUsage, UnknownOption) {
  expectCliError({"info", "--bogus", "x.pcd"}, {"--bogus"});
}

TEST(CliUsage, BadOptionValue) {
  expectCliError({"info", "--max-points", "many", "x.pcd"}, {"many"});
}

}  // namespace
}  // namespace pomeseg::test
