#include "platoon/process/scheduling.hpp"

#include <pthread.h>
#include <sched.h>

#include <cerrno>

namespace platoon::process {

int use_fifo_scheduling_for_this_thread(int priority) {
  if (priority < 1 || priority > kMaxFifoPriority) return EINVAL;
  sched_param param{};
  param.sched_priority = priority;
  return pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
}

ThreadScheduling scheduling_of_this_thread() {
  ThreadScheduling s;
  sched_param param{};
  if (pthread_getschedparam(pthread_self(), &s.policy, &param) == 0)
    s.priority = param.sched_priority;
  return s;
}

}  // namespace platoon::process
