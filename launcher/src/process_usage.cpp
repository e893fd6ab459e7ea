#include "platoon/launcher/process_usage.hpp"

#include <sched.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <string_view>
#include <system_error>
#include <vector>

namespace platoon::launcher {
namespace {

constexpr double kMb = 1024.0 * 1024.0;

// The value of a "Name:   123 kB" line of a /proc status file, or nullopt.
std::optional<std::uint64_t> status_field(const std::filesystem::path& file,
                                          std::string_view name) {
  std::ifstream in(file);
  for (std::string line; std::getline(in, line);) {
    if (line.size() > name.size() && line.compare(0, name.size(), name) == 0 &&
        line[name.size()] == ':') {
      return std::stoull(line.substr(name.size() + 1));
    }
  }
  return std::nullopt;
}

// Fields 3..last of a /proc stat file (field n at index n - 3), or empty.
std::vector<std::string> stat_fields(const std::filesystem::path& stat_file) {
  std::ifstream in(stat_file);
  std::string text;
  if (!std::getline(in, text)) return {};  // one line
  // The command name (field 2) is in parentheses and may hold blanks.
  const std::size_t close = text.rfind(')');
  if (close == std::string::npos || close + 2 > text.size()) return {};
  std::istringstream in_fields(text.substr(close + 2));
  std::vector<std::string> fields;
  for (std::string field; in_fields >> field;) fields.push_back(std::move(field));
  return fields;
}

constexpr std::size_t kUtime = 14 - 3, kStime = 15 - 3, kNice = 19 - 3, kPolicy = 41 - 3;

// utime + stime of /proc/PID/stat (every thread, also the ended ones), in s.
std::optional<double> cpu_seconds(const std::filesystem::path& stat_file) {
  const std::vector<std::string> fields = stat_fields(stat_file);
  if (fields.size() <= kStime) return std::nullopt;
  static const double kTicksPerSecond = static_cast<double>(sysconf(_SC_CLK_TCK));
  return (std::stod(fields[kUtime]) + std::stod(fields[kStime])) / kTicksPerSecond;
}

// One thread's policy and nice into the process's sample.
void add_scheduling(const std::filesystem::path& task_stat, ProcessUsage& u) {
  const std::vector<std::string> fields = stat_fields(task_stat);
  if (fields.size() <= kPolicy) return;  // gone, or a kernel without the field
  if (std::stoi(fields[kPolicy]) == SCHED_FIFO) {
    ++u.fifo_threads;
    return;
  }
  const int nice = std::stoi(fields[kNice]);
  u.highest_nice = std::max(u.highest_nice.value_or(nice), nice);
}

}  // namespace

std::optional<ProcessUsage> sample_usage(pid_t pid) {
  const std::filesystem::path dir = "/proc/" + std::to_string(pid);
  try {
    const std::optional<double> cpu = cpu_seconds(dir / "stat");
    const std::optional<std::uint64_t> rss_kb = status_field(dir / "status", "VmRSS");
    if (!cpu || !rss_kb) return std::nullopt;
    ProcessUsage u;
    u.cpu_s = *cpu;
    u.rss_mb = static_cast<double>(*rss_kb) * 1024.0 / kMb;
    u.peak_rss_mb =
        static_cast<double>(status_field(dir / "status", "VmHWM").value_or(*rss_kb)) * 1024.0 / kMb;
    std::error_code ec;
    for (const auto& task : std::filesystem::directory_iterator(dir / "task", ec)) {
      u.voluntary_switches +=
          status_field(task.path() / "status", "voluntary_ctxt_switches").value_or(0);
      u.involuntary_switches +=
          status_field(task.path() / "status", "nonvoluntary_ctxt_switches").value_or(0);
      add_scheduling(task.path() / "stat", u);
    }
    return u;
  } catch (const std::exception&) {
    return std::nullopt;  // gone while we read it, or a file we do not understand
  }
}

ProcessUsage usage_of(const rusage& r) {
  const auto seconds = [](const timeval& t) {
    return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec);
  };
  ProcessUsage u;
  u.cpu_s = seconds(r.ru_utime) + seconds(r.ru_stime);
  u.rss_mb = static_cast<double>(r.ru_maxrss) * 1024.0 / kMb;  // ru_maxrss is in kB
  u.voluntary_switches = static_cast<std::uint64_t>(r.ru_nvcsw);
  u.involuntary_switches = static_cast<std::uint64_t>(r.ru_nivcsw);
  return u;
}

ProcessUsage child_usage_of(const rusage& usage, const std::optional<ProcessUsage>& last_sample) {
  ProcessUsage u = usage_of(usage);
  if (last_sample && last_sample->peak_rss_mb > 0.0) u.rss_mb = last_sample->peak_rss_mb;
  return u;
}

nlohmann::ordered_json processes_json(const std::vector<ProcessRecord>& processes,
                                      std::uint32_t steps) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  const auto usage = [](const ProcessUsage& u) {
    nlohmann::ordered_json j{{"cpu_s", u.cpu_s},
                             {"rss_mb", u.rss_mb},
                             {"voluntary_switches", u.voluntary_switches},
                             {"involuntary_switches", u.involuntary_switches}};
    if (u.peak_rss_mb > 0.0) j["peak_rss_mb"] = u.peak_rss_mb;
    if (u.highest_nice || u.fifo_threads > 0) {
      j["fifo_threads"] = u.fifo_threads;
      if (u.highest_nice) j["highest_nice"] = *u.highest_nice;
    }
    return j;
  };
  for (const ProcessRecord& p : processes) {
    nlohmann::ordered_json e{{"name", p.name}, {"pid", p.pid}};
    if (p.at_start) e["at_start"] = usage(*p.at_start);
    if (p.at_end) e["at_end"] = usage(*p.at_end);
    if (p.total) e["total"] = usage(*p.total);
    const std::optional<ProcessUsage>& end = p.at_end ? p.at_end : p.total;
    if (p.at_start && end && steps > 0) {
      const double per_step = 1.0 / steps;
      // A thread that ended between two /proc samples takes its switches
      // with it: never below zero.
      const std::uint64_t woken = end->voluntary_switches > p.at_start->voluntary_switches
                                      ? end->voluntary_switches - p.at_start->voluntary_switches
                                      : 0;
      e["stepping"] = {{"cpu_ms_per_step", 1e3 * (end->cpu_s - p.at_start->cpu_s) * per_step},
                       {"wakeups_per_step", static_cast<double>(woken) * per_step}};
    }
    out.push_back(std::move(e));
  }
  return out;
}

}  // namespace platoon::launcher
