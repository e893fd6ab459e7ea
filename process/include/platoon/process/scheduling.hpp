#pragma once
// Real-time scheduling of one thread. The channel emulator's realtime clock
// is served by one thread; under the normal scheduler (even at nice -15) a
// tick that falls while both cores run agents waits for the next scheduler
// decision, which made the tick jitter's p99 1.4-2.5 ms at N = 100 on two
// cores. A SCHED_FIFO thread preempts them at once. And the nice value of
// every thread of a process, which the launcher raises for a realtime run
// and a finished agent lowers for its teardown.
#include <sys/types.h>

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

// Sets the nice value of every thread of process `pid` (Linux: a nice value
// is per thread, and setpriority(PRIO_PROCESS, pid) reaches only the main
// one; a child that has already started its DDS threads keeps them at the
// old value). The main thread goes first, so threads it starts meanwhile
// inherit the new value. 0, or the errno of the first thread that could not
// be set (a thread gone meanwhile is not an error).
int set_nice_of_every_thread(pid_t pid, int nice);

// The nice value of a process whose work is done and whose teardown must
// not take the CPU from the processes still running (see vehicle-agent's
// finish): the lowest priority there is. Raising a nice value needs no
// privilege.
inline constexpr int kFinishedNice = 19;

}  // namespace platoon::process
