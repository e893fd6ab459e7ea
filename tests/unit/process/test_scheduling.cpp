#include <gtest/gtest.h>
#include <sched.h>

#include <cerrno>
#include <thread>

#include "platoon/process/scheduling.hpp"

namespace platoon::process {
namespace {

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

}  // namespace
}  // namespace platoon::process
