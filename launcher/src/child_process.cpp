#include "platoon/launcher/child_process.hpp"

#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <fstream>
#include <system_error>
#include <thread>

namespace platoon::launcher {
namespace {

// What the child of vfork() needs, prepared by the parent: the child shares
// the parent's memory, so it must not allocate.
struct SpawnPlan {
  char* const* argv;
  const char* log_path;
  pid_t parent;
  sigset_t parent_mask;         // the parent's signal mask before it blocked everything
  volatile int exec_errno = 0;  // the child's only write to shared memory
};

// The child of vfork(): the parent is suspended until the exec or the
// _exit, and only system calls on the plan happen here. The parent's signal
// handlers would run on the parent's memory, so every handled signal goes
// back to its default before the mask is lifted (exec would reset them too).
[[noreturn]] void exec_child(SpawnPlan& plan) {
  struct sigaction default_action {};
  default_action.sa_handler = SIG_DFL;
  for (int sig = 1; sig < NSIG; ++sig) {
    struct sigaction current {};
    if (sigaction(sig, nullptr, &current) == 0 && current.sa_handler != SIG_DFL &&
        current.sa_handler != SIG_IGN)
      (void)sigaction(sig, &default_action, nullptr);
  }
  (void)sigprocmask(SIG_SETMASK, &plan.parent_mask, nullptr);
  prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (getppid() != plan.parent) _exit(125);  // the parent died before prctl took effect
  const int fd = open(plan.log_path, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd >= 0) {
    dup2(fd, STDOUT_FILENO);
    dup2(fd, STDERR_FILENO);
  }
  const int devnull = open("/dev/null", O_RDONLY | O_CLOEXEC);
  if (devnull >= 0) dup2(devnull, STDIN_FILENO);
  execvp(plan.argv[0], plan.argv);  // PATH lookup for a bare name (e.g. a --wrap prefix)
  plan.exec_errno = errno;
  _exit(127);
}

// vfork, not fork: fork copies the page tables of a parent that runs a DDS
// participant, and its threads then take a copy-on-write fault on every page
// they touch; on this project's VM that was 15-18 ms a child, 0.8 s of the
// start-up of a 50-vehicle run. The child is exec'd or gone when vfork
// returns. Returns the pid, or -1 with errno.
pid_t spawn(SpawnPlan& plan) {
  sigset_t all;
  sigfillset(&all);
  pthread_sigmask(SIG_SETMASK, &all, &plan.parent_mask);
  const pid_t pid = vfork();
  if (pid == 0) exec_child(plan);
  const int vfork_errno = errno;
  pthread_sigmask(SIG_SETMASK, &plan.parent_mask, nullptr);
  errno = vfork_errno;
  return pid;
}

}  // namespace

ChildProcess::ChildProcess(std::string name, const std::vector<std::string>& argv,
                           const std::filesystem::path& log_file)
    : name_(std::move(name)), log_file_(log_file) {
  const std::string log_path = log_file.string();
  std::vector<char*> args;
  args.reserve(argv.size() + 1);
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  SpawnPlan plan{args.data(), log_path.c_str(), getpid(), {}};
  pid_ = spawn(plan);
  if (pid_ < 0) throw std::system_error(errno, std::generic_category(), "vfork " + name_);
  // An exec that failed left its errno in the plan: its log says why.
  if (plan.exec_errno != 0)
    std::ofstream(log_file, std::ios::app)
        << "exec failed: " << std::strerror(plan.exec_errno) << "\n";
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

std::string ChildProcess::describe(int wait_status) {
  if (WIFEXITED(wait_status)) return "exited with code " + std::to_string(WEXITSTATUS(wait_status));
  if (WIFSIGNALED(wait_status)) {
    const int sig = WTERMSIG(wait_status);
    return "killed by signal " + std::to_string(sig) + " (" + strsignal(sig) + ")";
  }
  return "ended with wait status " + std::to_string(wait_status);
}

}  // namespace platoon::launcher
