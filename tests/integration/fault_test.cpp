// Faults a HIL bench must survive, with real processes (label "faults";
// domains 130-139 are this file's).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <chrono>
#include <nlohmann/json.hpp>
#include <thread>

#include "platoon/core/records.hpp"
#include "platoon/launcher/child_process.hpp"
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
TEST(Faults, SlowAgentInRealtimeIsCountedAsDeadlineMissAndNobodyWaits) {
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
  launcher::ChildProcess emulator(
      "emulator",
      {(kBinDir / "channel-emulator").string(), "--scenario", scenario, "--domain", domain,
       "--expect-recorders", "1"},
      dir.path() / "emulator.log");
  std::vector<launcher::ChildProcess> agents;
  for (int i = 0; i < 5; ++i) {
    std::vector<std::string> argv = {(kBinDir / "vehicle-agent").string(), "--scenario", scenario,
                                     "--id", std::to_string(i), "--domain", domain,
                                     "--expect-recorders", "1"};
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
  EXPECT_EQ(summary["tx"].get<std::uint64_t>(),
            summary["delivered"].get<std::uint64_t>() + summary["erased"].get<std::uint64_t>() +
                unmodeled);
  std::uint64_t seen = 0;
  for (const core::LinkRow& row : core::read_links_csv(dir.path() / "out" / "links.csv")) {
    if (row.outcome != core::LinkOutcome::Unmodeled) continue;
    ++seen;
    EXPECT_EQ(row.sender, 1u) << "only the slow agent's BSMs are late";
    EXPECT_EQ(row.reason, core::LossReason::DeadlineMiss);
  }
  EXPECT_EQ(seen, unmodeled);
  EXPECT_NE(read_file(dir.path() / "emulator.log").find("deadline misses"), std::string::npos);
}

}  // namespace
}  // namespace platoon::test
