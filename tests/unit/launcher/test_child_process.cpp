// The launcher's child-process owner: exit statuses, log capture, no orphans.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <sstream>
#include <thread>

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

// The parent blocks every signal around vfork (its handlers must not run in
// the child, on its memory): the child must start with the parent's mask,
// not with everything blocked, and the parent must get its own back.
TEST(ChildProcess, ChildGetsTheParentsSignalMaskAndTheParentKeepsIt) {
  sigset_t before;
  ASSERT_EQ(pthread_sigmask(SIG_SETMASK, nullptr, &before), 0);
  const auto log = std::filesystem::temp_directory_path() / "child-mask.log";
  // sleep leaves its mask as it found it (a shell would clear it).
  ChildProcess child("sleep", {"/bin/sleep", "5"}, log);
  sigset_t after;
  ASSERT_EQ(pthread_sigmask(SIG_SETMASK, nullptr, &after), 0);
  for (int sig = 1; sig < NSIG; ++sig)
    EXPECT_EQ(sigismember(&before, sig), sigismember(&after, sig)) << "signal " << sig;
  ASSERT_EQ(kill(child.pid(), SIGTERM), 0);  // exec'd already: vfork returned
  const auto status = wait_for(child, 3000ms);
  ASSERT_TRUE(status) << "the child's SIGTERM was blocked";
  EXPECT_EQ(ChildProcess::describe(*status).rfind("killed by signal 15", 0), 0u)
      << ChildProcess::describe(*status);
}

}  // namespace
}  // namespace platoon::launcher
