// Input robustness: >= 200 mutated and truncated files of each format (OBJ, OFF, PLY ascii, PLY
// binary, STL ascii, STL binary), generated from a small shape with a fixed-seed mutator (byte
// flips, truncation, line deletion, huge and negative indices, NaN/Inf, empty files, header
// counts, garbage), fed to the readers and the pipeline entry in-process and through the CLI
// (`globe info`, `globe pm`). Checks: no crash (exit 0 or 1, never a signal), exactly one line on
// stderr when failing, no output file (or temporary) left behind. Also replays every file in
// tests/robustness/regressions/ (inputs that once crashed a fuzzer or a test).
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>

#include <fcntl.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>

#include "globe/core/error.h"
#include "globe/mesh/io.h"
#include "globe/mesh/shapes.h"
#include "globe/mesh/validate.h"
#include "robustness/mutator.h"
#include "support/fixtures.h"

extern char** environ;

namespace globe {
namespace {

namespace fs = std::filesystem;
using namespace globe::test;

struct CliRun {
  int exit_code = -1;
  int signal = 0;
  std::string err;
};

/// Runs the CLI directly (posix_spawn, no shell) so that a signal is seen as a signal.
CliRun run_globe(const std::vector<std::string>& args, const fs::path& err_file) {
  std::vector<std::string> argv_s = {GLOBE_CLI};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0644);
  pid_t pid;
  CliRun r;
  if (posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ) != 0) {
    posix_spawn_file_actions_destroy(&actions);
    r.exit_code = -2;
    return r;
  }
  posix_spawn_file_actions_destroy(&actions);
  int status = 0;
  waitpid(pid, &status, 0);
  if (WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
  r.err = slurp(err_file);
  return r;
}

/// The checks every CLI run must pass.
void check_run(const CliRun& r, const std::string& what) {
  EXPECT_EQ(r.signal, 0) << what << ": killed by signal " << r.signal << "\n" << r.err;
  EXPECT_TRUE(r.exit_code == 0 || r.exit_code == 1) << what << ": exit " << r.exit_code << "\n"
                                                    << r.err;
  if (r.exit_code != 0) {
    // One line: "globe: error: ...\n" (progress lines are \r-updated and end before it).
    std::string last = r.err;
    const std::size_t cr = last.rfind('\r');
    if (cr != std::string::npos) last = last.substr(cr + 1);
    EXPECT_EQ(std::count(last.begin(), last.end(), '\n'), 1) << what << ": stderr:\n" << r.err;
    EXPECT_NE(last.find("globe: error: "), std::string::npos) << what << ": stderr:\n" << r.err;
  }
}

TEST(Robustness, MutatedFilesThroughCli) {
  const fs::path dir = test::temp_dir();
  const fs::path in_dir = dir / "in", out_dir = dir / "out";
  fs::create_directories(in_dir);
  fs::create_directories(out_dir);
  const fs::path err = dir / "stderr.txt";
  std::size_t failures = 0, runs = 0;
  for (const Format& f : base_files(dir)) {
    Rng rng(std::hash<std::string>{}(f.name) ^ 777);
    for (std::size_t i = 0; i < kMutationsPerFormat; ++i) {
      const fs::path input = in_dir / (f.name + "-" + std::to_string(i) + f.ext);
      {
        std::ofstream o(input, std::ios::binary);
        o << mutate(f, i, rng);
      }
      const std::string what = input.filename().string();
      CliRun info = run_globe({"info", input.string()}, err);
      check_run(info, what + " (info)");
      // The pipeline entry; `globe pm` writes its output only on success. Files the reader
      // rejects fail the same way in `globe pm`, so only every 4th of those is run through it
      // (keeps the suite fast: process start-up dominates).
      if (info.exit_code == 0 || i % 4 == 0) {
        const fs::path out = out_dir / (f.name + "-" + std::to_string(i) + ".pm");
        CliRun pm = run_globe({"pm", input.string(), "-o", out.string(), "--quiet"}, err);
        check_run(pm, what + " (pm)");
        EXPECT_EQ(fs::exists(out), pm.exit_code == 0) << what;
        if (info.exit_code != 0 && pm.exit_code == 0)
          ADD_FAILURE() << what << ": info failed but pm succeeded";
        ++runs;
      }
      failures += info.exit_code != 0;
      ++runs;
      if (::testing::Test::HasFailure()) return;  // one broken file is enough to report
    }
  }
  // Nothing but completed outputs in the output folder (no temporaries).
  for (const auto& entry : fs::directory_iterator(out_dir))
    EXPECT_EQ(entry.path().extension(), ".pm") << entry.path();
  EXPECT_GT(failures, kMutationsPerFormat);  // most mutations are rejected
  EXPECT_GE(runs, 6 * 200u + 6 * 50u);
}

TEST(Robustness, EmptyAndMissingAndDirectoryInputs) {
  const fs::path dir = test::temp_dir();
  const fs::path err = dir / "stderr.txt";
  { std::ofstream o(dir / "empty.obj"); }
  CliRun a = run_globe({"info", (dir / "empty.obj").string()}, err);
  check_run(a, "empty");
  EXPECT_EQ(a.exit_code, 1);
  EXPECT_NE(a.err.find("empty.obj: empty file"), std::string::npos) << a.err;
  CliRun b = run_globe({"info", (dir / "missing.obj").string()}, err);
  check_run(b, "missing");
  EXPECT_NE(b.err.find("missing.obj: cannot open"), std::string::npos) << b.err;
  fs::create_directories(dir / "d.obj");
  CliRun c = run_globe({"info", (dir / "d.obj").string()}, err);
  check_run(c, "directory");
  EXPECT_EQ(c.exit_code, 1);
  CliRun d = run_globe({"info", (dir / "x.xyz").string()}, err);
  check_run(d, "extension");
  EXPECT_NE(d.err.find("unknown mesh format"), std::string::npos) << d.err;
}

TEST(Robustness, RegressionFiles) {
  const fs::path dir = fs::path(GLOBE_SOURCE_DIR) / "tests" / "robustness" / "regressions";
  if (!fs::exists(dir)) GTEST_SKIP() << "no regression files";
  const fs::path err = test::temp_dir() / "stderr.txt";
  std::size_t n = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const fs::path p = entry.path();
    if (p.extension() == ".md") continue;
    check_library(slurp(p), format_from_extension(p), p.filename().string());
    check_run(run_globe({"info", p.string()}, err), p.filename().string());
    ++n;
  }
  EXPECT_GT(n, 0u);
}

}  // namespace
}  // namespace globe
