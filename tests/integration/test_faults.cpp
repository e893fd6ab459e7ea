// Faults a HIL bench must survive, with real processes (label "faults";
// domains 130-139 are this file's).
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <iostream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>

#include "../support/fault_table.hpp"
#include "../support/recorder_probe.hpp"
#include "platoon/core/records.hpp"
#include "platoon/core/scenario.hpp"
#include "platoon/dds/convert.hpp"
#include "platoon/dds/participant.hpp"
#include "platoon/dds/wire.hpp"
#include "platoon/launcher/child_process.hpp"
#include "platoon/launcher/run_platoon.hpp"
#include "process_support.hpp"

namespace platoon::test {
namespace {

using namespace std::chrono_literals;
using SteadyClock = std::chrono::steady_clock;

std::optional<int> wait_exit(launcher::ChildProcess& p, std::chrono::seconds limit) {
  const auto deadline = SteadyClock::now() + limit;
  std::optional<int> s;
  while (!(s = p.poll()) && SteadyClock::now() < deadline) std::this_thread::sleep_for(20ms);
  return s;
}

// Realtime: an agent that answers after the tick is a deadline miss on its
// links (unmodeled, reason deadline_miss); nobody waits for it.
std::filesystem::path data(const std::string& name) {
  return kSourceDir / "tests" / "integration" / "data" / name;
}

// The processes of one run started by hand, as docker compose does, with
// `platoon record` as the run's recorder (it writes summary.json). Each
// process gets the argv the launcher would give it (its own option table),
// with the run's --clock override when there is one.
struct Platoon {
  Platoon(const TempDir& dir, const std::string& scenario, const std::string& domain,
          bool record = true, std::optional<core::Clock> clock = std::nullopt)
      : dir_(dir.path()), scenario_(scenario), domain_(domain) {
    run_.scenario_file = scenario;
    run_.clock = clock;
    if (record) start_recorder();
    start_emulator(false);
    const unsigned n = core::load_scenario(scenario).vehicles;
    for (unsigned i = 0; i < n; ++i) agents.emplace_back(start_agent(i, false));
  }
  std::uint32_t domain_id() const { return static_cast<std::uint32_t>(std::stoul(domain_)); }
  void start_recorder() {
    std::vector<std::string> argv = {(kBinDir / "platoon").string(),
                                     "record",
                                     scenario_,
                                     "--out",
                                     out().string(),
                                     "--domain",
                                     domain_,
                                     "--timeout",
                                     "240"};
    if (run_.clock) argv.insert(argv.end(), {"--clock", core::to_string(*run_.clock)});
    recorder.emplace("record", argv, dir_ / "record.log");
  }
  void start_emulator(bool resume) {
    emulator::EmulatorOptions o = launcher::emulator_options_for(run_, domain_id(), {});
    o.resume = resume;
    std::vector<std::string> argv = {(kBinDir / "channel-emulator").string()};
    for (std::string& a : emulator::emulator_option_table().to_argv(o)) argv.push_back(a);
    emulator.emplace("emulator", argv, dir_ / (resume ? "emulator-resumed.log" : "emulator.log"));
  }
  launcher::ChildProcess start_agent(unsigned i, bool rejoin) {
    agent::AgentOptions o = launcher::agent_options_for(run_, i, domain_id(), {});
    o.rejoin = rejoin;
    std::vector<std::string> argv = {(kBinDir / "vehicle-agent").string()};
    for (std::string& a : agent::agent_option_table().to_argv(o)) argv.push_back(a);
    return launcher::ChildProcess(
        "agent", argv,
        dir_ / ("agent-" + std::to_string(i) + (rejoin ? "-rejoined" : "") + ".log"));
  }
  std::filesystem::path out() const { return dir_ / "out"; }
  std::filesystem::path log(const std::string& name) const { return dir_ / (name + ".log"); }
  nlohmann::json summary() const {
    return nlohmann::json::parse(read_file(out() / "summary.json"));
  }
  // A lockstep run goes as fast as the machine does, so "well into the run"
  // is a number of steps, read from the recorder's checkpoint (written once
  // a second, by rename), not a time.
  bool wait_for_recorded_steps(std::uint64_t steps, std::chrono::seconds limit) const {
    const auto deadline = std::chrono::steady_clock::now() + limit;
    while (std::chrono::steady_clock::now() < deadline) {
      if (std::filesystem::exists(out() / "summary.json") &&
          summary()["recording"]["steps_recorded"].get<std::uint64_t>() >= steps) {
        return true;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    return false;
  }

  std::filesystem::path dir_;
  std::string scenario_, domain_;
  launcher::RunOptions run_;
  std::optional<launcher::ChildProcess> recorder, emulator;
  std::vector<launcher::ChildProcess> agents;
};

bool exited_ok(const std::optional<int>& status) {
  return status && WIFEXITED(*status) && WEXITSTATUS(*status) == 0;
}

std::uint64_t count(const nlohmann::json& summary, const char* key) {
  return summary[key].get<std::uint64_t>();
}

// Every BSM at every receiver: delivered, erased, unmodeled or absent.
void expect_exact_accounting(const nlohmann::json& s, std::size_t link_rows) {
  EXPECT_EQ(count(s, "tx"), count(s, "delivered") + count(s, "erased") +
                                count(s, "unmodeled_loss") + count(s, "absent"));
  EXPECT_EQ(count(s, "tx"), link_rows);
}

void expect_finite(const std::vector<core::StateRow>& states) {
  for (const core::StateRow& r : states) {
    ASSERT_TRUE(std::isfinite(r.x_m) && std::isfinite(r.v_mps) && std::isfinite(r.a_mps2) &&
                std::isfinite(r.u_mps2))
        << "vehicle " << r.vehicle << " step " << r.step;
  }
}

// Largest |x_{i-1} - x_i - r| of followers other than `except` over the
// steps where both are recorded, and the same at the last step.
struct Spacing {
  double max_m = 0.0, last_m = 0.0;
};
Spacing spacing_errors(const std::vector<core::StateRow>& states, double gap_m, unsigned except) {
  std::map<std::uint32_t, std::map<unsigned, double>> x;
  for (const core::StateRow& r : states) x[r.step][r.vehicle] = r.x_m;
  Spacing s;
  for (const auto& [step, at] : x) {
    double worst = 0.0;
    for (const auto& [i, xi] : at) {
      if (i == 0 || i == except || !at.contains(i - 1)) continue;
      worst = std::max(worst, std::abs(at.at(i - 1) - xi - gap_m));
    }
    s.max_m = std::max(s.max_m, worst);
    s.last_m = worst;
  }
  return s;
}

// Lockstep: an agent killed mid-run is declared absent after 1000 ms of
// silence; the others go on without it, and a restarted agent (--rejoin)
// continues from the world's state of its vehicle.
TEST(Faults, KilledAgentIsAbsentAfterOneSecondOthersContinueAndItRejoins) {
  FaultRow fault_row("agent killed (SIGKILL) mid-run, restarted with --rejoin",
                     "lockstep, 5 vehicles: kill vehicle-agent 2, restart it 0.5 s later",
                     "absent after 1000 ms, the others continue stable, it rejoins and its rows "
                     "resume; no NaN, tx = delivered + erased + unmodeled + absent, unmodeled 0",
                     "survived");
  TempDir dir("kill-rejoin");
  const std::string scenario = data("long-lockstep.textproto").string();
  Platoon p(dir, scenario, "131");
  ASSERT_TRUE(p.wait_for_recorded_steps(1000, 60s)) << read_file(p.log("record"));
  ASSERT_FALSE(p.emulator->poll()) << "the run ended before the kill";
  ASSERT_EQ(kill(p.agents[2].pid(), SIGKILL), 0);
  ASSERT_TRUE(wait_exit(p.agents[2], 5s));
  std::this_thread::sleep_for(500ms);
  launcher::ChildProcess rejoined = p.start_agent(2, true);

  ASSERT_TRUE(exited_ok(wait_exit(*p.recorder, 240s))) << read_file(p.log("record"));
  EXPECT_TRUE(exited_ok(wait_exit(*p.emulator, 10s))) << read_file(p.log("emulator"));
  EXPECT_TRUE(exited_ok(wait_exit(rejoined, 10s))) << read_file(p.log("agent-2-rejoined"));
  for (unsigned i : {0u, 1u, 3u, 4u}) {
    EXPECT_TRUE(exited_ok(wait_exit(p.agents[i], 10s))) << "agent " << i;
  }
  const std::string emulator_log = read_file(p.log("emulator"));
  EXPECT_NE(emulator_log.find("vehicle 2 absent: no Bsm for 1000 ms"), std::string::npos)
      << emulator_log;
  EXPECT_NE(emulator_log.find("vehicle 2 rejoins"), std::string::npos) << emulator_log;
  EXPECT_NE(read_file(p.log("agent-2-rejoined")).find("rejoined at step"), std::string::npos);

  const nlohmann::json s = p.summary();
  const auto links = core::read_links_csv(p.out() / "links.csv");
  expect_exact_accounting(s, links.size());
  EXPECT_EQ(count(s, "unmodeled_loss"), 0u) << "lockstep: nothing unmodeled";
  EXPECT_GT(count(s, "absent"), 0u);
  std::uint64_t absent_rows = 0;
  for (const core::LinkRow& r : links) {
    if (r.outcome != core::LinkOutcome::Absent) continue;
    ++absent_rows;
    EXPECT_EQ(r.sender, 2u);
    EXPECT_EQ(r.reason, core::LossReason::SenderAbsent);
  }
  EXPECT_EQ(absent_rows, count(s, "absent"));

  const auto states = core::read_states_csv(p.out() / "states.csv");
  expect_finite(states);
  // Vehicle 2's rows stop at the kill and resume at the rejoin, to the end.
  std::vector<std::uint32_t> steps_of_2;
  for (const core::StateRow& r : states) {
    if (r.vehicle == 2) steps_of_2.push_back(r.step);
  }
  const core::Scenario sc = core::load_scenario(scenario);
  ASSERT_FALSE(steps_of_2.empty());
  EXPECT_EQ(steps_of_2.back(), sc.steps() - 1) << "the rejoined agent ran to the end";
  std::size_t gap_at = 0;  // index of the first row after the absence
  for (std::size_t i = 1; i < steps_of_2.size(); ++i) {
    if (steps_of_2[i] == steps_of_2[i - 1] + 1) continue;
    EXPECT_EQ(gap_at, 0u) << "one absence, a second one at step " << steps_of_2[i];
    gap_at = i;
  }
  ASSERT_GT(gap_at, 0u) << "vehicle 2's rows show no absence";
  const std::uint32_t last_row_before = steps_of_2[gap_at - 1];
  const std::uint32_t first_row_after = steps_of_2[gap_at];
  // The steps the emulator decided without vehicle 2's Bsm: one run of them.
  std::set<std::uint32_t> absent_steps;
  for (const core::LinkRow& r : links) {
    if (r.outcome == core::LinkOutcome::Absent) absent_steps.insert(r.step);
  }
  ASSERT_FALSE(absent_steps.empty());
  const std::uint32_t first_absent = *absent_steps.begin();
  const std::uint32_t last_absent = *absent_steps.rbegin();
  EXPECT_EQ(absent_steps.size(), last_absent - first_absent + 1u) << "contiguous";
  EXPECT_EQ(absent_steps.size(), count(s, "absent_steps"));
  // Killed after its state for step j - 1: absent from j. Killed after Bsm(j)
  // reached the emulator but before its state for j: step j was decided with
  // it and has no row, absent from j + 1.
  EXPECT_GE(first_absent, last_row_before + 1u);
  EXPECT_LE(first_absent, last_row_before + 2u);
  // The rejoin step is decided without its Bsm (absent) and its RxFrame
  // resumes the agent, which steps it: absent and with a row.
  EXPECT_EQ(first_row_after, last_absent) << "it resumes at the step the emulator names";
  // So every vehicle has a row at every step but vehicle 2 while absent, plus
  // the rejoin step, minus the step it may have died in.
  const std::uint64_t died_between_bsm_and_state = first_absent - (last_row_before + 1u);
  EXPECT_EQ(states.size() + count(s, "absent_steps"),
            sc.steps() * 5u + 1u - died_between_bsm_and_state);
  const Spacing e = spacing_errors(states, sc.desired_gap_m, 2);
  std::cout << "absent " << count(s, "absent") << " BSMs over " << count(s, "absent_steps")
            << " steps; others' spacing error max " << e.max_m << " m, at the end " << e.last_m
            << " m; killed between Bsm and state: " << died_between_bsm_and_state << "\n";
  EXPECT_LT(e.max_m, 0.5 * sc.desired_gap_m) << "the others' spacing errors stay bounded";
  EXPECT_LT(e.last_m, 0.5) << "and settle";
}

// Realtime: while the channel emulator is gone the agents keep driving on
// their own clock (radar dead-reckoned, BSMs ageing out: radar-only control);
// an emulator restarted with --resume picks them up where they are.
TEST(Faults, RealtimeEmulatorKilledAgentsDriveOnTheirOwnClockAndResume) {
  FaultRow fault_row("channel emulator killed (SIGKILL) mid-run, restarted with --resume",
                     "realtime, 5 vehicles, 10 s: kill the emulator at ~3 s, restart it 1.5 s "
                     "later",
                     "agents step on their own clock with dead-reckoned radar (recorded as "
                     "own-clock steps), no crash, no NaN, a state for every vehicle and step; "
                     "the emulator resumes and the run finishes",
                     "survived");
  TempDir dir("emulator-own-clock");
  const std::uint32_t domain = 132;
  const std::string scenario = data("realtime-restart.textproto").string();
  const core::Scenario sc = core::load_scenario(scenario);
  RecorderProbe recorder(domain, dds::loopback_config_xml(), &sc);
  Platoon p(dir, scenario, std::to_string(domain), false);
  const auto poll_until = [&](const std::function<bool()>& done, std::chrono::milliseconds limit) {
    const auto deadline = SteadyClock::now() + limit;
    while (!done() && SteadyClock::now() < deadline) recorder.poll(20ms);
    return done();
  };
  ASSERT_TRUE(poll_until([&] { return recorder.states().size() >= 5u * 30; }, 60s));
  ASSERT_EQ(kill(p.emulator->pid(), SIGKILL), 0);
  ASSERT_TRUE(wait_exit(*p.emulator, 5s));
  const std::size_t at_kill = recorder.states().size();
  poll_until([] { return false; }, 1s);
  EXPECT_GT(recorder.states().size(), at_kill + 5u * 3) << "the agents go on without it";
  poll_until([] { return false; }, 500ms);
  p.start_emulator(true);
  ASSERT_TRUE(poll_until(
      [&] {
        return std::all_of(p.agents.begin(), p.agents.end(),
                           [](launcher::ChildProcess& a) { return a.poll().has_value(); });
      },
      60s));
  for (unsigned i = 0; i < 5; ++i) {
    EXPECT_TRUE(exited_ok(p.agents[i].poll())) << read_file(p.log("agent-" + std::to_string(i)));
    const std::string log = read_file(p.log("agent-" + std::to_string(i)));
    EXPECT_NE(log.find("on the own clock, radar dead-reckoned"), std::string::npos) << log;
    EXPECT_NE(log.find("RxFrames again"), std::string::npos) << log;
  }
  EXPECT_TRUE(exited_ok(wait_exit(*p.emulator, 10s))) << read_file(p.log("emulator-resumed"));
  poll_until([] { return false; }, 500ms);

  const auto& states = recorder.states();
  expect_finite(states);
  EXPECT_EQ(states.size(), sc.steps() * 5u) << "every vehicle at every step, emulator or not";
  EXPECT_GE(recorder->own_clock_steps(), 5u * 10) << "about 1.5 s on the own clock";
  EXPECT_EQ(recorder->rejected().total(), 0u);
  const Spacing e = spacing_errors(states, sc.desired_gap_m, 99);
  std::cout << "own-clock steps " << recorder->own_clock_steps() << "; spacing error max "
            << e.max_m << " m, at the end " << e.last_m << " m\n";
  EXPECT_LT(e.max_m, 0.5 * sc.desired_gap_m) << "no collision course";
}

// The run's --clock override reaches every process: a lockstep scenario run
// on the realtime clock, its emulator killed, and the agents drive on their
// own clock as realtime agents do (lockstep agents would wait for frames).
TEST(Faults, ClockOverrideReachesTheAgentsWhoDriveOnTheirOwnClockWhenTheEmulatorDies) {
  TempDir dir("clock-override");
  const std::string scenario = data("lockstep-restart.textproto").string();
  ASSERT_EQ(core::load_scenario(scenario).clock, core::Clock::Lockstep);
  Platoon p(dir, scenario, "135", true, core::Clock::Realtime);
  std::this_thread::sleep_for(4s);  // discovery and ~3 s of the run
  ASSERT_FALSE(p.emulator->poll()) << "the run ended before the kill";
  ASSERT_EQ(kill(p.emulator->pid(), SIGKILL), 0);
  ASSERT_TRUE(wait_exit(*p.emulator, 5s));
  std::this_thread::sleep_for(1500ms);
  p.start_emulator(true);
  ASSERT_TRUE(exited_ok(wait_exit(*p.recorder, 120s))) << read_file(p.log("record"));
  for (unsigned i = 0; i < 5; ++i) {
    EXPECT_TRUE(exited_ok(wait_exit(p.agents[i], 10s)));
    const std::string log = read_file(p.log("agent-" + std::to_string(i)));
    EXPECT_NE(log.find("on the own clock, radar dead-reckoned"), std::string::npos) << log;
  }
  const nlohmann::json s = p.summary();
  EXPECT_EQ(s["clock"], "realtime") << "the recorder got the override too";
  EXPECT_GE(count(s, "own_clock_steps"), 5u * 10) << "about 1.5 s on the own clock";
  EXPECT_TRUE(s["recording"]["complete"].get<bool>()) << s.dump(2);
  EXPECT_GT(s["recording"]["channel_outage_steps"].get<std::uint64_t>(), 5u)
      << "the steps nobody decided are counted, with states and without link rows";
  EXPECT_EQ(core::read_states_csv(p.out() / "states.csv").size(),
            core::load_scenario(scenario).steps() * 5u)
      << "every vehicle at every step, emulator or not";
}

// `platoon record` of a platoon whose agent is killed: it finishes on both
// clocks, with and without a rejoin, and its files hold every state that was
// published (the emulator's per-step sender status tells which must be
// there). The realtime steps between the kill and the absence are deadline
// misses, not absent steps: the recorder used to wait for their states forever.
struct RecordKilledAgent {
  const char* scenario;
  bool rejoin;
};
class RecordKilledAgentTest : public ::testing::TestWithParam<RecordKilledAgent> {};

TEST_P(RecordKilledAgentTest, TheRecordingCompletesWithEveryPublishedState) {
  const RecordKilledAgent c = GetParam();
  const bool realtime = std::string(c.scenario).find("realtime") != std::string::npos;
  FaultRow fault_row(fmt::format("agent killed (SIGKILL) under `platoon record`, {}{}",
                                 realtime ? "realtime" : "lockstep",
                                 c.rejoin ? ", restarted with --rejoin" : ", not restarted"),
                     "5 vehicles started by hand as in compose; kill vehicle-agent 2 mid-run",
                     "the recorder finishes (exit 0) and writes every state that was published; "
                     "summary.json counts the ones the dead agent never published",
                     "survived");
  TempDir dir(c.rejoin ? "record-kill-rejoin" : "record-kill");
  const std::string scenario = data(c.scenario).string();
  const core::Scenario sc = core::load_scenario(scenario);
  const std::string domain = std::to_string(136 + (realtime ? 1 : 0) + (c.rejoin ? 2 : 0));
  Platoon p(dir, scenario, domain);
  if (realtime) {
    std::this_thread::sleep_for(4s);
  } else {
    ASSERT_TRUE(p.wait_for_recorded_steps(1000, 60s)) << read_file(p.log("record"));
  }
  ASSERT_FALSE(p.emulator->poll()) << "the run ended before the kill";
  ASSERT_EQ(kill(p.agents[2].pid(), SIGKILL), 0);
  ASSERT_TRUE(wait_exit(p.agents[2], 5s));
  std::optional<launcher::ChildProcess> rejoined;
  if (c.rejoin) {
    std::this_thread::sleep_for(1500ms);  // declared absent first
    rejoined.emplace(p.start_agent(2, true));
  }
  ASSERT_TRUE(exited_ok(wait_exit(*p.recorder, 240s))) << read_file(p.log("record"));
  EXPECT_TRUE(exited_ok(wait_exit(*p.emulator, 10s))) << read_file(p.log("emulator"));
  if (rejoined) {
    EXPECT_TRUE(exited_ok(wait_exit(*rejoined, 10s)));
  }
  const nlohmann::json s = p.summary();
  ASSERT_TRUE(s["recording"]["complete"].get<bool>()) << s.dump(2);
  EXPECT_EQ(s["recording"]["steps_recorded"], sc.steps());
  EXPECT_EQ(s["recording"]["states_lost"], 0);
  EXPECT_GT(s["recording"]["states_not_published"].get<std::uint64_t>(), 0u);
  EXPECT_GT(count(s, "absent_steps"), 0u);
  const auto links = core::read_links_csv(p.out() / "links.csv");
  expect_exact_accounting(s, links.size());
  EXPECT_EQ(links.size(), sc.steps() * sc.links().size());
  const auto states = core::read_states_csv(p.out() / "states.csv");
  expect_finite(states);
  EXPECT_EQ(states.size() + s["recording"]["states_not_published"].get<std::size_t>(),
            sc.steps() * sc.vehicles)
      << "every (vehicle, step) is recorded or counted as never published";
  std::uint32_t last_of_2 = 0;
  for (const core::StateRow& r : states) {
    if (r.vehicle == 2) last_of_2 = std::max(last_of_2, r.step);
  }
  if (c.rejoin) {
    EXPECT_EQ(last_of_2, sc.steps() - 1) << "the rejoined agent ran to the end";
  } else {
    // Where the kill fell depends on the machine's speed (a lockstep step
    // takes a fraction of a millisecond), so the absence the emulator
    // recorded says where it was: nothing of vehicle 2 after it, and it
    // lasts to the end of the run.
    std::set<std::uint32_t> absent_steps;
    for (const core::LinkRow& r : links) {
      if (r.outcome == core::LinkOutcome::Absent && r.sender == 2) absent_steps.insert(r.step);
    }
    ASSERT_FALSE(absent_steps.empty());
    const std::uint32_t first_absent = *absent_steps.begin();
    std::cout << "vehicle 2's last state at step " << last_of_2 << ", absent from step "
              << first_absent << " of " << sc.steps() << "\n";
    EXPECT_GT(first_absent, last_of_2) << "nothing of vehicle 2 after the kill";
    EXPECT_EQ(absent_steps.size(), sc.steps() - first_absent) << "absent to the end";
    if (!realtime) {
      // Absent from the step after its last state, or one later when it died
      // between its Bsm and its state (see the rejoin test above).
      EXPECT_LE(first_absent, last_of_2 + 2u);
    }
  }
  if (!realtime) {
    EXPECT_EQ(count(s, "unmodeled_loss"), 0u) << "lockstep: nothing unmodeled";
  }
}

INSTANTIATE_TEST_SUITE_P(BothClocks, RecordKilledAgentTest,
                         ::testing::Values(RecordKilledAgent{"realtime-restart.textproto", false},
                                           RecordKilledAgent{"realtime-restart.textproto", true},
                                           RecordKilledAgent{"long-lockstep.textproto", false}),
                         [](const ::testing::TestParamInfo<RecordKilledAgent>& param) {
                           return std::string(std::string(param.param.scenario).find("realtime") !=
                                                      std::string::npos
                                                  ? "Realtime"
                                                  : "Lockstep") +
                                  (param.param.rejoin ? "Rejoin" : "NoRejoin");
                         });

// `platoon record` SIGKILLed mid-run (nothing can be written at death): the
// files it streamed end with whole steps, and the summary of its last
// checkpoint (once a second) says the recording is incomplete and how far
// it went.
TEST(Faults, KilledRecorderLeavesWholeStepsAndASummarySayingHowFar) {
  FaultRow fault_row("recorder killed (SIGKILL) mid-run",
                     "lockstep, 5 vehicles under `platoon record`; kill the recorder once its "
                     "checkpoint shows 1000 steps",
                     "states.csv and links.csv end with whole steps from step 0 on; "
                     "summary.json (its last checkpoint) says incomplete, how many steps, and "
                     "accounts for exactly the link rows of those steps",
                     "survived");
  TempDir dir("kill-recorder");
  const std::string scenario = data("long-lockstep.textproto").string();
  const core::Scenario sc = core::load_scenario(scenario);
  Platoon p(dir, scenario, "134");
  ASSERT_TRUE(p.wait_for_recorded_steps(1000, 60s)) << read_file(p.log("record"));
  ASSERT_FALSE(p.emulator->poll()) << "the run ended before the kill";
  ASSERT_FALSE(p.recorder->poll()) << read_file(p.log("record"));
  ASSERT_EQ(kill(p.recorder->pid(), SIGKILL), 0);
  ASSERT_TRUE(wait_exit(*p.recorder, 5s));

  for (const char* file : {"states.csv", "links.csv"}) {
    const std::string text = read_file(p.out() / file);
    ASSERT_FALSE(text.empty()) << file;
    EXPECT_EQ(text.back(), '\n') << file << " ends in the middle of a line";
  }
  const auto states = core::read_states_csv(p.out() / "states.csv");
  const auto links = core::read_links_csv(p.out() / "links.csv");
  const std::size_t n = sc.vehicles, m = sc.links().size();
  ASSERT_FALSE(states.empty());
  ASSERT_EQ(states.size() % n, 0u) << "a step with some of its vehicles";
  ASSERT_EQ(links.size() % m, 0u) << "a step with some of its links";
  const std::size_t steps = states.size() / n, link_steps = links.size() / m;
  for (std::size_t i = 0; i < states.size(); ++i) {
    ASSERT_EQ(states[i].step, i / n) << "states.csv row " << i;
  }
  for (std::size_t i = 0; i < links.size(); ++i) {
    ASSERT_EQ(links[i].step, i / m) << "links.csv row " << i;
  }
  EXPECT_LT(steps, sc.steps()) << "the run was not over";

  const nlohmann::json s = p.summary();
  EXPECT_FALSE(s["recording"]["complete"].get<bool>()) << s.dump(2);
  EXPECT_EQ(s["recording"]["ended"], "recording") << s.dump(2);
  const auto at_checkpoint = s["recording"]["steps_recorded"].get<std::size_t>();
  EXPECT_GT(at_checkpoint, 0u);
  EXPECT_LE(at_checkpoint, std::min(steps, link_steps))
      << "the summary never claims more than the files hold";
  EXPECT_EQ(count(s, "tx"), at_checkpoint * m) << "the accounting is that of its steps";
  EXPECT_EQ(count(s, "tx"), count(s, "delivered") + count(s, "erased") +
                                count(s, "unmodeled_loss") + count(s, "absent"));
  p.emulator->terminate();
  for (auto& agent : p.agents) agent.terminate();
}

// A rogue participant on the run's domain writes malformed, unknown,
// replayed and far-future samples on every topic the processes read. Each is
// dropped and counted; the run is byte-identical to the clean reference.
// (A well-formed forgery passes these checks: that is DDS Security's part.)
TEST(Faults, RogueParticipantSamplesAreDroppedCountedAndNeverApplied) {
  FaultRow fault_row("rogue DDS participant on the run's domain",
                     "lockstep: Bsm, RxFrame, VehicleState, LinkEventBatch with NaN, unknown "
                     "ids, replayed and far-future sequence numbers, wrong link sets (15 samples)",
                     "every one dropped and counted by the emulator, the agent, the recorder; "
                     "states.csv and links.csv byte-identical to the clean reference",
                     "refused, nothing applied");
  TempDir dir("rogue");
  const std::uint32_t domain = 133;
  const std::string scenario = data("long-lockstep.textproto").string();
  const core::Scenario sc = core::load_scenario(scenario);
  dds::Participant rogue(domain, dds::loopback_config_xml());
  dds::TopicWriter<dds::topics::Bsm> bsm(rogue);
  dds::TopicWriter<dds::topics::RxFrame> rx(rogue, 3u);
  dds::TopicWriter<dds::topics::VehicleState> state(rogue);
  dds::TopicWriter<dds::topics::LinkEvents> link(rogue);
  dds::TopicReader<dds::topics::RunStatus> status(rogue);

  Platoon p(dir, scenario, std::to_string(domain));
  // Into the run (the emulator reports its step every 10 steps).
  std::uint32_t at_step = 0;
  for (int i = 0; i < 600 && at_step < 200; ++i) {
    ASSERT_GE(status.take_each([&](const platoon_wire_RunStatus& st) { at_step = st.step; }), 0);
    std::this_thread::sleep_for(50ms);
  }
  ASSERT_GE(at_step, 200u) << read_file(p.log("emulator"));
  ASSERT_GE(bsm.matched(), 1u);
  ASSERT_GE(rx.matched(), 1u);
  ASSERT_GE(state.matched(), 1u);
  ASSERT_GE(link.matched(), 1u);
  constexpr std::uint32_t kFar = 4'000'000'000u;
  const double nan = std::numeric_limits<double>::quiet_NaN();

  auto bsm_of = [&](unsigned sender, std::uint32_t seq, double x) {
    platoon_wire_Bsm b = dds::to_wire(core::BsmInfo{sender, seq, x, 20.0, 0.0}, sc.step_s);
    return b;
  };
  ASSERT_EQ(bsm.write(bsm_of(1, at_step + 1, nan)), 0);   // non-finite
  ASSERT_EQ(bsm.write(bsm_of(77, at_step + 1, 0.0)), 0);  // unknown id
  ASSERT_EQ(bsm.write(bsm_of(2, 0, 0.0)), 0);             // replayed
  ASSERT_EQ(bsm.write(bsm_of(3, kFar, 0.0)), 0);          // out of window

  std::vector<platoon_wire_DeliveredBsm> storage;
  auto frame_of = [&](unsigned receiver, std::uint32_t step, double gap,
                      std::vector<core::BsmInfo> delivered) {
    core::RxContent c{step, core::RadarMeasurement{gap, 0.0}, std::move(delivered)};
    return dds::to_wire(receiver, c, sc.step_s, storage);
  };
  ASSERT_EQ(rx.write(frame_of(3, at_step + 1, nan, {})), 0);   // non-finite
  ASSERT_EQ(rx.write(frame_of(9, at_step + 1, 25.0, {})), 0);  // unknown receiver
  ASSERT_EQ(rx.write(frame_of(3, at_step + 1, 25.0, {core::BsmInfo{42, at_step, 0, 0, 0}})),
            0);                                         // unknown sender
  ASSERT_EQ(rx.write(frame_of(3, 0, 25.0, {})), 0);     // replayed
  ASSERT_EQ(rx.write(frame_of(3, kFar, 25.0, {})), 0);  // out of window

  ASSERT_EQ(state.write(dds::to_wire(core::StateRow{at_step + 1, 66, 0, 0, 0, 0})), 0);
  ASSERT_EQ(state.write(dds::to_wire(core::StateRow{0, 1, 0, 0, 0, 0})), 0);  // replayed
  ASSERT_EQ(state.write(dds::to_wire(core::StateRow{kFar, 1, nan, 0, 0, 0})), 0);

  std::vector<core::LinkRow> rows;
  for (const core::LinkId& l : sc.links()) {
    rows.push_back(core::LinkRow{kFar, l.sender, l.receiver, kFar, core::LinkOutcome::Delivered,
                                 core::LossReason::None, 0, nan});
  }
  std::vector<platoon_wire_LinkEvent> events;
  for (const core::LinkRow& r : rows) events.push_back(dds::to_wire(r));
  platoon_wire_LinkEventBatch batch{};
  batch.step = kFar;
  batch.events._buffer = events.data();
  batch.events._length = batch.events._maximum = static_cast<uint32_t>(events.size());
  ASSERT_EQ(link.write(batch), 0);  // non-finite distance
  batch.events._length = 1;
  ASSERT_EQ(link.write(batch), 0);  // not the run's link set
  batch.step = 0;
  batch.events._length = batch.events._maximum;
  ASSERT_EQ(link.write(batch), 0);  // replayed step
  for (dds_return_t rc : {bsm.wait_for_acks(DDS_SECS(10)), rx.wait_for_acks(DDS_SECS(10)),
                          state.wait_for_acks(DDS_SECS(10)), link.wait_for_acks(DDS_SECS(10))}) {
    EXPECT_EQ(rc, 0);
  }

  ASSERT_TRUE(exited_ok(wait_exit(*p.recorder, 240s))) << read_file(p.log("record"));
  EXPECT_TRUE(exited_ok(wait_exit(*p.emulator, 10s))) << read_file(p.log("emulator"));
  for (auto& agent : p.agents) EXPECT_TRUE(exited_ok(wait_exit(agent, 10s)));
  const CommandResult ref = run_command({(kBinDir / "platoon").string(), "simulate", scenario,
                                         "--out", (dir.path() / "ref").string()},
                                        120s, dir.path() / "ref.log");
  ASSERT_EQ(ref.exit_code, 0) << ref.output;
  for (const char* file : {"states.csv", "links.csv"}) {
    EXPECT_TRUE(read_file(p.out() / file) == read_file(dir.path() / "ref" / file))
        << file << " differs from the clean reference";
  }
  const nlohmann::json r = p.summary()["rejected_samples"];
  const nlohmann::json expected = nlohmann::json::parse(R"({
    "emulator": {"non_finite": 1, "unknown_id": 1, "replayed": 1, "out_of_window": 1, "malformed": 0},
    "agents":   {"non_finite": 1, "unknown_id": 2, "replayed": 1, "out_of_window": 1, "malformed": 0},
    "recorder": {"non_finite": 2, "unknown_id": 1, "replayed": 2, "out_of_window": 0, "malformed": 1}
  })");
  EXPECT_EQ(r, expected) << r.dump(2);
  EXPECT_NE(read_file(p.log("emulator"))
                .find("rejected Bsms: non-finite 1 unknown id 1 replayed 1 out of window 1"),
            std::string::npos);
  EXPECT_NE(read_file(p.log("agent-3"))
                .find("rejected frames: non-finite 1 unknown id 2 replayed 1 out of window 1"),
            std::string::npos);
}

TEST(Faults, SlowAgentInRealtimeIsCountedAsDeadlineMissAndNobodyWaits) {
  FaultRow fault_row("slow agent (150 ms late every step)", "realtime, 5 vehicles, 3 s",
                     "the first two steps wait for everybody (the clock starts then); from the "
                     "first tick on its late BSMs are unmodeled deadline misses, the emulator "
                     "keeps its 100 ms ticks, nobody waits",
                     "survived");
  TempDir dir("slow");
  const std::string domain = "130";
  const std::string scenario =
      (kSourceDir / "tests" / "integration" / "data" / "realtime-slow.textproto").string();
  launcher::ChildProcess recorder(
      "record",
      {(kBinDir / "platoon").string(), "record", scenario, "--out", (dir.path() / "out").string(),
       "--domain", domain, "--timeout", "60"},
      dir.path() / "record.log");
  const auto start = SteadyClock::now();
  launcher::ChildProcess emulator("emulator",
                                  {(kBinDir / "channel-emulator").string(), "--scenario", scenario,
                                   "--domain", domain, "--expect-recorders", "1"},
                                  dir.path() / "emulator.log");
  std::vector<launcher::ChildProcess> agents;
  for (int i = 0; i < 5; ++i) {
    std::vector<std::string> argv = {(kBinDir / "vehicle-agent").string(),
                                     "--scenario",
                                     scenario,
                                     "--id",
                                     std::to_string(i),
                                     "--domain",
                                     domain,
                                     "--expect-recorders",
                                     "1"};
    if (i == 1) argv.insert(argv.end(), {"--extra-delay-ms", "150"});
    agents.emplace_back("agent", argv, dir.path() / ("agent-" + std::to_string(i) + ".log"));
  }
  const auto emulator_status = wait_exit(emulator, 30s);
  const double emulator_seconds = std::chrono::duration<double>(SteadyClock::now() - start).count();
  ASSERT_TRUE(emulator_status && WIFEXITED(*emulator_status) && WEXITSTATUS(*emulator_status) == 0)
      << read_file(dir.path() / "emulator.log");
  // 30 ticks of 100 ms after discovery; the slow agent alone needs 4.5 s.
  EXPECT_LT(emulator_seconds, 3.0 + 3.0) << "the emulator waited for the slow agent";
  const auto record_status = wait_exit(recorder, 60s);
  ASSERT_TRUE(record_status && WIFEXITED(*record_status) && WEXITSTATUS(*record_status) == 0)
      << read_file(dir.path() / "record.log");

  const auto summary = nlohmann::json::parse(read_file(dir.path() / "out" / "summary.json"));
  const std::uint64_t unmodeled = summary["unmodeled_loss"];
  EXPECT_GT(unmodeled, 10u) << "most of vehicle 1's BSMs miss their tick";
  EXPECT_EQ(count(summary, "absent"), 0u) << "slow is not gone";
  EXPECT_EQ(summary["tx"].get<std::uint64_t>(), summary["delivered"].get<std::uint64_t>() +
                                                    summary["erased"].get<std::uint64_t>() +
                                                    unmodeled);
  std::uint64_t seen = 0, missed_at_step_2 = 0;
  for (const core::LinkRow& row : core::read_links_csv(dir.path() / "out" / "links.csv")) {
    if (row.outcome != core::LinkOutcome::Unmodeled) continue;
    ++seen;
    EXPECT_EQ(row.sender, 1u) << "only the slow agent's BSMs are late";
    EXPECT_EQ(row.reason, core::LossReason::DeadlineMiss);
    // The wall clock starts once every agent has answered its first frame:
    // steps 0 and 1 wait for everybody, step 2 is the first tick.
    EXPECT_GE(row.step, 2u) << "a deadline miss before the clock started, " << row.sender << "->"
                            << row.receiver;
    if (row.step == 2) ++missed_at_step_2;
  }
  EXPECT_GT(missed_at_step_2, 0u) << "the first tick does not wait for the slow agent";
  EXPECT_EQ(seen, unmodeled);
  EXPECT_NE(read_file(dir.path() / "emulator.log").find("deadline misses"), std::string::npos);
}

}  // namespace
}  // namespace platoon::test
