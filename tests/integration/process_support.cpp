#include "process_support.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <thread>

#include "platoon/launcher/child_process.hpp"

namespace platoon::test {

CommandResult run_command(const std::vector<std::string>& argv, std::chrono::seconds timeout,
                          const std::filesystem::path& log_file) {
  CommandResult result;
  launcher::ChildProcess child("command", argv, log_file);
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  std::optional<int> status;
  while (!(status = child.poll())) {
    if (std::chrono::steady_clock::now() > deadline) {
      result.timed_out = true;
      child.terminate();
      status = child.poll();
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (status && WIFEXITED(*status)) result.exit_code = WEXITSTATUS(*status);
  result.output = read_file(log_file);
  return result;
}

std::vector<pid_t> find_processes(const std::vector<std::string>& needles) {
  std::vector<pid_t> found;
  for (const auto& entry : std::filesystem::directory_iterator("/proc")) {
    const std::string name = entry.path().filename().string();
    if (name.empty() || !std::all_of(name.begin(), name.end(), ::isdigit)) continue;
    std::ifstream in(entry.path() / "cmdline", std::ios::binary);
    std::vector<std::string> args;
    for (std::string arg; std::getline(in, arg, '\0');) args.push_back(arg);
    if (args.empty()) continue;
    const bool all = std::all_of(needles.begin(), needles.end(), [&](const std::string& n) {
      return std::find(args.begin(), args.end(), n) != args.end();
    });
    if (all) found.push_back(static_cast<pid_t>(std::stol(name)));
  }
  return found;
}

std::string read_file(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

TempDir::TempDir(const std::string& name)
    : path_(std::filesystem::temp_directory_path() /
            ("platoon-test-" + name + "-" + std::to_string(getpid()))) {
  std::filesystem::remove_all(path_);
  std::filesystem::create_directories(path_);
}

TempDir::~TempDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const bool failed = info != nullptr && info->result() != nullptr && info->result()->Failed();
  if (!failed) std::filesystem::remove_all(path_);
}

CommandResult platoon_run(const std::filesystem::path& scenario_file,
                          const std::filesystem::path& out, int domain,
                          const std::vector<std::string>& extra) {
  std::vector<std::string> argv = {(kBinDir / "platoon").string(),
                                   "run",
                                   scenario_file.string(),
                                   "--out",
                                   out.string(),
                                   "--domain",
                                   std::to_string(domain),
                                   "--no-progress"};
  argv.insert(argv.end(), extra.begin(), extra.end());
  std::filesystem::create_directories(out.parent_path());
  return run_command(argv, std::chrono::seconds(300), out.string() + ".log");
}

}  // namespace platoon::test
