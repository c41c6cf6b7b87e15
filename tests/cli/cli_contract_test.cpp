// The command-line contract (DESIGN.md): names, exit codes, error format.
#include <gtest/gtest.h>

#include "support/test_support.hpp"

namespace stereoguide::testing {
namespace {

TEST(CliContract, VersionPrintsNameAndExitsZero) {
  const auto r = run_cli({"--version"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("stereoguide"), std::string::npos);
}

TEST(CliContract, NoSubcommandIsAUsageError) {
  const auto r = run_cli({});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err.rfind("error: ", 0), 0u) << r.err;
}

TEST(CliContract, UnknownSubcommandIsAUsageError) {
  const auto r = run_cli({"frobnicate"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("error: "), std::string::npos);
}

TEST(CliContract, EverySubcommandOfTheContractHasHelp) {
  for (const char* name : {"rig", "calibrate", "calibrate-arm", "ground", "stairs", "obstacles",
                           "ball", "sim", "demo"}) {
    const auto r = run_cli({name, "--help"});
    EXPECT_EQ(r.exit_code, 0) << name << ": " << r.err;
    EXPECT_FALSE(r.out.empty()) << name;
  }
}

}  // namespace
}  // namespace stereoguide::testing
