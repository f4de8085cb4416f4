// `globe batch (DIR | MANIFEST) -o OUT [...]`: many meshes on a Dask cluster. The runner is the
// Python package's globe.batch (Dask is Python; see docs/batch.md), so this command only hands
// its arguments over: it execs python3 -m globe batch ARGS with the package found next to this
// executable (build tree: bin/../python; install: bin/../lib/python3.X/dist-packages) put first
// on PYTHONPATH. GLOBE_PYTHON names another interpreter.
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

#include "cli_common.h"
#include "globe/core/error.h"

namespace globe::cli {

namespace {

namespace fs = std::filesystem;

// Folders that hold the globe package for this executable, nearest first.
std::vector<fs::path> package_candidates() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return {};
  const fs::path prefix = exe.parent_path().parent_path();
  std::vector<fs::path> dirs{prefix / "python"};
  const fs::path lib = prefix / "lib";
  if (fs::is_directory(lib, ec))
    for (const auto& entry : fs::directory_iterator(lib, ec)) {
      const std::string name = entry.path().filename().string();
      if (name.rfind("python3", 0) != 0) continue;
      dirs.push_back(entry.path() / "dist-packages");
      dirs.push_back(entry.path() / "site-packages");
    }
  std::vector<fs::path> found;
  for (const auto& d : dirs)
    if (fs::is_regular_file(d / "globe" / "batch.py", ec)) found.push_back(d);
  return found;
}

std::string interpreter() {
  if (const char* p = std::getenv("GLOBE_PYTHON"); p && *p) return p;
  // Debian's python3 is the one with python3-distributed; a pyenv python3 on PATH has no Dask.
  std::error_code ec;
  if (fs::exists("/usr/bin/python3", ec)) return "/usr/bin/python3";
  return "python3";
}

[[noreturn]] void hand_over(const std::vector<std::string>& args) {
  const auto found = package_candidates();
  if (!found.empty()) {
    std::string path = found.front().string();
    if (const char* old = std::getenv("PYTHONPATH"); old && *old) path += std::string(":") + old;
    ::setenv("PYTHONPATH", path.c_str(), 1);
  }
  const std::string python = interpreter();
  std::vector<std::string> argv{python, "-m", "globe", "batch"};
  argv.insert(argv.end(), args.begin(), args.end());
  std::vector<char*> cargv;
  for (auto& a : argv) cargv.push_back(a.data());
  cargv.push_back(nullptr);
  ::execvp(python.c_str(), cargv.data());
  throw_invalid_input("cannot run " + python + " for `globe batch` (" + std::strerror(errno) +
                      "); install python3 with python3-distributed and python3-tqdm, or set "
                      "GLOBE_PYTHON to an interpreter that has them");
}

}  // namespace

void register_batch_command(CLI::App& app) {
  auto* sub = app.add_subcommand(
      "batch",
      "Remesh every mesh of a folder or manifest on a Dask cluster, resumably (runs python3 -m "
      "globe batch; `globe batch --help` lists its options)");
  // Every argument, --help included, belongs to the Python runner.
  sub->prefix_command();
  sub->set_help_flag();
  sub->callback([sub] { hand_over(sub->remaining()); });
}

}  // namespace globe::cli
