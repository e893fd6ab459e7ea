#include "platoon/launcher/recording.hpp"

#include <fmt/format.h>

#include <fstream>
#include <iostream>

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

bool recording_complete(const Recorder& recorder, const ExpectedRecords& expected) {
  return recorder.states().size() >= expected.states && recorder.links().size() >= expected.links &&
         recorder.status() && recorder.status()->phase == platoon_wire_PHASE_FINISHED;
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
  if (recorder.states().size() != expected.states || recorder.links().size() != expected.links) {
    std::cerr << fmt::format(
        "platoon: run failed: recorded {} of {} vehicle states and {} of {} link events\n",
        recorder.states().size(), expected.states, recorder.links().size(), expected.links);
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
