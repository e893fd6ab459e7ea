// The launcher starts each child with that child's own option table: the argv
// it builds parses back, in the child's CLI, to the options it meant. This is
// where the --clock override now reaches the agents too.
#include <gtest/gtest.h>

#include <algorithm>

#include "platoon/launcher/run_platoon.hpp"

namespace platoon::launcher {
namespace {

template <class Options>
Options parse_as_child(const process::OptionTable<Options>& table, std::vector<std::string> argv) {
  CLI::App app;
  Options o;
  table.add_to(app, o);
  std::reverse(argv.begin(), argv.end());
  app.parse(argv);
  return o;
}

TEST(ChildArgv, EveryChildGetsTheRunsOverridesDomainAndConfiguration) {
  RunOptions run;
  run.scenario_file = PLATOON_SOURCE_DIR "/scenarios/best.textproto";
  run.seed = 7;
  run.clock = core::Clock::Realtime;
  const std::filesystem::path xml = PLATOON_SOURCE_DIR "/scenarios/best.textproto";  // exists
  const emulator::EmulatorOptions e =
      parse_as_child(emulator::emulator_option_table(),
                     emulator::emulator_option_table().to_argv(emulator_options_for(run, 42, xml)));
  EXPECT_EQ(e.seed, 7u);
  EXPECT_EQ(e.clock, core::Clock::Realtime);
  EXPECT_EQ(e.dds.domain_id, 42u);
  EXPECT_EQ(e.dds.config_file, xml);
  EXPECT_EQ(e.expect_recorders, 1u);
  EXPECT_EQ(e.clock_priority, emulator::kRealtimeClockPriority)
      << "the realtime clock's thread runs under SCHED_FIFO";
  EXPECT_TRUE(e.scenario_file.is_absolute());
  for (unsigned i = 0; i < 3; ++i) {
    const agent::AgentOptions a =
        parse_as_child(agent::agent_option_table(),
                       agent::agent_option_table().to_argv(agent_options_for(run, i, 42, xml)));
    EXPECT_EQ(a.vehicle_id, i);
    EXPECT_EQ(a.clock, core::Clock::Realtime) << "the agents run on the run's clock";
    EXPECT_EQ(a.dds.domain_id, 42u);
    EXPECT_EQ(a.expect_recorders, 1u);
  }
}

TEST(ChildArgv, ASecureRunGivesEachChildItsOwnIdentity) {
  RunOptions run;
  run.scenario_file = PLATOON_SOURCE_DIR "/scenarios/best.textproto";
  run.secure_dir = "/tmp/pki";
  EXPECT_EQ(emulator_options_for(run, 1, "x.xml").dds.security.identity, "emulator");
  EXPECT_EQ(agent_options_for(run, 3, 1, "x.xml").dds.security.identity, "agent-3");
  const std::vector<std::string> argv =
      agent::agent_option_table().to_argv(agent_options_for(run, 3, 1, "x.xml"));
  EXPECT_NE(std::find(argv.begin(), argv.end(), "--secure"), argv.end());
}

TEST(ChildArgv, EachShardOfASharedRunGetsItsShardAndOneEmulatorNone) {
  RunOptions run;
  run.scenario_file = PLATOON_SOURCE_DIR "/scenarios/best.textproto";
  EXPECT_EQ(emulator_options_for(run, 1, "x.xml").shard, "") << "one emulator: no --shard";
  EXPECT_EQ(emulator_child_name(0, 1), "emulator");
  run.shards = 4;
  for (unsigned k = 0; k < 4; ++k) {
    const emulator::EmulatorOptions e = parse_as_child(
        emulator::emulator_option_table(),
        emulator::emulator_option_table().to_argv(emulator_options_for(run, 1, {}, k)));
    EXPECT_EQ(e.shard, std::to_string(k) + "/4");
    const emulator::Shard s = emulator::shard_of(e, 5);
    EXPECT_EQ(s.index, k);
    EXPECT_EQ(s.count, 4u);
    EXPECT_EQ(emulator_child_name(k, 4), "emulator-" + std::to_string(k));
  }
  const agent::AgentOptions a =
      parse_as_child(agent::agent_option_table(),
                     agent::agent_option_table().to_argv(agent_options_for(run, 2, 1, {})));
  EXPECT_EQ(a.expect_emulators, 4u) << "an agent waits for every shard to read its Bsms";
}

TEST(ChildArgv, EachVehicleBelongsToTheHostOfTheShardThatDecidesForIt) {
  EXPECT_EQ(host_of_shard(2), "host-2");
  // 5 vehicles in 2 shards: receivers 0..2 and 3..4.
  EXPECT_EQ(shard_of_vehicle(0, 5, 2), 0u);
  EXPECT_EQ(shard_of_vehicle(2, 5, 2), 0u);
  EXPECT_EQ(shard_of_vehicle(3, 5, 2), 1u);
  EXPECT_EQ(shard_of_vehicle(4, 5, 2), 1u);
  for (unsigned v = 0; v < 5; ++v) EXPECT_EQ(shard_of_vehicle(v, 5, 1), 0u);
}

TEST(ChildArgv, ABadShardIsRefusedNamingTheOption) {
  for (const std::string bad : {"4/4", "x/2", "1/", "/2", "1/2/3"}) {
    CLI::App app;
    emulator::EmulatorOptions o;
    emulator::emulator_option_table().add_to(app, o);
    EXPECT_THROW(app.parse(std::vector<std::string>{bad, "--shard", "s.textproto"}),
                 CLI::ParseError)
        << bad;
  }
  emulator::EmulatorOptions o;
  o.shard = "3/9";
  try {
    (void)emulator::shard_of(o, 5);
    FAIL() << "9 shards for 5 vehicles";
  } catch (const core::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("--shard"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("5 vehicles"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace platoon::launcher
