#pragma once
// Owner of one child process. The child's stdout/stderr go to a log file, it
// dies with the parent (PR_SET_PDEATHSIG), and the destructor terminates and
// reaps it if it still runs: no orphans, whatever path the parent takes.
#include <sys/resource.h>
#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace platoon::launcher {

class ChildProcess {
 public:
  // argv[0] is the executable (a bare name is looked up in PATH). Throws
  // std::system_error if vfork fails; an exec that fails
  // is a child that exits with 127, its log saying why.
  ChildProcess(std::string name, const std::vector<std::string>& argv,
               const std::filesystem::path& log_file);
  ~ChildProcess();
  ChildProcess(ChildProcess&& other) noexcept;
  ChildProcess& operator=(ChildProcess&&) = delete;
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  const std::string& name() const { return name_; }
  pid_t pid() const { return pid_; }
  const std::filesystem::path& log_file() const { return log_file_; }

  // Non-blocking: the wait status once the child has exited, else nullopt.
  std::optional<int> poll();
  // What the child used (wait4), once it has exited and been reaped.
  const std::optional<rusage>& usage() const { return usage_; }
  // SIGTERM, then SIGKILL after `grace`; reaps. No-op once reaped.
  void terminate(std::chrono::milliseconds grace = std::chrono::milliseconds(2000));

  // "exited with code 3", "killed by signal 9 (Killed)".
  static std::string describe(int wait_status);

 private:
  std::string name_;
  pid_t pid_ = -1;
  std::filesystem::path log_file_;
  std::optional<int> status_;
  std::optional<rusage> usage_;
};

}  // namespace platoon::launcher
