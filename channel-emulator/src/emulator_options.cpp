#include "platoon/emulator/emulator_options.hpp"

#include <stdexcept>
#include <string>

namespace platoon::emulator {

const process::OptionTable<EmulatorOptions>& emulator_option_table() {
  using O = EmulatorOptions;
  static const process::OptionTable<O> table =
      process::OptionTable<O>()
          .add("--scenario", &O::scenario_file, "scenario file (.textproto)", process::required())
          .include(&O::dds, dds::dds_option_table())
          .add("--seed", &O::seed, "override the scenario's seed")
          .add_enum("--clock", &O::clock, core::kClockNames, "override the scenario's clock")
          .add("--expect-recorders", &O::expect_recorders,
               "wait before step 0 until this many recorders record us (they say so on "
               "platoon/RecorderMatches, as platoon record and analyzer live do)")
          .add("--resume", &O::resume,
               "restarted mid-run: start at the agents' current step and restore the profile "
               "switches the run's recorder retained")
          .add("--discovery-timeout-ms", &O::discovery_timeout, "give up discovery after this long")
          .add("--stall-timeout-ms", &O::stall_timeout,
               "lockstep: abort when no Bsm arrives this long")
          .add("--absent-timeout-ms", &O::absent_timeout,
               "an agent silent this long is absent: the run continues without it")
          .add("--shard", &O::shard,
               "k/K: shard k of K sharded emulators, deciding only for the receivers of its "
               "block of vehicle ids (every shard reads every Bsm)",
               process::checked(CLI::Validator(
                   [](std::string& text) -> std::string {
                     const std::size_t slash = text.find('/');
                     const bool digits =
                         slash != std::string::npos && slash > 0 && slash + 1 < text.size() &&
                         text.find_first_not_of("0123456789/") == std::string::npos &&
                         text.find('/', slash + 1) == std::string::npos;
                     if (!digits) return "must be k/K (e.g. 1/4), got '" + text + "'";
                     if (std::stoul(text.substr(0, slash)) >= std::stoul(text.substr(slash + 1)))
                       return "k must be below K in k/K, got '" + text + "'";
                     return "";
                   },
                   "k/K")))
          .add("--clock-priority", &O::clock_priority,
               "realtime: run the thread that keeps the clock under SCHED_FIFO at this "
               "priority (0: the normal scheduler; needs CAP_SYS_NICE, else a warning)",
               process::checked(CLI::Range(0u, 99u)));
  return table;
}

Shard shard_of(const EmulatorOptions& options, unsigned vehicles) {
  if (options.shard.empty()) return Shard{};
  const std::size_t slash = options.shard.find('/');
  Shard s;
  try {
    if (slash == std::string::npos) throw std::invalid_argument("no /");
    s.index = static_cast<unsigned>(std::stoul(options.shard.substr(0, slash)));
    s.count = static_cast<unsigned>(std::stoul(options.shard.substr(slash + 1)));
  } catch (const std::exception&) {
    throw core::ConfigError(options.shard, "--shard", "must be k/K (e.g. 1/4)");
  }
  if (s.count == 0 || s.index >= s.count)
    throw core::ConfigError(options.shard, "--shard", "k must be below K in k/K");
  if (s.count > vehicles)
    throw core::ConfigError(options.shard, "--shard",
                            "more shards than the " + std::to_string(vehicles) + " vehicles");
  return s;
}

std::string shard_flag(unsigned index, unsigned count) {
  return std::to_string(index) + "/" + std::to_string(count);
}

core::Scenario load_emulator_scenario(const EmulatorOptions& options) {
  core::Scenario scenario = core::load_scenario(options.scenario_file);
  if (options.seed) scenario.seed = *options.seed;
  if (options.clock) scenario.clock = *options.clock;
  return scenario;
}

}  // namespace platoon::emulator
