#include "platoon/launcher/run_platoon.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <deque>
#include <fstream>
#include <iostream>
#include <sstream>

#include "platoon/dds/participant.hpp"
#include "platoon/dds/stop_signal.hpp"
#include "platoon/launcher/child_process.hpp"
#include "platoon/launcher/recorder.hpp"
#include "platoon/launcher/summary.hpp"

namespace platoon::launcher {
namespace {

using SteadyClock = std::chrono::steady_clock;

void write_text(const std::filesystem::path& file, const std::string& text) {
  std::ofstream out(file);
  if (!out) throw std::runtime_error(fmt::format("{}: cannot write", file.string()));
  out << text;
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

std::vector<ChildProcess> start_children(const RunOptions& options, const core::Scenario& scenario,
                                         std::uint32_t domain_id,
                                         const std::filesystem::path& dds_config_file) {
  const std::string scenario_path = std::filesystem::absolute(options.scenario_file).string();
  const std::filesystem::path logs = options.out_dir / "logs";
  std::filesystem::create_directories(logs);
  const std::vector<std::string> dds_args = {"--domain", std::to_string(domain_id), "--dds-config",
                                             dds_config_file.string()};
  std::vector<ChildProcess> children;
  children.reserve(scenario.vehicles + 1);

  std::vector<std::string> emulator = {(options.bin_dir / "channel-emulator").string(),
                                       "--scenario", scenario_path, "--expect-recorders", "1"};
  emulator.insert(emulator.end(), dds_args.begin(), dds_args.end());
  if (options.seed) emulator.insert(emulator.end(), {"--seed", std::to_string(*options.seed)});
  if (options.clock) emulator.insert(emulator.end(), {"--clock", core::to_string(*options.clock)});
  children.emplace_back("channel-emulator", emulator, logs / "channel-emulator.log");

  for (unsigned i = 0; i < scenario.vehicles; ++i) {
    std::vector<std::string> agent = {(options.bin_dir / "vehicle-agent").string(),
                                      "--scenario",
                                      scenario_path,
                                      "--id",
                                      std::to_string(i),
                                      "--expect-recorders",
                                      "1"};
    agent.insert(agent.end(), dds_args.begin(), dds_args.end());
    const std::string name = fmt::format("vehicle-agent {}", i);
    children.emplace_back(name, agent, logs / fmt::format("vehicle-agent-{}.log", i));
  }
  return children;
}

void terminate_all(std::vector<ChildProcess>& children) {
  for (ChildProcess& child : children) child.terminate();
}

}  // namespace

int run_platoon(const RunOptions& options) {
  core::Scenario scenario = core::load_scenario(options.scenario_file);
  if (options.seed) scenario.seed = *options.seed;
  if (options.clock) scenario.clock = *options.clock;
  const std::uint32_t steps = scenario.steps();
  const std::size_t expected_states = static_cast<std::size_t>(steps) * scenario.vehicles;
  const std::size_t expected_links = static_cast<std::size_t>(steps) * scenario.links().size();

  std::filesystem::create_directories(options.out_dir);
  // Loopback only. The domain is the run's own, so the participant indices
  // Cyclone probes need only cover this run's processes (N agents, the
  // emulator, this recorder) and a few observers; a tighter range makes
  // unicast discovery faster.
  const std::string xml = dds::loopback_config_xml(scenario.vehicles + 12);
  const std::filesystem::path dds_config_file = options.out_dir / "cyclonedds.xml";
  write_text(dds_config_file, xml);
  const std::uint32_t domain_id =
      options.domain_id.value_or(1 + static_cast<std::uint32_t>(getpid()) % 200);

  Recorder recorder(domain_id, xml);
  if (options.progress) {
    std::cerr << fmt::format(
        "[platoon] {}: {} vehicles on DDS domain {} (inject with: platoon inject PROFILE "
        "--domain {} --dds-config {})\n",
        scenario.name, scenario.vehicles, domain_id, domain_id, dds_config_file.string());
  }
  const auto wall_start = SteadyClock::now();
  std::vector<ChildProcess> children =
      start_children(options, scenario, domain_id, dds_config_file);
  const bool tty = isatty(STDERR_FILENO) != 0;
  std::size_t last_progress_decile = 0;
  auto last_sample = SteadyClock::now();
  std::optional<SteadyClock::time_point> first_step_at, last_step_at;

  for (;;) {
    if (recorder.poll(std::chrono::milliseconds(50)) > 0) {
      last_sample = SteadyClock::now();
      if (!first_step_at && !recorder.states().empty()) first_step_at = last_sample;
      if (!last_step_at && recorder.states().size() == expected_states) last_step_at = last_sample;
    }
    if (int sig = dds::stop_signal()) {
      terminate_all(children);
      std::cerr << "\nplatoon: stopped by signal " << sig << "\n";
      return 128 + sig;
    }
    bool all_done = true;
    for (ChildProcess& child : children) {
      const std::optional<int> status = child.poll();
      if (!status) {
        all_done = false;
        continue;
      }
      if (*status != 0) {
        const std::size_t at_step = recorder.states().size() / scenario.vehicles;
        std::cerr << fmt::format(
            "\nplatoon: run failed: {} (pid {}) {} at step {}/{}; its log {}:\n{}", child.name(),
            child.pid(), ChildProcess::describe(*status), at_step, steps, child.log_file().string(),
            tail_of(child.log_file(), 5));
        terminate_all(children);
        return 1;
      }
    }
    if (options.progress) {
      const std::size_t done = recorder.states().size() / scenario.vehicles;
      if (tty) {
        std::cerr << fmt::format("\r[platoon] step {}/{} ({:.0f}%)", done, steps,
                                 100.0 * static_cast<double>(done) / steps)
                  << std::flush;
      } else if (const std::size_t decile = 10 * done / steps; decile > last_progress_decile) {
        last_progress_decile = decile;
        std::cerr << fmt::format("[platoon] step {}/{} ({}%)\n", done, steps, 10 * decile);
      }
    }
    if (all_done) break;
    if (SteadyClock::now() - last_sample > std::chrono::seconds(options.stall_timeout_s)) {
      std::cerr << fmt::format("\nplatoon: run failed: nothing recorded for {} s; logs in {}\n",
                               options.stall_timeout_s, (options.out_dir / "logs").string());
      terminate_all(children);
      return 1;
    }
  }
  // Every writer waited for acknowledgements before exiting, so what is
  // missing now is really missing; allow a moment for the last takes.
  const auto drain_deadline = SteadyClock::now() + std::chrono::seconds(2);
  while ((recorder.states().size() < expected_states || recorder.links().size() < expected_links ||
          !recorder.status() || recorder.status()->phase != platoon_wire_PHASE_FINISHED) &&
         SteadyClock::now() < drain_deadline) {
    recorder.poll(std::chrono::milliseconds(20));
  }
  const auto seconds = [](SteadyClock::duration d) {
    return std::chrono::duration<double>(d).count();
  };
  RunTiming timing;
  timing.wall_seconds = seconds(SteadyClock::now() - wall_start);
  if (first_step_at) timing.startup_seconds = seconds(*first_step_at - wall_start);
  if (first_step_at && last_step_at)
    timing.stepping_seconds = seconds(*last_step_at - *first_step_at);
  if (options.progress && tty) std::cerr << "\n";
  if (recorder.states().size() != expected_states || recorder.links().size() != expected_links) {
    std::cerr << fmt::format(
        "platoon: run failed: recorded {} of {} vehicle states and {} of {} "
        "link events\n",
        recorder.states().size(), expected_states, recorder.links().size(), expected_links);
    return 1;
  }
  const LinkAccounting a = account(recorder.links());
  if (!recorder.status() || recorder.status()->phase != platoon_wire_PHASE_FINISHED ||
      recorder.status()->tx != a.tx || recorder.status()->unmodeled != a.unmodeled) {
    std::cerr << "platoon: run failed: the emulator's final accounting does not match the "
                 "recorded link events\n";
    return 1;
  }

  std::vector<core::StateRow> states = recorder.take_states();
  std::vector<core::LinkRow> links = recorder.take_links();
  const nlohmann::ordered_json summary =
      make_summary(scenario, states, links, timing, recorder.profile_switches());
  core::write_states_csv(options.out_dir / "states.csv", std::move(states));
  core::write_links_csv(options.out_dir / "links.csv", std::move(links));
  write_text(options.out_dir / "summary.json", summary.dump(2) + "\n");
  std::cout << human_summary(summary) << "\n  results in " << options.out_dir.string() << "\n";
  return 0;
}

}  // namespace platoon::launcher
