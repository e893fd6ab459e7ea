#include <gtest/gtest.h>
#include <sched.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <thread>
#include <vector>

#include "platoon/process/scheduling.hpp"

namespace platoon::process {
namespace {

using namespace std::chrono_literals;

// Each case runs on a thread of its own: the policy is per thread, and the
// test runner's main thread must stay under the normal scheduler.
template <typename F>
void on_a_new_thread(F f) {
  std::thread t(f);
  t.join();
}

TEST(Scheduling, FifoReachesTheCallingThreadOnly) {
  on_a_new_thread([] {
    const int error = use_fifo_scheduling_for_this_thread(7);
    if (error == EPERM) GTEST_SKIP() << "no privilege for SCHED_FIFO here (CAP_SYS_NICE)";
    ASSERT_EQ(error, 0);
    const ThreadScheduling s = scheduling_of_this_thread();
    EXPECT_EQ(s.policy, SCHED_FIFO);
    EXPECT_EQ(s.priority, 7);
  });
  EXPECT_EQ(scheduling_of_this_thread().policy, SCHED_OTHER) << "another thread changed ours";
}

TEST(Scheduling, PriorityOutsideOneTo99IsRefusedAndChangesNothing) {
  on_a_new_thread([] {
    EXPECT_EQ(use_fifo_scheduling_for_this_thread(0), EINVAL);
    EXPECT_EQ(use_fifo_scheduling_for_this_thread(kMaxFifoPriority + 1), EINVAL);
    EXPECT_EQ(scheduling_of_this_thread().policy, SCHED_OTHER);
  });
}

// In a forked copy of this process (so that the test binary keeps its own
// priority): two threads already running, then every thread niced by 3.
// Raising nice needs no privilege.
TEST(Scheduling, NiceReachesEveryThreadAlreadyRunning) {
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
      << "a thread kept its nice value (wait status " << status << ")";
  EXPECT_EQ(set_nice_of_every_thread(pid, 5), ESRCH) << "the process is gone";
}

}  // namespace
}  // namespace platoon::process
