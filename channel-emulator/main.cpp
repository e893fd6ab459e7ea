// channel-emulator: the radio and the world between the vehicle agents.
#include <spdlog/spdlog.h>

#include "platoon/dds/app_main.hpp"
#include "platoon/emulator/emulator_app.hpp"

int main(int argc, char** argv) {
  using namespace platoon;
  CLI::App cli{
      "channel-emulator: the only path between vehicle agents. Erases BSMs per directed link "
      "(IPG Markov, Gilbert-Elliott, i.i.d., ideal, trace replay), gives each follower radar "
      "to its predecessor, and accounts for every BSM at every receiver.\n\n"
      "Example:\n  channel-emulator --scenario scenarios/worst.textproto --domain 7\n",
      "channel-emulator"};
  cli.set_version_flag("--version", PLATOON_VERSION);
  emulator::EmulatorConfig config;
  std::string scenario, dds_config_file, clock;
  std::uint64_t seed = 0;
  unsigned discovery_ms = 30000, stall_ms = 30000;
  cli.add_option("--scenario", scenario, "scenario file (.textproto)")->required();
  dds::add_dds_options(cli, config.domain_id, dds_config_file);
  dds::SecurityOptions security;
  dds::add_security_options(cli, security);
  auto* seed_opt = cli.add_option("--seed", seed, "override the scenario's seed");
  cli.add_option("--clock", clock, "override the scenario's clock")
      ->check(CLI::IsMember({"lockstep", "realtime"}));
  cli.add_option("--expect-recorders", config.expect_recorders,
                 "wait before step 0 until this many recorders record us (they say so on "
                 "platoon/RecorderMatches, as platoon record and analyzer live do)");
  cli.add_flag("--resume", config.resume,
               "restarted mid-run: start at the agents' current step and restore the profile "
               "switches the run's recorder retained");
  cli.add_option("--discovery-timeout-ms", discovery_ms, "give up discovery after this long")
      ->capture_default_str();
  cli.add_option("--stall-timeout-ms", stall_ms, "lockstep: abort when no Bsm arrives this long")
      ->capture_default_str();
  unsigned absent_ms = 1000;
  cli.add_option("--absent-timeout-ms", absent_ms,
                 "an agent silent this long is absent: the run continues without it")
      ->capture_default_str();
  if (auto rc = dds::parse_cli(cli, argc, argv)) return *rc;

  return dds::run_guarded([&] {
    config.scenario_file = scenario;
    config.dds_config_xml = dds::dds_config(dds_config_file, security, "emulator");
    if (*seed_opt) config.seed = seed;
    if (!clock.empty())
      config.clock = clock == "realtime" ? core::Clock::Realtime : core::Clock::Lockstep;
    config.discovery_timeout = std::chrono::milliseconds(discovery_ms);
    config.stall_timeout = std::chrono::milliseconds(stall_ms);
    config.absent_timeout = std::chrono::milliseconds(absent_ms);
    return emulator::EmulatorApp(config).run();
  });
}
