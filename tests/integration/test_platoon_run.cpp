// Integration tests: the launcher, the channel emulator and the vehicle agents
// as real processes over Cyclone DDS on loopback. Each test has a DDS domain of
// its own so that ctest can run them in parallel.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <thread>

#include "../support/chi_square.hpp"
#include "../support/fault_table.hpp"
#include "platoon/core/channel_world.hpp"
#include "platoon/core/records.hpp"
#include "platoon/core/scenario.hpp"
#include "platoon/launcher/child_process.hpp"
#include "process_support.hpp"

namespace platoon::test {
namespace {

using namespace std::chrono_literals;

std::filesystem::path scenario(const std::string& name) {
  return kSourceDir / "scenarios" / (name + ".textproto");
}
std::filesystem::path test_data(const std::string& name) {
  return kSourceDir / "tests" / "integration" / "data" / (name + ".textproto");
}

nlohmann::json summary_of(const std::filesystem::path& out) {
  return nlohmann::json::parse(read_file(out / "summary.json"));
}

class PaperScenario : public ::testing::TestWithParam<std::pair<std::string, int>> {};

TEST_P(PaperScenario, RunsToCompletionWithExactAccounting) {
  const auto& [name, domain] = GetParam();
  TempDir dir("paper-" + name);
  const CommandResult r = platoon_run(scenario(name), dir.path() / "out", domain);
  ASSERT_EQ(r.exit_code, 0) << r.output;

  const core::Scenario s = core::load_scenario(scenario(name));
  const nlohmann::json summary = summary_of(dir.path() / "out");
  EXPECT_EQ(summary["vehicles"], 5);
  EXPECT_EQ(summary["steps"], s.steps());
  EXPECT_EQ(summary["unmodeled_loss"], 0) << "lockstep runs have no unmodeled loss";
  const std::uint64_t tx = summary["tx"];
  EXPECT_EQ(tx, s.steps() * 6u) << "6 comm links, one BSM each per step";
  EXPECT_EQ(tx, summary["delivered"].get<std::uint64_t>() + summary["erased"].get<std::uint64_t>());
  for (const char* key : {"sim_seconds", "wall_seconds", "mean_abs_spacing_error_m",
                          "mean_speed_diff_mps", "mean_accel_diff_mps2"}) {
    EXPECT_TRUE(summary[key].is_number()) << key;
  }
  const auto states = core::read_states_csv(dir.path() / "out" / "states.csv");
  EXPECT_EQ(states.size(), 5u * s.steps());
  const auto links = core::read_links_csv(dir.path() / "out" / "links.csv");
  EXPECT_EQ(links.size(), tx);
  if (name == "ideal") {
    EXPECT_EQ(summary["erased"], 0);
  } else {
    EXPECT_GT(summary["erased"].get<std::uint64_t>(), 0u);
  }
}

INSTANTIATE_TEST_SUITE_P(Paper, PaperScenario,
                         ::testing::Values(std::pair<std::string, int>{"ideal", 101},
                                           std::pair<std::string, int>{"best", 102},
                                           std::pair<std::string, int>{"worst", 103}),
                         [](const auto& param_info) { return param_info.param.first; });

TEST(PlatoonRun, SameSeedGivesByteIdenticalTracesEqualToTheInProcessReference) {
  TempDir dir("determinism");
  ASSERT_EQ(platoon_run(scenario("worst"), dir.path() / "a", 104).exit_code, 0);
  ASSERT_EQ(platoon_run(scenario("worst"), dir.path() / "b", 105).exit_code, 0);
  const CommandResult ref =
      run_command({(kBinDir / "platoon").string(), "simulate", scenario("worst").string(), "--out",
                   (dir.path() / "ref").string()},
                  120s, dir.path() / "ref.log");
  ASSERT_EQ(ref.exit_code, 0) << ref.output;
  for (const char* file : {"states.csv", "links.csv"}) {
    const std::string a = read_file(dir.path() / "a" / file);
    ASSERT_FALSE(a.empty()) << file;
    EXPECT_EQ(a, read_file(dir.path() / "b" / file)) << file << " differs between two runs";
    EXPECT_EQ(a, read_file(dir.path() / "ref" / file))
        << file << " differs from the in-process reference";
  }
}

// K channel-emulator shards, each deciding for one block of receivers, give
// the same bytes as one emulator and the in-process reference: each link has
// its own random stream and every shard runs the whole world. Worst case
// (5 vehicles, APLF), and 7 vehicles in TPF with congestion control, whose
// inter-transmit times depend on the whole platoon's positions (and whose
// first shard of 4 has no comm link: receivers 0 and 1 only use radar).
TEST(PlatoonRun, ShardedEmulatorsGiveByteIdenticalTracesToOne) {
  TempDir dir("shards");
  int domain = 210;  // 210..215
  for (const std::filesystem::path& file : {scenario("worst"), test_data("sharded-tpf-cc")}) {
    const std::string name = file.stem().string();
    const CommandResult ref =
        run_command({(kBinDir / "platoon").string(), "simulate", file.string(), "--out",
                     (dir.path() / (name + "-ref")).string()},
                    120s, dir.path() / (name + "-ref.log"));
    ASSERT_EQ(ref.exit_code, 0) << ref.output;
    for (const int shards : {1, 2, 4}) {
      const std::filesystem::path out = dir.path() / fmt::format("{}-k{}", name, shards);
      const CommandResult r =
          platoon_run(file, out, domain++, {"--shards", std::to_string(shards)});
      ASSERT_EQ(r.exit_code, 0) << r.output;
      if (shards > 1) {
        ASSERT_TRUE(std::filesystem::exists(out / "logs" /
                                            fmt::format("channel-emulator-{}.log", shards - 1)));
      }
      for (const char* csv : {"states.csv", "links.csv"}) {
        const std::string got = read_file(out / csv);
        ASSERT_FALSE(got.empty()) << csv;
        EXPECT_EQ(got, read_file(dir.path() / (name + "-ref") / csv))
            << name << ": " << csv << " with " << shards << " shards differs from the reference";
      }
      const nlohmann::json summary = summary_of(out);
      EXPECT_EQ(summary["recording"]["complete"], true) << name << " K=" << shards;
      EXPECT_EQ(summary["unmodeled_loss"], 0);
      // No shard saw a Bsm twice (an agent starts only once every shard
      // reads its Bsms), nobody dropped anything.
      for (const auto& [who, counts] : summary["rejected_samples"].items()) {
        for (const auto& [why, n] : counts.items())
          EXPECT_EQ(n, 0) << name << " K=" << shards << ": " << who << " rejected " << why;
      }
    }
  }
}

// At 20 Hz (step_s 0.05, the 50 ms IPG tables of profiles/20hz/) the DDS run
// is the in-process reference byte for byte too, and steps every 50 ms.
TEST(PlatoonRun, A20HzRunIsByteIdenticalToTheInProcessReference) {
  TempDir dir("determinism-20hz");
  ASSERT_EQ(platoon_run(scenario("worst-20hz"), dir.path() / "a", 115).exit_code, 0);
  const CommandResult ref =
      run_command({(kBinDir / "platoon").string(), "simulate", scenario("worst-20hz").string(),
                   "--out", (dir.path() / "ref").string()},
                  120s, dir.path() / "ref.log");
  ASSERT_EQ(ref.exit_code, 0) << ref.output;
  for (const char* file : {"states.csv", "links.csv"}) {
    const std::string a = read_file(dir.path() / "a" / file);
    ASSERT_FALSE(a.empty()) << file;
    EXPECT_EQ(a, read_file(dir.path() / "ref" / file))
        << file << " differs from the in-process reference";
  }
  const nlohmann::json summary = summary_of(dir.path() / "a");
  EXPECT_EQ(summary["steps"], 1200) << "60 s of 50 ms steps";
  const auto links = core::read_links_csv(dir.path() / "a" / "links.csv");
  int longest_state = 0;
  for (const core::LinkRow& row : links)
    longest_state = std::max<int>(longest_state, row.ipg_state);
  EXPECT_GT(longest_state, 10) << "gaps are counted in 50 ms steps, up to 20 on the grid";
  EXPECT_LE(longest_state, 20);
}

TEST(PlatoonRun, AnotherSeedGivesAnotherChannelRealisation) {
  TempDir dir("seed");
  ASSERT_EQ(platoon_run(scenario("worst"), dir.path() / "a", 106).exit_code, 0);
  ASSERT_EQ(platoon_run(scenario("worst"), dir.path() / "b", 107, {"--seed", "2"}).exit_code, 0);
  EXPECT_NE(read_file(dir.path() / "a" / "links.csv"), read_file(dir.path() / "b" / "links.csv"));
  EXPECT_EQ(summary_of(dir.path() / "b")["seed"], 2);
}

// The gaps between deliveries on every link follow the row of the injected
// TPM that the emulator used: the table nearest the link's distance at the
// delivery that started the gap. A gap above the grid of an overflow profile
// is its overflow state (ipg_state k + 1). Chi-square at 1 %, the rows of
// every table pooled over the links at its distance.
void expect_gaps_follow_the_injected_tpm(const std::string& data, int domain) {
  TempDir dir("tpm-" + data);
  const std::filesystem::path file = test_data(data);
  ASSERT_EQ(platoon_run(file, dir.path() / "out", domain).exit_code, 0);
  const core::Scenario s = core::load_scenario(file);
  const auto& profile = std::get<core::IpgMarkovModel>(s.channel).profile;
  const int states = profile.tables.front().states();
  const bool overflow = profile.gaps == core::IpgGaps::Overflow;
  auto links = core::read_links_csv(dir.path() / "out" / "links.csv");

  // (table index, g) -> counts of g'
  std::map<std::pair<std::size_t, int>, std::vector<double>> counts;
  struct Last {
    std::int64_t step = -1;
    int gap = 0;
    std::size_t table = 0;
  };
  std::map<std::pair<unsigned, unsigned>, Last> last;
  std::size_t transitions = 0, into_overflow = 0;
  for (const core::LinkRow& row : links) {
    if (row.outcome != core::LinkOutcome::Delivered) continue;
    Last& l = last[{row.sender, row.receiver}];
    if (l.step >= 0) {
      const std::int64_t gap = static_cast<std::int64_t>(row.step) - l.step;
      ASSERT_EQ(overflow ? std::min<std::int64_t>(gap, states) : gap, row.ipg_state)
          << "ipg_state of a delivery must be the gap that just ended";
      if (l.gap > 0) {
        auto& c = counts[{l.table, l.gap}];
        c.resize(static_cast<std::size_t>(states), 0.0);
        c[static_cast<std::size_t>(row.ipg_state - 1)] += 1.0;
        ++transitions;
        into_overflow += overflow && row.ipg_state == states ? 1 : 0;
      }
      l.gap = row.ipg_state;
    }
    l.step = row.step;
    const core::IpgTable& table = profile.nearest(row.distance_m);
    l.table = static_cast<std::size_t>(&table - profile.tables.data());
  }
  ASSERT_GT(transitions, 5000u);
  if (overflow) {
    EXPECT_GT(into_overflow, 50u) << "the run must visit the overflow state";
  }
  std::vector<std::vector<double>> observed, expected;
  for (const auto& [key, c] : counts) {
    observed.push_back(c);
    const auto& tpm = profile.tables[key.first].tpm;
    std::vector<double> p(static_cast<std::size_t>(tpm.cols()));
    for (int j = 0; j < tpm.cols(); ++j) p[static_cast<std::size_t>(j)] = tpm(key.second - 1, j);
    expected.push_back(p);
  }
  const ChiSquare chi = chi_square_rows(observed, expected);
  EXPECT_GT(chi.dof, 5);
  EXPECT_GT(chi.p_value, 0.01) << "chi2 " << chi.statistic << " dof " << chi.dof;
  std::cout << data << ": " << transitions << " gap pairs (" << into_overflow
            << " into the overflow state), chi2 " << chi.statistic << " dof " << chi.dof << " p "
            << chi.p_value << "\n";
}

TEST(PlatoonRun, EmpiricalTpmFromLinksCsvMatchesTheInjectedOne) {
  expect_gaps_follow_the_injected_tpm("long-high-cc", 108);
}

TEST(PlatoonRun, EmpiricalTpmMatchesTheInjectedOneWithTheOverflowState) {
  expect_gaps_follow_the_injected_tpm("long-high-cc-overflow", 116);
}

TEST(PlatoonRun, EmpiricalTpmMatchesTheInjectedOneWithTheOverflowStateAt20Hz) {
  expect_gaps_follow_the_injected_tpm("long-20hz-overflow", 117);
}

TEST(PlatoonRun, WorstCaseDegradesTheMetricsAgainstTheBestCase) {
  TempDir dir("degrade");
  ASSERT_EQ(platoon_run(scenario("best"), dir.path() / "best", 109).exit_code, 0);
  ASSERT_EQ(platoon_run(scenario("worst"), dir.path() / "worst", 110).exit_code, 0);
  const nlohmann::json best = summary_of(dir.path() / "best");
  const nlohmann::json worst = summary_of(dir.path() / "worst");
  EXPECT_LT(best["delivery_ratio"].get<double>(), 1.0);
  EXPECT_GT(best["delivery_ratio"].get<double>(), worst["delivery_ratio"].get<double>());
  for (const char* metric :
       {"mean_abs_spacing_error_m", "mean_speed_diff_mps", "mean_accel_diff_mps2"}) {
    EXPECT_GT(worst[metric].get<double>(), best[metric].get<double>()) << metric;
  }
}

TEST(PlatoonRun, KilledAgentFailsTheRunFastAndLeavesNoProcess) {
  FaultRow fault_row(
      "agent killed (SIGKILL) under `platoon run`", "lockstep run, kill vehicle-agent 2 after 1 s",
      "the run fails within 5 s naming the agent and its signal; no child left behind; the "
      "files keep the steps recorded and summary.json says the run is incomplete and why",
      "survived");
  TempDir dir("kill");
  const std::string domain = "111";
  launcher::ChildProcess launcher_process(
      "platoon",
      {(kBinDir / "platoon").string(), "run", test_data("long-lockstep").string(), "--out",
       (dir.path() / "out").string(), "--domain", domain, "--no-progress"},
      dir.path() / "launcher.log");
  std::vector<pid_t> victim;
  for (int i = 0; i < 200 && victim.empty(); ++i) {
    std::this_thread::sleep_for(50ms);
    victim = find_processes({"--domain", domain, "--id", "2"});
  }
  ASSERT_EQ(victim.size(), 1u) << read_file(dir.path() / "launcher.log");
  std::this_thread::sleep_for(1s);  // well into the run
  ASSERT_FALSE(launcher_process.poll()) << "run ended before the kill";
  ASSERT_EQ(kill(victim[0], SIGKILL), 0);
  const auto killed_at = std::chrono::steady_clock::now();
  std::optional<int> status;
  while (!(status = launcher_process.poll()) &&
         std::chrono::steady_clock::now() - killed_at < 15s) {
    std::this_thread::sleep_for(20ms);
  }
  ASSERT_TRUE(status) << "launcher did not notice the dead agent";
  EXPECT_LT(std::chrono::steady_clock::now() - killed_at, 5s);
  EXPECT_TRUE(WIFEXITED(*status) && WEXITSTATUS(*status) == 1);
  const std::string log = read_file(dir.path() / "launcher.log");
  EXPECT_NE(log.find("vehicle-agent 2"), std::string::npos) << log;
  EXPECT_NE(log.find("killed by signal 9"), std::string::npos) << log;
  EXPECT_TRUE(find_processes({"--domain", domain}).empty()) << "children left behind";
  // Nothing recorded is lost, and nothing claims to be a whole run.
  const nlohmann::json summary = summary_of(dir.path() / "out");
  EXPECT_FALSE(summary["recording"]["complete"].get<bool>());
  EXPECT_NE(summary["recording"]["ended"].get<std::string>().find("vehicle-agent 2"),
            std::string::npos)
      << summary.dump();
  const std::uint64_t recorded = summary["recording"]["steps_recorded"];
  EXPECT_GT(recorded, 0u) << "about 1 s of the run was recorded";
  const std::vector<core::StateRow> states =
      core::read_states_csv(dir.path() / "out" / "states.csv");
  EXPECT_EQ(states.size(), summary["states"].get<std::size_t>());
  EXPECT_EQ(core::read_links_csv(dir.path() / "out" / "links.csv").size(),
            recorded * summary["comm_links"].get<std::size_t>())
      << "the files end with whole steps";
}

TEST(PlatoonRun, MalformedScenarioIsRefusedNamingTheField) {
  FaultRow fault_row("malformed scenario file", "controller.kp = nan",
                     "exit 2, the error names the file and the field; no process started",
                     "refused");
  TempDir dir("malformed");
  const CommandResult r = platoon_run(test_data("bad-kp"), dir.path() / "out", 112);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("bad-kp.textproto"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("controller.kp"), std::string::npos) << r.output;
  EXPECT_TRUE(find_processes({"--domain", "112"}).empty());
}

TEST(PlatoonRun, RealtimeClockPacesTheRunAndAccountsForEveryBsm) {
  TempDir dir("realtime");
  const CommandResult r = platoon_run(test_data("realtime-short"), dir.path() / "out", 113);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json s = summary_of(dir.path() / "out");
  EXPECT_EQ(s["clock"], "realtime");
  EXPECT_GE(s["wall_seconds"].get<double>(), 0.95 * s["sim_seconds"].get<double>());
  EXPECT_EQ(s["tx"].get<std::uint64_t>(), s["delivered"].get<std::uint64_t>() +
                                              s["erased"].get<std::uint64_t>() +
                                              s["unmodeled_loss"].get<std::uint64_t>());
  // A finished agent's teardown gives way to the agents still running (it
  // needs no privilege), and waits until the emulator, which leaves once
  // every agent has acknowledged its last frame, has left.
  for (unsigned i = 0; i < s["vehicles"].get<unsigned>(); ++i) {
    const std::string agent_log =
        read_file(dir.path() / "out" / "logs" / ("vehicle-agent-" + std::to_string(i) + ".log"));
    EXPECT_NE(agent_log.find("; teardown at nice 19, after the emulator left ("), std::string::npos)
        << agent_log;
  }
  // The clock's thread is served first (SCHED_FIFO) where the privilege is,
  // and the emulator says why not where it is not.
  const std::string log = read_file(dir.path() / "out" / "logs" / "channel-emulator.log");
  if (geteuid() != 0) {
    EXPECT_NE(log.find("cannot use SCHED_FIFO"), std::string::npos) << log;
    return;
  }
  EXPECT_NE(log.find("clock thread: SCHED_FIFO priority 10"), std::string::npos) << log;
  // Every other thread of the run at its nice, as sampled at the first step.
  const nlohmann::json processes =
      nlohmann::json::parse(read_file(dir.path() / "out" / "processes.json"));
  ASSERT_FALSE(processes.empty());
  for (const nlohmann::json& p : processes) {
    const std::string name = p["name"];
    const nlohmann::json& at_start = p["at_start"];
    if (name == "channel-emulator") {
      EXPECT_EQ(at_start["fifo_threads"], 1) << "only the clock thread";
      EXPECT_EQ(at_start["highest_nice"], -15) << name;
    } else if (name.starts_with("vehicle-agent")) {
      EXPECT_EQ(at_start["fifo_threads"], 0) << name;
      EXPECT_EQ(at_start["highest_nice"], -10) << name;
    } else {
      EXPECT_EQ(name, "platoon (recorder)");
      EXPECT_EQ(at_start["highest_nice"], -15) << "the recorder keeps up with the emulator";
    }
  }
}

}  // namespace
}  // namespace platoon::test

namespace platoon::test {
namespace {

using namespace std::chrono_literals;

// What docker compose does: the processes are started by someone else and
// `platoon record` joins them; the result is the same run.
TEST(PlatoonRecord, RecordsAPlatoonStartedElsewhereIdenticallyToTheReference) {
  TempDir dir("record");
  const std::string domain = "114";
  const std::string scenario = (kSourceDir / "scenarios" / "worst.textproto").string();
  launcher::ChildProcess recorder(
      "record",
      {(kBinDir / "platoon").string(), "record", scenario, "--out", (dir.path() / "out").string(),
       "--domain", domain, "--timeout", "120"},
      dir.path() / "record.log");
  std::vector<launcher::ChildProcess> processes;
  processes.emplace_back(
      "emulator",
      std::vector<std::string>{(kBinDir / "channel-emulator").string(), "--scenario", scenario,
                               "--domain", domain, "--expect-recorders", "1"},
      dir.path() / "emulator.log");
  for (int i = 0; i < 5; ++i) {
    processes.emplace_back("agent",
                           std::vector<std::string>{
                               (kBinDir / "vehicle-agent").string(), "--scenario", scenario, "--id",
                               std::to_string(i), "--domain", domain, "--expect-recorders", "1"},
                           dir.path() / ("agent-" + std::to_string(i) + ".log"));
  }
  std::optional<int> status;
  for (int i = 0; i < 1200 && !(status = recorder.poll()); ++i) std::this_thread::sleep_for(100ms);
  ASSERT_TRUE(status && WIFEXITED(*status) && WEXITSTATUS(*status) == 0)
      << read_file(dir.path() / "record.log");
  const CommandResult ref = run_command({(kBinDir / "platoon").string(), "simulate", scenario,
                                         "--out", (dir.path() / "ref").string()},
                                        120s, dir.path() / "ref.log");
  ASSERT_EQ(ref.exit_code, 0);
  for (const char* file : {"states.csv", "links.csv"}) {
    EXPECT_EQ(read_file(dir.path() / "out" / file), read_file(dir.path() / "ref" / file)) << file;
  }
}

}  // namespace
}  // namespace platoon::test
