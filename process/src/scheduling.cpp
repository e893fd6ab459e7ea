#include "platoon/process/scheduling.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/resource.h>

#include <cerrno>
#include <filesystem>
#include <string>
#include <system_error>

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

int set_nice_of_every_thread(pid_t pid, int nice) {
  if (setpriority(PRIO_PROCESS, static_cast<id_t>(pid), nice) != 0) return errno;
  std::error_code ec;
  for (const auto& task :
       std::filesystem::directory_iterator("/proc/" + std::to_string(pid) + "/task", ec)) {
    const std::string tid = task.path().filename().string();
    if (setpriority(PRIO_PROCESS, static_cast<id_t>(std::stoul(tid)), nice) != 0 && errno != ESRCH)
      return errno;
  }
  return ec && ec != std::errc::no_such_file_or_directory ? ec.value() : 0;
}

}  // namespace platoon::process
