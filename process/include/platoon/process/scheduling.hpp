#pragma once
// Real-time scheduling of one thread. The channel emulator's realtime clock
// is served by one thread; under the normal scheduler (even at nice -15) a
// tick that falls while both cores run agents waits for the next scheduler
// decision, which made the tick jitter's p99 1.4-2.5 ms at N = 100 on two
// cores. A SCHED_FIFO thread preempts them at once.
namespace platoon::process {

// Highest priority accepted for SCHED_FIFO (Linux: 1..99).
inline constexpr int kMaxFifoPriority = 99;

// Puts the calling thread under SCHED_FIFO at `priority` (1..99). Threads it
// starts afterwards inherit the policy, so call it once the process's
// helper threads exist. Returns 0 or the errno (EPERM without
// CAP_SYS_NICE or an RLIMIT_RTPRIO high enough, EINVAL for a priority
// outside 1..99).
int use_fifo_scheduling_for_this_thread(int priority);

// The calling thread's policy and priority, as the kernel has them.
struct ThreadScheduling {
  int policy = 0;
  int priority = 0;
};
ThreadScheduling scheduling_of_this_thread();

}  // namespace platoon::process
