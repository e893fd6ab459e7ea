#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <thread>

#include "platoon/launcher/process_usage.hpp"
#include "platoon/process/scheduling.hpp"

namespace platoon::launcher {
namespace {

// A sample of this process says how its threads are scheduled: one thread
// put under SCHED_FIFO is counted as such, and the highest nice is that of
// the threads left on the normal scheduler.
TEST(ProcessUsage, SampleCountsFifoThreadsAndTheHighestNice) {
  const std::optional<ProcessUsage> before = sample_usage(getpid());
  ASSERT_TRUE(before.has_value());
  EXPECT_EQ(before->fifo_threads, 0u);
  ASSERT_TRUE(before->highest_nice.has_value());
  EXPECT_EQ(*before->highest_nice, getpriority(PRIO_PROCESS, 0));

  std::atomic<int> state{0};  // 0: starting, 1: FIFO, 2: refused, 3: done
  std::thread fifo([&] {
    state = process::use_fifo_scheduling_for_this_thread(3) == 0 ? 1 : 2;
    while (state != 3) std::this_thread::yield();
  });
  while (state == 0) std::this_thread::yield();
  const bool is_fifo = state == 1;
  const std::optional<ProcessUsage> during = sample_usage(getpid());
  state = 3;
  fifo.join();
  if (!is_fifo) GTEST_SKIP() << "no privilege for SCHED_FIFO here (CAP_SYS_NICE)";
  ASSERT_TRUE(during.has_value());
  EXPECT_EQ(during->fifo_threads, 1u);
  EXPECT_EQ(during->highest_nice, before->highest_nice);
  EXPECT_EQ(processes_json({{"p", getpid(), during, std::nullopt, std::nullopt}},
                           1)[0]["at_start"]["fifo_threads"],
            1);
}

TEST(ProcessUsage, GoneProcessHasNoSample) {
  pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) _exit(0);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  EXPECT_FALSE(sample_usage(pid).has_value());
}

}  // namespace
}  // namespace platoon::launcher
