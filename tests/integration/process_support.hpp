#pragma once
// Helpers for tests that start the real processes: run a command to the end
// with a timeout, and find processes by their command line.
#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

namespace platoon::test {

struct CommandResult {
  int exit_code = -1;  // -1: killed by a signal or timed out
  bool timed_out = false;
  std::string output;  // stdout and stderr
};

// Runs `argv` (argv[0] a path) to completion or `timeout`.
CommandResult run_command(const std::vector<std::string>& argv, std::chrono::seconds timeout,
                          const std::filesystem::path& log_file);

// Pids of live processes whose argv contains every string of `needles` as
// consecutive or separate arguments (each needle must equal one argument).
std::vector<pid_t> find_processes(const std::vector<std::string>& needles);

std::string read_file(const std::filesystem::path& file);

// `platoon run SCENARIO --out OUT --domain D --no-progress EXTRA...` to the
// end (300 s at most), its output in OUT.log.
CommandResult platoon_run(const std::filesystem::path& scenario_file,
                          const std::filesystem::path& out, int domain,
                          const std::vector<std::string>& extra = {});

// A fresh directory for one test, removed at destruction unless the test failed.
class TempDir {
 public:
  explicit TempDir(const std::string& name);
  ~TempDir();
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

inline const std::filesystem::path kBinDir = PLATOON_BIN_DIR;
inline const std::filesystem::path kSourceDir = PLATOON_SOURCE_DIR;

}  // namespace platoon::test
