#include "platoon/launcher/run_platoon.hpp"

#include <fmt/format.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <deque>
#include <fstream>
#include <iostream>
#include <sstream>

#include "platoon/core/channel_world.hpp"
#include "platoon/dds/participant.hpp"
#include "platoon/dds/security.hpp"
#include "platoon/launcher/child_process.hpp"
#include "platoon/launcher/process_usage.hpp"
#include "platoon/process/exit_code.hpp"
#include "platoon/process/scheduling.hpp"
#include "platoon/process/stop_signal.hpp"
#include "platoon/recording/recorder.hpp"
#include "platoon/recording/recording.hpp"

namespace platoon::launcher {
namespace {

using SteadyClock = std::chrono::steady_clock;
// Participant indices left for observers (platoon inject, analyzer live,
// can-gateway) beside the agents'.
constexpr unsigned kObserverIndices = 12;
using process::exit_code;
using process::ExitCode;

void write_text(const std::filesystem::path& file, const std::string& text) {
  std::ofstream out(file);
  out << text;
  out.flush();
  if (!out) throw core::ConfigError(file.string(), "", "cannot write");
}

std::string tail_of(const std::filesystem::path& file, std::size_t lines) {
  std::ifstream in(file);
  std::deque<std::string> last;
  for (std::string line; std::getline(in, line);) {
    last.push_back(line);
    if (last.size() > lines) last.pop_front();
  }
  std::string out;
  for (const std::string& line : last) out += "    | " + line + "\n";
  return out;
}

// `wrap` is a command prefix in which {child} names the child ("emulator",
// "agent-3") and {host} the host it belongs to (host_of_shard), e.g.
// "ip netns exec ns-{child}".
std::vector<std::string> wrapped(const std::string& wrap, const std::string& child,
                                 const std::string& host, std::vector<std::string> argv) {
  std::vector<std::string> out;
  std::istringstream words(wrap);
  for (std::string word; words >> word;) {
    for (const auto& [name, value] : {std::pair{"{child}", &child}, std::pair{"{host}", &host}}) {
      const std::string placeholder = name;
      for (std::size_t at; (at = word.find(placeholder)) != std::string::npos;) {
        word.replace(at, placeholder.size(), *value);
      }
    }
    out.push_back(word);
  }
  out.insert(out.end(), argv.begin(), argv.end());
  return out;
}

std::string agent_name(unsigned vehicle) {
  return fmt::format("agent-{}", vehicle);
}

// The DDS options of a child: the run's domain and configuration file and,
// in a secure run, the child's own identity (named like the child).
dds::DdsOptions child_dds(const RunOptions& options, std::uint32_t domain_id,
                          const std::filesystem::path& dds_config_file,
                          const std::string& identity) {
  dds::DdsOptions d;
  d.domain_id = domain_id;
  d.config_file = dds_config_file;
  if (!options.secure_dir.empty()) {
    d.security.pki_dir = std::filesystem::absolute(options.secure_dir);
    d.security.identity = identity;
  }
  return d;
}

// The run's DDS configuration: the user's file for every process, or the
// loopback plan (dds::LoopbackDiscovery): the emulator and the recorder are
// hubs at fixed indices above the agents' and the observers' auto range and
// announce to every index; the agents announce only to the hubs, so no
// agent discovers another. Observers (cyclonedds.xml, printed for platoon
// inject) announce to every index, the hubs' included. Each file is in DIR.
struct RunDdsConfig {
  std::filesystem::path observer, agent;
  std::vector<std::filesystem::path> emulators;  // one per shard
  std::string recorder_xml;
};

RunDdsConfig write_run_dds_config(const RunOptions& options, unsigned vehicles,
                                  std::uint32_t domain_id) {
  RunDdsConfig c;
  const unsigned shards = options.shards;
  c.observer = options.out_dir / "cyclonedds.xml";
  if (!options.dds_config_file.empty()) {
    c.recorder_xml = dds::read_config_file(options.dds_config_file);
    write_text(c.observer, c.recorder_xml);
    c.agent = c.observer;
    c.emulators.assign(shards, c.observer);
    return c;
  }
  // Agents and a few observers take the indices 0..spokes; a tighter range
  // makes the hubs' announcements cheaper. The K emulator shards are hubs
  // at spokes + 1 .. spokes + K, the recorder after them.
  const unsigned spokes = vehicles + kObserverIndices;
  const unsigned first_emulator_index = spokes + 1, recorder_index = spokes + shards + 1;
  if (recorder_index > dds::kMaxParticipantIndex) {
    // Too many for fixed hub indices: everybody announces to everybody.
    c.recorder_xml = dds::loopback_config_xml(spokes + shards);
    write_text(c.observer, c.recorder_xml);
    c.agent = c.observer;
    c.emulators.assign(shards, c.observer);
    return c;
  }
  const unsigned every = recorder_index + 1;  // "every index" is every index below this
  // Every process of the run heartbeats at the hubs' rate: an agent's
  // heartbeats are what wake the hubs (and itself) between steps.
  const std::chrono::milliseconds heartbeat = dds::loopback_heartbeat_for(vehicles + shards);
  write_text(c.observer, dds::loopback_config_xml(domain_id, {every, std::nullopt, {}}));
  std::vector<unsigned> hubs;
  for (unsigned k = 0; k < shards; ++k) {
    hubs.push_back(first_emulator_index + k);
    c.emulators.push_back(options.out_dir /
                          fmt::format("cyclonedds-{}.xml", emulator_child_name(k, shards)));
    write_text(
        c.emulators.back(),
        dds::loopback_config_xml(domain_id, {every, first_emulator_index + k, {}, heartbeat}));
  }
  hubs.push_back(recorder_index);
  c.agent = options.out_dir / "cyclonedds-agent.xml";
  write_text(c.agent, dds::loopback_config_xml(domain_id, {spokes, std::nullopt, hubs, heartbeat}));
  c.recorder_xml = dds::loopback_config_xml(domain_id, {every, recorder_index, {}, heartbeat});
  write_text(options.out_dir / "cyclonedds-recorder.xml", c.recorder_xml);
  return c;
}

bool is_emulator(const ChildProcess& child) {
  return child.name().starts_with("channel-emulator");
}

std::vector<ChildProcess> start_children(const RunOptions& options, const ChildBinaries& binaries,
                                         unsigned vehicles, std::uint32_t domain_id,
                                         const RunDdsConfig& dds_config) {
  const std::filesystem::path logs = options.out_dir / "logs";
  std::filesystem::create_directories(logs);
  std::vector<ChildProcess> children;
  children.reserve(vehicles + options.shards);
  for (unsigned k = 0; k < options.shards; ++k) {
    std::vector<std::string> emulator = {(binaries.bin_dir / "channel-emulator").string()};
    for (std::string& arg : emulator::emulator_option_table().to_argv(
             emulator_options_for(options, domain_id, dds_config.emulators[k], k)))
      emulator.push_back(std::move(arg));
    const std::string name = emulator_child_name(k, options.shards);
    children.emplace_back(
        options.shards == 1 ? "channel-emulator" : fmt::format("channel-emulator {}", k),
        wrapped(options.wrap, name, host_of_shard(k), emulator),
        logs / fmt::format("channel-{}.log", name));
  }
  for (unsigned i = 0; i < vehicles; ++i) {
    std::vector<std::string> agent = {(binaries.bin_dir / "vehicle-agent").string()};
    for (std::string& arg : agent::agent_option_table().to_argv(
             agent_options_for(options, i, domain_id, dds_config.agent)))
      agent.push_back(std::move(arg));
    children.emplace_back(
        fmt::format("vehicle-agent {}", i),
        wrapped(options.wrap, agent_name(i),
                host_of_shard(shard_of_vehicle(i, vehicles, options.shards)), agent),
        logs / fmt::format("vehicle-agent-{}.log", i));
  }
  return children;
}

// Realtime runs answer a 100 ms tick: a busy host must not deschedule the
// platoon for that long, and the emulator (the clock every agent answers)
// goes first: its clock thread under SCHED_FIFO (--clock-priority, the
// emulator's own), every other thread of it at nice -15. Every thread:
// Cyclone's receive threads take the Bsms and frames and its event thread
// sends the heartbeats, and a child started early in a large platoon has
// them running before it is reniced. The recorder (this process) at the
// emulator's nice: at nice 0 behind a hundred agents at -10 it fell behind
// the emulator's batches, and the clock thread's ticks were late with it
// (measured at N = 100, README "Load"). Best effort (lowering nice needs
// privileges).
void raise_priority(const std::vector<ChildProcess>& children) {
  constexpr int kEmulatorNice = -15, kAgentNice = -10, kRecorderNice = kEmulatorNice;
  const auto cannot = [](std::string_view who, int error) {
    std::cerr << fmt::format(
        "[platoon] realtime: cannot raise the priority of {} ({}); "
        "deadline misses are more likely on a busy host\n",
        who, std::strerror(error));
  };
  if (const int error = process::set_nice_of_every_thread(getpid(), kRecorderNice); error != 0)
    return cannot("the recorder", error);
  for (const ChildProcess& child : children) {
    const int nice = is_emulator(child) ? kEmulatorNice : kAgentNice;
    if (const int error = process::set_nice_of_every_thread(child.pid(), nice); error != 0)
      return cannot(child.name(), error);
  }
}

void terminate_all(std::vector<ChildProcess>& children) {
  for (ChildProcess& child : children) child.terminate();
}

// One progress line on a terminal (rewritten), every 10 % otherwise.
class Progress {
 public:
  Progress(bool enabled, std::uint32_t steps)
      : enabled_(enabled), tty_(isatty(STDERR_FILENO) != 0), steps_(steps) {}
  void show(std::uint32_t done) {
    if (!enabled_ || steps_ == 0) return;
    if (tty_) {
      std::cerr << fmt::format("\r[platoon] step {}/{} ({:.0f}%)", done, steps_,
                               100.0 * static_cast<double>(done) / steps_)
                << std::flush;
    } else if (const std::size_t decile = 10 * std::size_t{done} / steps_; decile > decile_) {
      decile_ = decile;
      std::cerr << fmt::format("[platoon] step {}/{} ({}%)\n", done, steps_, 10 * decile);
    }
  }
  void end() {
    if (enabled_ && tty_) std::cerr << "\n";
  }

 private:
  bool enabled_, tty_;
  std::uint32_t steps_;
  std::size_t decile_ = 0;
};

// The run as it goes: the children and the recording of what they publish.
class Supervisor {
 public:
  Supervisor(const RunOptions& options, const core::Scenario& scenario,
             std::vector<ChildProcess>& children, std::optional<ChildProcess>& observer,
             recording::Recording& recording)
      : options_(options),
        scenario_(scenario),
        children_(children),
        observer_(observer),
        recording_(recording),
        progress_(!options.no_progress, scenario.steps()) {
    processes_.push_back(ProcessRecord{"platoon (recorder)", getpid(), {}, {}, {}});
    for (const ChildProcess& child : children_)
      processes_.push_back(ProcessRecord{child.name(), child.pid(), {}, {}, {}});
  }

  // Until every child has exited: Ok, Failed (a child failed, or nothing
  // arrived for the stall timeout) or 128+signal.
  int supervise() {
    auto last_sample = SteadyClock::now();
    for (;;) {
      // Once the emulator has finished and every step is decided, what is
      // left is the children's exits: they are looked for every 2 ms instead
      // of every 20 (at N = 20 that wait was a fifth of the end of a run).
      const bool ending = recording_.run_finished();
      if (recording_.poll(ending ? kEndPollPeriod : std::chrono::milliseconds(50)) > 0) {
        last_sample = SteadyClock::now();
        sample_usage_at_first_and_last_step();
      }
      if (int sig = process::stop_signal()) {
        terminate_all(children_);
        std::cerr << "\nplatoon: stopped by signal " << sig << "\n";
        failure_ = fmt::format("stopped by signal {}", sig);
        return process::exit_code_for_signal(sig);
      }
      // The recorder wakes once or twice a step, which in lockstep is a
      // fraction of a millisecond; a wait4 for each of N + 1 children at
      // every wake-up was a third of its system time at N = 50.
      if (!ending && SteadyClock::now() < next_child_poll_) continue;
      next_child_poll_ = SteadyClock::now() + kChildPollPeriod;
      const std::optional<bool> all_done = poll_children();
      if (!all_done) return exit_code(ExitCode::Failed);
      poll_observer();
      progress_.show(recording_.newest_step());
      if (*all_done) break;
      if (SteadyClock::now() - last_sample > std::chrono::seconds(options_.stall_timeout_s)) {
        std::cerr << fmt::format("\nplatoon: run failed: nothing recorded for {} s; logs in {}\n",
                                 options_.stall_timeout_s, (options_.out_dir / "logs").string());
        terminate_all(children_);
        failure_ = fmt::format("nothing recorded for {} s", options_.stall_timeout_s);
        return exit_code(ExitCode::Failed);
      }
    }
    progress_.end();
    return exit_code(ExitCode::Ok);
  }
  // Why supervise() did not end with every child done ("" when it did).
  const std::string& failure() const { return failure_; }

  // What each process used (processes.json): the children's totals from
  // wait4, the launcher's own (the recorder) from getrusage.
  nlohmann::ordered_json usage() {
    for (std::size_t i = 0; i < children_.size(); ++i) {
      if (const auto& r = children_[i].usage()) {
        ProcessRecord& p = processes_[i + 1];
        p.total = child_usage_of(*r, p.at_end ? p.at_end : p.at_start);
      }
    }
    rusage self{};
    if (getrusage(RUSAGE_SELF, &self) == 0) processes_[0].total = usage_of(self);
    return processes_json(processes_, scenario_.steps());
  }

 private:
  void sample_usage_at_first_and_last_step() {
    const bool first = !sampled_start_;
    // One step before the last: the agents exit right after their last one.
    const bool last = !sampled_end_ && recording_.newest_step() + 2 >= scenario_.steps();
    if (!first && !last) return;
    for (ProcessRecord& p : processes_) (first ? p.at_start : p.at_end) = sample_usage(p.pid);
    (first ? sampled_start_ : sampled_end_) = true;
  }

  // True when every child has exited cleanly, false while some run, nullopt
  // when one failed (the others are terminated, the reason printed).
  std::optional<bool> poll_children() {
    bool all_done = true;
    for (ChildProcess& child : children_) {
      const std::optional<int> status = child.poll();
      if (!status) {
        all_done = false;
        continue;
      }
      if (*status == 0) continue;
      std::cerr << fmt::format(
          "\nplatoon: run failed: {} (pid {}) {} at step {}/{}; its log {}:\n{}", child.name(),
          child.pid(), ChildProcess::describe(*status), recording_.newest_step(), scenario_.steps(),
          child.log_file().string(), tail_of(child.log_file(), 5));
      terminate_all(children_);
      failure_ = fmt::format("{} {}", child.name(), ChildProcess::describe(*status));
      return std::nullopt;
    }
    return all_done;
  }

  // An observer that died is reported once; the run goes on without it.
  void poll_observer() {
    if (!observer_) return;
    const std::optional<int> status = observer_->poll();
    if (!status) return;
    std::cerr << fmt::format("\n[platoon] {} {}; the run goes on without it (log {})\n",
                             observer_->name(), ChildProcess::describe(*status),
                             observer_->log_file().string());
    observer_.reset();  // reaped: the destructor has nothing left to stop
  }

  const RunOptions& options_;
  const core::Scenario& scenario_;
  std::vector<ChildProcess>& children_;
  std::optional<ChildProcess>& observer_;
  recording::Recording& recording_;
  Progress progress_;
  std::string failure_;
  bool sampled_start_ = false, sampled_end_ = false;
  static constexpr std::chrono::milliseconds kChildPollPeriod{20}, kEndPollPeriod{2};
  SteadyClock::time_point next_child_poll_{};
  std::vector<ProcessRecord> processes_;  // [0] the launcher, then the children
};

}  // namespace

const process::OptionTable<RunOptions>& run_option_table() {
  using O = RunOptions;
  static const process::OptionTable<O> table =
      process::OptionTable<O>()
          .positional("scenario", &O::scenario_file, "scenario file (.textproto)")
          .add("--out", &O::out_dir, "output directory", process::required())
          .add("--seed", &O::seed, "override the scenario's seed (every process gets it)")
          .add_enum("--clock", &O::clock, core::kClockNames,
                    "override the scenario's clock (every process gets it)")
          .add("--domain", &O::domain_id, "DDS domain id (default: from pid)",
               process::checked(CLI::Range(0, 230)))
          .add("--no-progress", &O::no_progress, "no progress line")
          .add("--dds-config", &O::dds_config_file,
               "Cyclone XML for every process (default: loopback only)",
               process::checked(CLI::ExistingFile))
          .add("--secure", &O::secure_dir,
               "DDS Security with the PKI in this directory (scripts/make-pki.sh DIR "
               "--vehicles N): every process authenticated as its own identity, every "
               "topic access-controlled and encrypted",
               process::checked(CLI::ExistingDirectory))
          .add("--wrap", &O::wrap,
               "command prefix for each child; {child} is emulator (emulator-<k> with "
               "--shards) or agent-<i>, {host} is host-<k>: emulator shard k and the agents "
               "it decides for, e.g. 'ip netns exec ns-{child}'")
          .add("--stall-timeout", &O::stall_timeout_s,
               "fail when nothing is recorded for this many seconds")
          .add("--shards", &O::shards,
               "run K channel-emulator shards, each deciding for one block of receivers "
               "(the traces are the same as with one)",
               process::checked(CLI::Range(1u, 64u)));
  return table;
}

std::string host_of_shard(unsigned shard) {
  return fmt::format("host-{}", shard);
}

unsigned shard_of_vehicle(unsigned vehicle, unsigned vehicles, unsigned shards) {
  for (unsigned k = 0; k + 1 < shards; ++k) {
    if (core::shard_receivers(vehicles, k, shards).contains(vehicle)) return k;
  }
  return shards > 0 ? shards - 1 : 0;
}

std::string emulator_child_name(unsigned shard, unsigned shards) {
  return shards <= 1 ? "emulator" : fmt::format("emulator-{}", shard);
}

emulator::EmulatorOptions emulator_options_for(const RunOptions& options, std::uint32_t domain_id,
                                               const std::filesystem::path& dds_config_file,
                                               unsigned shard) {
  emulator::EmulatorOptions e;
  e.scenario_file = std::filesystem::absolute(options.scenario_file);
  e.dds = child_dds(options, domain_id, dds_config_file, "emulator");
  e.seed = options.seed;
  e.clock = options.clock;
  e.expect_recorders = 1;
  e.clock_priority = emulator::kRealtimeClockPriority;  // a lockstep emulator has no clock to keep
  if (options.shards > 1) e.shard = emulator::shard_flag(shard, options.shards);
  return e;
}

agent::AgentOptions agent_options_for(const RunOptions& options, unsigned vehicle,
                                      std::uint32_t domain_id,
                                      const std::filesystem::path& dds_config_file) {
  agent::AgentOptions a;
  a.scenario_file = std::filesystem::absolute(options.scenario_file);
  a.vehicle_id = vehicle;
  a.dds = child_dds(options, domain_id, dds_config_file, agent_name(vehicle));
  a.clock = options.clock;
  a.expect_recorders = 1;
  a.expect_emulators = options.shards;
  return a;
}

int run_platoon(const RunOptions& options, const ChildBinaries& binaries) {
  core::Scenario scenario = core::load_scenario(options.scenario_file);
  if (options.seed) scenario.seed = *options.seed;
  if (options.clock) scenario.clock = *options.clock;

  if (options.shards > scenario.vehicles)
    throw core::ConfigError("command line", "--shards",
                            fmt::format("{} shards for {} vehicles: each shard needs a receiver",
                                        options.shards, scenario.vehicles));
  std::filesystem::create_directories(options.out_dir);
  const std::uint32_t domain_id =
      options.domain_id.value_or(1 + static_cast<std::uint32_t>(getpid()) % 200);
  const RunDdsConfig dds_config = write_run_dds_config(options, scenario.vehicles, domain_id);
  const std::string& xml = dds_config.recorder_xml;
  const std::filesystem::path& dds_config_file = dds_config.observer;

  // A secure run checks every identity before it starts anything: a broken
  // PKI is bad input (exit 2) naming the file, not a child dying at start-up.
  std::string recorder_xml = xml;
  std::string inject_secure;
  if (!options.secure_dir.empty()) {
    dds::check_identity({options.secure_dir, "emulator"});  // every shard's identity
    for (unsigned i = 0; i < scenario.vehicles; ++i)
      dds::check_identity({options.secure_dir, agent_name(i)});
    // `--dashboard`: it reads every topic and may inject (scripts/make-pki.sh).
    if (options.start_observer) dds::check_identity({options.secure_dir, "dashboard"});
    recorder_xml = dds::secure_config_xml(xml, {options.secure_dir, "recorder"});
    inject_secure = " --secure " + std::filesystem::absolute(options.secure_dir).string();
  }
  recording::Recorder recorder(domain_id, recorder_xml, &scenario);
  recording::Recording recording(scenario, options.out_dir, recorder);
  if (!options.no_progress) {
    std::cerr << fmt::format(
        "[platoon] {}: {} vehicles on DDS domain {}{} (inject with: platoon inject PROFILE "
        "--domain {} --dds-config {}{})\n",
        scenario.name, scenario.vehicles, domain_id,
        options.secure_dir.empty() ? "" : ", DDS Security on", domain_id, dds_config_file.string(),
        inject_secure);
  }
  // Before the platoon, so that it sees step 0.
  std::optional<ChildProcess> observer =
      options.start_observer
          ? options.start_observer({domain_id, dds_config_file, options.scenario_file,
                                    options.out_dir, options.secure_dir})
          : std::optional<ChildProcess>{};
  std::vector<ChildProcess> children =
      start_children(options, binaries, scenario.vehicles, domain_id, dds_config);
  if (scenario.clock == core::Clock::Realtime) raise_priority(children);
  Supervisor supervisor(options, scenario, children, observer, recording);
  const int rc = supervisor.supervise();
  write_text(options.out_dir / "processes.json", supervisor.usage().dump(2) + "\n");
  if (rc != exit_code(ExitCode::Ok)) {
    // The files keep what was recorded, and the summary says it is not whole.
    (void)recording.finish(supervisor.failure(), std::chrono::milliseconds(0));
    return rc;
  }
  return recording.finish("finished");
}

}  // namespace platoon::launcher
