#pragma once
// What each process of a run cost: CPU, resident memory and how often its
// threads slept and woke (voluntary context switches), and how its threads
// are scheduled. Sampled from /proc while it runs and taken from wait4's
// rusage when it ends. The launcher writes them to DIR/processes.json
// (bench-platoon and bench/faults/load.sh report them); a benchmark divides
// by the steps.
#include <sys/resource.h>
#include <sys/types.h>

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace platoon::launcher {

struct ProcessUsage {
  double cpu_s = 0.0;   // user + system, every thread
  double rss_mb = 0.0;  // resident now (a sample) or at most (rusage)
  // A sample's VmHWM: the most it was resident since its exec. A child's
  // rusage peak cannot say that: the launcher starts children with vfork,
  // and the kernel counts the parent's memory the child ran in before its
  // exec into the child's ru_maxrss.
  double peak_rss_mb = 0.0;
  std::uint64_t voluntary_switches = 0;    // a thread blocked and was woken
  std::uint64_t involuntary_switches = 0;  // a thread was preempted
  // How its threads are scheduled (a /proc sample only): how many run under
  // SCHED_FIFO, and the highest nice value among the others (the thread
  // that a renice of the process would have missed).
  unsigned fifo_threads = 0;
  std::optional<int> highest_nice;
};

// /proc/PID: the sum over its threads. nullopt when the process is gone.
std::optional<ProcessUsage> sample_usage(pid_t pid);
// From wait4's (or getrusage's) rusage: rss_mb is the peak.
ProcessUsage usage_of(const rusage& usage);
// A child's totals: its rusage, with the peak of its last sample (VmHWM)
// instead of ru_maxrss when there is one.
ProcessUsage child_usage_of(const rusage& usage, const std::optional<ProcessUsage>& last_sample);

// One process over a run: sampled when the first step is recorded and when
// the one before the last is, and its totals when it ended (or, for the launcher
// itself, at the end of the run).
struct ProcessRecord {
  std::string name;
  pid_t pid = 0;
  std::optional<ProcessUsage> at_start, at_end, total;
};

// DIR/processes.json: one entry per process, the samples, the totals and
// what one step cost while stepping (from the start sample to the end
// sample, or to the totals when the run ended before its last step).
nlohmann::ordered_json processes_json(const std::vector<ProcessRecord>& processes,
                                      std::uint32_t steps);

}  // namespace platoon::launcher
