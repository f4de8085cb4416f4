#include <gtest/gtest.h>

#include "support/fixtures.h"

namespace globe {
namespace {

TEST(Cli, VersionAndUnknownSubcommand) {
  auto version = test::run_cli("--version");
  EXPECT_EQ(version.exit_code, 0);
  EXPECT_NE(version.out.find("globe"), std::string::npos);
  auto bad = test::run_cli("no-such-command");
  EXPECT_NE(bad.exit_code, 0);
}

}  // namespace
}  // namespace globe
