#include "cli_common.h"

#include "globe/core/error.h"

#include <unistd.h>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <mutex>

namespace globe::cli {

void add_common_flags(CLI::App* sub, CommonFlags& flags) {
  sub->add_flag("--json", flags.json, "Print a machine-readable JSON report on stdout");
  sub->add_flag("-q,--quiet", flags.quiet, "No progress output on stderr");
}

void add_mesh_format_flag(CLI::App* sub, std::string& format, const std::string& help) {
  sub->add_option("--format", format, help)->type_name("ply|obj|off|stl|glb");
}

MeshFormat mesh_format_flag(const std::string& value) {
  if (value.empty()) return MeshFormat::Auto;
  try {
    return parse_mesh_format(value);
  } catch (const Error& e) {
    throw Error(e.kind(), std::string("--format: ") + e.what());
  }
}

MeshFormat folder_format(const std::string& value) {
  const MeshFormat f = mesh_format_flag(value);
  return f == MeshFormat::Auto ? MeshFormat::Obj : f;
}

namespace {

struct ProgressState {
  using Clock = std::chrono::steady_clock;
  Clock::time_point start = Clock::now();
  Clock::time_point stage_start = Clock::now();
  Clock::time_point last_print{};
  std::string stage;
  bool tty = ::isatty(2) != 0;
  bool line_open = false;
  std::mutex mutex;

  ~ProgressState() {
    if (line_open) std::fputc('\n', stderr);
  }
};

}  // namespace

Progress make_progress_printer(bool quiet) {
  if (quiet) return {};
  auto state = std::make_shared<ProgressState>();
  return [state](std::string_view stage, double fraction) {
    std::lock_guard lock(state->mutex);
    auto now = ProgressState::Clock::now();
    bool new_stage = stage != state->stage;
    if (new_stage) {
      if (state->line_open) std::fputc('\n', stderr);
      state->line_open = false;
      state->stage = std::string(stage);
      state->stage_start = now;
    }
    double since_print = std::chrono::duration<double>(now - state->last_print).count();
    // On a terminal redraw often; in a log print a line at most every 2 s.
    double min_interval = state->tty ? 0.1 : 2.0;
    if (!new_stage && fraction < 1.0 && since_print < min_interval) return true;
    state->last_print = now;
    double elapsed = std::chrono::duration<double>(now - state->stage_start).count();
    double eta = fraction > 1e-3 ? elapsed * (1.0 - fraction) / fraction : 0.0;
    if (state->tty) {
      std::fprintf(stderr, "\r%-24s %5.1f%%  elapsed %6.1fs  ETA %6.1fs ", state->stage.c_str(),
                   100.0 * fraction, elapsed, eta);
      state->line_open = true;
    } else {
      std::fprintf(stderr, "%-24s %5.1f%%  elapsed %6.1fs  ETA %6.1fs\n", state->stage.c_str(),
                   100.0 * fraction, elapsed, eta);
    }
    std::fflush(stderr);
    return true;
  };
}

void print_json(const nlohmann::json& report) {
  std::cout << report.dump(2) << std::endl;
}

}  // namespace globe::cli
