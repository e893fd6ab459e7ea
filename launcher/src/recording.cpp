#include "platoon/launcher/recording.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <iostream>

#include "platoon/dds/convert.hpp"
#include "platoon/dds/stop_signal.hpp"
#include "platoon/launcher/summary.hpp"

namespace platoon::launcher {
namespace {

using SteadyClock = std::chrono::steady_clock;

double seconds(SteadyClock::duration d) {
  return std::chrono::duration<double>(d).count();
}

}  // namespace

ExpectedRecords expected_records(const core::Scenario& scenario) {
  const std::size_t steps = scenario.steps();
  return ExpectedRecords{steps * scenario.vehicles, steps * scenario.links().size()};
}

namespace {
// States an absent agent never published are not expected. The step at which
// an agent died may have its Bsm but no state, so allow one per absence.
std::size_t states_expected(const Recorder& recorder, const ExpectedRecords& expected) {
  if (!recorder.status() || recorder.status()->absent_steps == 0) return expected.states;
  return expected.states - std::min<std::size_t>(expected.states, recorder.status()->absent_steps);
}

// The first few (vehicle, step) pairs without a state, for the error message.
std::string missing_states(const std::vector<core::StateRow>& states, unsigned vehicles,
                           std::size_t steps) {
  std::vector<bool> seen(vehicles * steps, false);
  for (const core::StateRow& row : states) {
    if (row.vehicle < vehicles && row.step < steps) seen[row.step * vehicles + row.vehicle] = true;
  }
  std::string text;
  std::size_t listed = 0;
  for (std::size_t i = 0; i < seen.size() && listed < 5; ++i) {
    if (seen[i]) continue;
    text +=
        fmt::format("{}vehicle {} step {}", listed++ == 0 ? "" : ", ", i % vehicles, i / vehicles);
  }
  return text;
}
}  // namespace

bool recording_complete(const Recorder& recorder, const ExpectedRecords& expected) {
  return recorder.states().size() >= states_expected(recorder, expected) &&
         recorder.links().size() >= expected.links && recorder.status() &&
         recorder.status()->phase == platoon_wire_PHASE_FINISHED;
}

void StepClock::note(const Recorder& recorder, std::size_t expected_states) {
  const auto now = SteadyClock::now();
  if (!first && !recorder.states().empty()) first = now;
  if (!last && recorder.states().size() >= expected_states) last = now;
}

int finish_recording(Recorder& recorder, const core::Scenario& scenario,
                     const std::filesystem::path& out_dir, SteadyClock::time_point wall_start,
                     const StepClock& steps) {
  const ExpectedRecords expected = expected_records(scenario);
  // Every writer waited for acknowledgements before exiting, so what is
  // missing now is really missing; allow a moment for the last takes.
  const auto drain_deadline = SteadyClock::now() + std::chrono::seconds(2);
  while (!recording_complete(recorder, expected) && SteadyClock::now() < drain_deadline) {
    recorder.poll(std::chrono::milliseconds(20));
  }
  RunTiming timing;
  timing.wall_seconds = seconds(SteadyClock::now() - wall_start);
  if (steps.first) timing.startup_seconds = seconds(*steps.first - wall_start);
  if (steps.first && steps.last) timing.stepping_seconds = seconds(*steps.last - *steps.first);
  // With absent agents (status().absent_steps > 0) fewer states are expected;
  // every recorded one is still checked (one per vehicle and step).
  const std::size_t min_states =
      states_expected(recorder, expected) -
      std::min<std::size_t>(
          states_expected(recorder, expected),
          recorder.status() && recorder.status()->absent_steps > 0 ? scenario.vehicles : 0);
  if (recorder.states().size() < min_states || recorder.states().size() > expected.states ||
      recorder.links().size() != expected.links) {
    std::cerr << fmt::format(
        "platoon: run failed: recorded {} of {} vehicle states and {} of {} link events\n",
        recorder.states().size(), expected.states, recorder.links().size(), expected.links);
    if (recorder.states().size() < expected.states) {
      std::cerr << "  no state from: "
                << missing_states(recorder.states(), scenario.vehicles, scenario.steps()) << "\n";
    }
    return 1;
  }
  const LinkAccounting a = account(recorder.links());
  if (!recorder.status() || recorder.status()->phase != platoon_wire_PHASE_FINISHED ||
      recorder.status()->tx != a.tx || recorder.status()->unmodeled != a.unmodeled ||
      recorder.status()->absent != a.absent) {
    std::cerr << "platoon: run failed: the emulator's final accounting does not match the "
                 "recorded link events\n";
    return 1;
  }
  std::vector<core::StateRow> states = recorder.take_states();
  std::vector<core::LinkRow> links = recorder.take_links();
  FaultCounters faults;
  faults.absent_steps = recorder.status()->absent_steps;
  faults.own_clock_steps = recorder.own_clock_steps();
  faults.emulator = dds::from_wire(recorder.status()->rejected);
  faults.agents = recorder.agents_rejected();
  faults.recorder = recorder.rejected();
  const nlohmann::ordered_json summary =
      make_summary(scenario, states, links, timing, recorder.profile_switches(), faults);
  std::filesystem::create_directories(out_dir);
  core::write_states_csv(out_dir / "states.csv", std::move(states));
  core::write_links_csv(out_dir / "links.csv", std::move(links));
  std::ofstream(out_dir / "summary.json") << summary.dump(2) << "\n";
  std::cout << human_summary(summary) << "\n  results in " << out_dir.string() << "\n";
  return 0;
}

int record_platoon(const RecordOptions& options) {
  const core::Scenario scenario = core::load_scenario(options.scenario_file);
  const ExpectedRecords expected = expected_records(scenario);
  Recorder recorder(options.domain_id, options.dds_config_xml);
  recorder.validate_for(scenario);
  std::cerr << fmt::format("[platoon record] {}: waiting for {} vehicles on DDS domain {}\n",
                           scenario.name, scenario.vehicles, options.domain_id);
  const auto wall_start = SteadyClock::now();
  const auto deadline = wall_start + std::chrono::seconds(options.timeout_s);
  StepClock steps;
  while (!recording_complete(recorder, expected)) {
    if (int sig = dds::stop_signal()) return 128 + sig;
    if (SteadyClock::now() > deadline) {
      std::cerr << fmt::format("platoon record: the run did not finish within {} s\n",
                               options.timeout_s);
      return 1;
    }
    if (recorder.poll(std::chrono::milliseconds(100)) > 0) steps.note(recorder, expected.states);
  }
  return finish_recording(recorder, scenario, options.out_dir, wall_start, steps);
}

}  // namespace platoon::launcher
