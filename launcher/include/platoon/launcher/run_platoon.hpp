#pragma once
// `platoon run`: the whole platoon on one host. Starts the channel emulator
// and one vehicle-agent per vehicle as separate processes on a loopback-only
// DDS configuration and a domain of its own, records every VehicleState and
// LinkEvent as the run goes (platoon::recording), supervises the children
// (one that dies fails the run at once, the others are terminated), and
// leaves states.csv, links.csv and summary.json.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "platoon/agent/agent_options.hpp"
#include "platoon/core/scenario.hpp"
#include "platoon/emulator/emulator_options.hpp"
#include "platoon/launcher/child_process.hpp"
#include "platoon/process/option_table.hpp"

namespace platoon::launcher {

// What a process that watches the run needs to join it.
struct ObserverContext {
  std::uint32_t domain_id = 0;
  std::filesystem::path dds_config_file;
  std::filesystem::path scenario_file;
  std::filesystem::path out_dir;
  // The run's PKI (RunOptions::secure_dir): the observer joins as its own
  // identity of it. Empty: plain DDS.
  std::filesystem::path secure_dir;
};
// Starts an observer (e.g. the dashboard) before the platoon; it is stopped
// after it. nullopt: it could not start (the starter said why).
using ObserverStarter = std::function<std::optional<ChildProcess>(const ObserverContext&)>;

struct RunOptions {
  std::filesystem::path scenario_file;
  std::filesystem::path out_dir;
  // The overrides go to every process (the emulator and each agent).
  std::optional<std::uint64_t> seed;
  std::optional<core::Clock> clock;
  std::optional<std::uint32_t> domain_id;  // default: derived from the pid
  bool no_progress = false;                // no progress line on stderr
  unsigned stall_timeout_s = 60;           // no sample for this long fails the run
  // Cyclone XML for every process of the run (default: loopback only).
  std::filesystem::path dds_config_file;
  // Command prefix for each child, {child} -> "emulator" ("emulator-<k>" when
  // sharded) / "agent-<i>", {host} -> "host-<k>" (emulator shard k and the
  // agents it decides for); e.g. "ip netns exec ns-{child}" runs every
  // process in a namespace of its own, "ip netns exec ns-{host}" each shard
  // with its agents.
  std::string wrap;
  // DDS Security: the PKI directory (scripts/make-pki.sh); each child runs as
  // its own identity (emulator, agent-<i>), the recorder as "recorder".
  // Empty: plain DDS.
  std::filesystem::path secure_dir;
  // Channel emulators of the run: K shards (channel-emulator --shard k/K),
  // each deciding for one block of receivers; 1: one emulator.
  unsigned shards = 1;
  // Not a flag of this table: `platoon run --dashboard PORT` sets it
  // (dashboard/). Not supervised: the observer may die without failing the
  // run, and it is no expected recorder.
  ObserverStarter start_observer;
};
const process::OptionTable<RunOptions>& run_option_table();

// Where channel-emulator and vehicle-agent are (the launcher's own folder).
struct ChildBinaries {
  std::filesystem::path bin_dir;
};

// What each child is started with: its options, as its own option table
// turns them into argv (the one description of each process's flags).
// `shard`: which of the options.shards emulators (--shard shard/K when K > 1);
// a compose generator calls it once per shard.
emulator::EmulatorOptions emulator_options_for(const RunOptions& options, std::uint32_t domain_id,
                                               const std::filesystem::path& dds_config_file,
                                               unsigned shard = 0);
// The name of emulator shard `shard` of `shards` as a child ({child} of
// --wrap, the log's name): "emulator" unsharded, "emulator-<k>" otherwise.
std::string emulator_child_name(unsigned shard, unsigned shards);
// The host of shard k ({host} of --wrap): "host-<k>".
std::string host_of_shard(unsigned shard);
// The shard that decides for `vehicle` (whose receivers' block holds it).
unsigned shard_of_vehicle(unsigned vehicle, unsigned vehicles, unsigned shards);
agent::AgentOptions agent_options_for(const RunOptions& options, unsigned vehicle,
                                      std::uint32_t domain_id,
                                      const std::filesystem::path& dds_config_file);

// process::ExitCode Ok on success, Failed when the run failed (message
// already printed; the files hold what was recorded), 128+signal.
int run_platoon(const RunOptions& options, const ChildBinaries& binaries);

}  // namespace platoon::launcher
