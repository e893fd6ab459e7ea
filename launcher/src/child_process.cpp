#include "platoon/launcher/child_process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string_view>
#include <system_error>
#include <thread>

namespace platoon::launcher {
namespace {

// Between fork and exec only async-signal-safe calls are allowed.
[[noreturn]] void exec_child(const std::vector<std::string>& argv, const char* log_path,
                             pid_t parent) {
  prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (getppid() != parent) _exit(125);  // the parent died before prctl took effect
  const int fd = open(log_path, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd >= 0) {
    dup2(fd, STDOUT_FILENO);
    dup2(fd, STDERR_FILENO);
  }
  const int devnull = open("/dev/null", O_RDONLY);
  if (devnull >= 0) dup2(devnull, STDIN_FILENO);
  std::vector<char*> args;
  args.reserve(argv.size() + 1);
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  execvp(args[0], args.data());  // PATH lookup for a bare name (e.g. a --wrap prefix)
  constexpr std::string_view kMessage = "exec failed: ";
  [[maybe_unused]] auto w1 = write(STDERR_FILENO, kMessage.data(), kMessage.size());
  const char* reason = strerror(errno);
  [[maybe_unused]] auto w2 = write(STDERR_FILENO, reason, strlen(reason));
  _exit(127);
}

}  // namespace

ChildProcess::ChildProcess(std::string name, const std::vector<std::string>& argv,
                           const std::filesystem::path& log_file)
    : name_(std::move(name)), log_file_(log_file) {
  const std::string log_path = log_file.string();
  const pid_t parent = getpid();
  pid_ = fork();
  if (pid_ < 0) throw std::system_error(errno, std::generic_category(), "fork " + name_);
  if (pid_ == 0) exec_child(argv, log_path.c_str(), parent);
}

ChildProcess::ChildProcess(ChildProcess&& other) noexcept
    : name_(std::move(other.name_)),
      pid_(other.pid_),
      log_file_(std::move(other.log_file_)),
      status_(other.status_),
      usage_(other.usage_) {
  other.pid_ = -1;
}

ChildProcess::~ChildProcess() {
  terminate();
}

std::optional<int> ChildProcess::poll() {
  if (status_ || pid_ <= 0) return status_;
  int status = 0;
  rusage usage{};
  const pid_t r = wait4(pid_, &status, WNOHANG, &usage);
  if (r == pid_) {
    status_ = status;
    usage_ = usage;
  }
  return status_;
}

void ChildProcess::terminate(std::chrono::milliseconds grace) {
  if (pid_ <= 0 || poll()) return;
  kill(pid_, SIGTERM);
  const auto deadline = std::chrono::steady_clock::now() + grace;
  while (!poll() && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if (!poll()) {
    kill(pid_, SIGKILL);
    int status = 0;
    rusage usage{};
    if (wait4(pid_, &status, 0, &usage) == pid_) {
      status_ = status;
      usage_ = usage;
    }
  }
}

int set_nice_of_every_thread(pid_t pid, int nice) {
  if (setpriority(PRIO_PROCESS, static_cast<id_t>(pid), nice) != 0) return errno;
  std::error_code ec;
  for (const auto& task :
       std::filesystem::directory_iterator("/proc/" + std::to_string(pid) + "/task", ec)) {
    const std::string tid = task.path().filename().string();
    if (setpriority(PRIO_PROCESS, static_cast<id_t>(std::stoul(tid)), nice) != 0 && errno != ESRCH)
      return errno;
  }
  return ec && ec != std::errc::no_such_file_or_directory ? ec.value() : 0;
}

std::string ChildProcess::describe(int wait_status) {
  if (WIFEXITED(wait_status)) return "exited with code " + std::to_string(WEXITSTATUS(wait_status));
  if (WIFSIGNALED(wait_status)) {
    const int sig = WTERMSIG(wait_status);
    return "killed by signal " + std::to_string(sig) + " (" + strsignal(sig) + ")";
  }
  return "ended with wait status " + std::to_string(wait_status);
}

}  // namespace platoon::launcher
