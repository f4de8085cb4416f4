#include "support/fixtures.h"

#include <sys/wait.h>
#include <array>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace globe::test {

std::filesystem::path shared_models_dir() {
  if (const char* env = std::getenv("GLOBE_SHARED_MODELS")) return env;
  return GLOBE_SHARED_MODELS;
}

std::filesystem::path data_dir() {
  return GLOBE_DATA_DIR;
}

std::filesystem::path temp_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = info ? std::string(info->test_suite_name()) + "." + info->name() : "globe";
  for (char& c : name)
    if (c == '/') c = '_';
  auto dir = std::filesystem::temp_directory_path() / ("globe-test-" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

CommandResult run_cli(const std::string& args) {
  // Not under temp_dir(): that would wipe the files the test prepared for the command.
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = info ? std::string(info->test_suite_name()) + "." + info->name() : "globe";
  for (char& c : name)
    if (c == '/') c = '_';
  auto dir = std::filesystem::temp_directory_path() / ("globe-cli-" + name);
  std::filesystem::create_directories(dir);
  std::string out_path = (dir / "stdout").string(), err_path = (dir / "stderr").string();
  std::string command = std::string("'") + GLOBE_CLI + "' " + args + " >'" + out_path + "' 2>'" +
                        err_path + "' </dev/null";
  int status = std::system(command.c_str());
  CommandResult result;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128;
  auto slurp = [](const std::string& path) {
    std::ifstream in(path);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  };
  result.out = slurp(out_path);
  result.err = slurp(err_path);
  return result;
}

}  // namespace globe::test
