// The launcher's child-process owner: exit statuses, log capture, no orphans.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <fstream>
#include <sstream>
#include <thread>
#include <vector>

#include "platoon/launcher/child_process.hpp"

namespace platoon::launcher {
namespace {

using namespace std::chrono_literals;

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::optional<int> wait_for(ChildProcess& child, std::chrono::milliseconds limit) {
  const auto deadline = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < deadline) {
    if (auto s = child.poll()) return s;
    std::this_thread::sleep_for(5ms);
  }
  return std::nullopt;
}

// In a forked copy of this process (so that the test binary keeps its own
// priority): two threads already running, then every thread niced by 3.
// Raising nice needs no privilege.
TEST(ChildProcess, NiceReachesEveryThreadAlreadyRunning) {
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    std::atomic<bool> done = false;
    std::atomic<int> running = 0;
    std::vector<pid_t> tids(2);
    std::vector<std::thread> threads;
    for (pid_t& tid : tids)
      threads.emplace_back([&] {
        tid = gettid();
        ++running;
        while (!done) std::this_thread::sleep_for(1ms);
      });
    while (running < 2) std::this_thread::sleep_for(1ms);
    errno = 0;
    const int before = getpriority(PRIO_PROCESS, 0);
    bool ok = set_nice_of_every_thread(getpid(), before + 3) == 0;
    for (pid_t tid : tids)
      ok = ok && getpriority(PRIO_PROCESS, static_cast<id_t>(tid)) == before + 3;
    ok = ok && getpriority(PRIO_PROCESS, 0) == before + 3;
    done = true;
    for (std::thread& t : threads) t.join();
    _exit(ok ? 0 : 1);
  }
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0)
      << "a thread kept its nice value: " << ChildProcess::describe(status);
  EXPECT_EQ(set_nice_of_every_thread(pid, 5), ESRCH) << "the process is gone";
}

TEST(ChildProcess, CapturesOutputAndExitCode) {
  const auto log = std::filesystem::temp_directory_path() / "child-exit.log";
  ChildProcess child("sh", {"/bin/sh", "-c", "echo hello; echo oops >&2; exit 3"}, log);
  const auto status = wait_for(child, 5000ms);
  ASSERT_TRUE(status);
  EXPECT_EQ(ChildProcess::describe(*status), "exited with code 3");
  EXPECT_EQ(slurp(log), "hello\noops\n");
}

TEST(ChildProcess, DescribesDeathBySignal) {
  const auto log = std::filesystem::temp_directory_path() / "child-signal.log";
  ChildProcess child("sleep", {"/bin/sleep", "30"}, log);
  ASSERT_EQ(kill(child.pid(), SIGKILL), 0);
  const auto status = wait_for(child, 5000ms);
  ASSERT_TRUE(status);
  EXPECT_EQ(ChildProcess::describe(*status).rfind("killed by signal 9", 0), 0u);
}

TEST(ChildProcess, DestructorTerminatesAndReapsARunningChild) {
  pid_t pid = 0;
  {
    ChildProcess child("sleep", {"/bin/sleep", "30"},
                       std::filesystem::temp_directory_path() / "child-dtor.log");
    pid = child.pid();
    EXPECT_EQ(kill(pid, 0), 0);
  }
  EXPECT_EQ(kill(pid, 0), -1) << "no orphan, no zombie";
}

TEST(ChildProcess, MissingExecutableExits127WithTheReason) {
  const auto log = std::filesystem::temp_directory_path() / "child-missing.log";
  ChildProcess child("nope", {"/nonexistent/binary"}, log);
  const auto status = wait_for(child, 5000ms);
  ASSERT_TRUE(status);
  EXPECT_EQ(ChildProcess::describe(*status), "exited with code 127");
  EXPECT_NE(slurp(log).find("No such file"), std::string::npos);
}

}  // namespace
}  // namespace platoon::launcher
