// Test fixtures shared by every suite: where the shared models are, a macro that skips a test
// with a clear message when they are absent, and a helper to run the CLI.
#pragma once

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

namespace globe::test {

/// ../shared/models relative to the repository (may be absent on a user's machine).
std::filesystem::path shared_models_dir();
/// data/ of the repository (always present).
std::filesystem::path data_dir();
/// A fresh, empty temporary directory unique to the calling test.
std::filesystem::path temp_dir();

struct CommandResult {
  int exit_code = 0;
  std::string out;  ///< stdout
  std::string err;  ///< stderr
};
/// Runs the built `globe` CLI with `args` (a shell-quoted string) and captures its output.
CommandResult run_cli(const std::string& args);

}  // namespace globe::test

/// Skips the current test when ../shared/models is not there.
#define GLOBE_REQUIRE_SHARED_MODELS()                                                      \
  do {                                                                                     \
    if (!std::filesystem::exists(::globe::test::shared_models_dir() / "manifest.json"))    \
      GTEST_SKIP() << "../shared/models not found (" << ::globe::test::shared_models_dir() \
                   << "); skipping the test on real models";                               \
  } while (0)
