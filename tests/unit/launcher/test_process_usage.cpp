#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <thread>
#include <vector>

#include "platoon/launcher/child_process.hpp"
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

// A child started (with vfork) while this process holds 64 MB: its rusage
// peak counts the 64 MB it ran in before its exec, its own VmHWM does not,
// and the child's totals take the latter.
TEST(ProcessUsage, ChildPeakIsItsOwnNotTheParentsItWasStartedFrom) {
  std::vector<char> held(64u << 20);
  for (std::size_t i = 0; i < held.size(); i += 4096) held[i] = 1;  // resident
  ChildProcess child("sleep", {"/bin/sleep", "0.3"},
                     std::filesystem::temp_directory_path() / "child-peak.log");
  std::optional<ProcessUsage> sample;
  for (int i = 0; i < 100 && !sample; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    sample = sample_usage(child.pid());
    if (sample && sample->peak_rss_mb <= 0.0) sample.reset();
  }
  ASSERT_TRUE(sample.has_value());
  EXPECT_LT(sample->peak_rss_mb, 32.0) << "sleep itself needs a few MB";
  while (!child.poll()) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_TRUE(child.usage().has_value());
  EXPECT_GE(usage_of(*child.usage()).rss_mb, 60.0) << "the kernel's ru_maxrss of a vfork child";
  EXPECT_EQ(child_usage_of(*child.usage(), sample).rss_mb, sample->peak_rss_mb);
  EXPECT_EQ(child_usage_of(*child.usage(), std::nullopt).rss_mb, usage_of(*child.usage()).rss_mb)
      << "no sample: the rusage is all there is";
  EXPECT_GT(held[4096], 0);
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
