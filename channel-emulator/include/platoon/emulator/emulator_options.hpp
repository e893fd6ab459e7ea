#pragma once
// The channel-emulator's options: its CLI (main.cpp) and whoever starts it
// (the launcher, the compose generator) share this one description, so a
// default is written once, here.
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "platoon/core/scenario.hpp"
#include "platoon/dds/dds_options.hpp"
#include "platoon/process/option_table.hpp"

namespace platoon::emulator {

struct EmulatorOptions {
  std::filesystem::path scenario_file;
  dds::DdsOptions dds;
  std::optional<std::uint64_t> seed;  // overrides the scenario's
  std::optional<core::Clock> clock;   // overrides the scenario's
  // Wait before step 0 until this many recorders record us (they say so on
  // platoon/RecorderMatches) and, with --resume, restore their retained
  // profile switches.
  unsigned expect_recorders = 0;
  // A restarted emulator: start at the step the agents are at (their latest
  // Bsm) instead of 0, and restore the retained profile switches.
  bool resume = false;
  std::chrono::milliseconds discovery_timeout{30000};
  std::chrono::milliseconds stall_timeout{30000};  // lockstep: no Bsm for this long
  // An agent not heard from for this long (wall clock) while its Bsm is
  // awaited is absent: the run goes on without it (lockstep stops waiting)
  // and its links count as absent until it rejoins. The 1000 ms obsolescence
  // horizon of the controller (docs/model.md).
  std::chrono::milliseconds absent_timeout{1000};
  // "k/K": shard k of K (0 <= k < K), deciding only for the receivers of
  // its block of vehicle ids (core::shard_receivers); every shard reads
  // every Bsm and runs the whole world. Empty: the only emulator.
  std::string shard;
  // Realtime: the SCHED_FIFO priority (1..99) of the thread that keeps the
  // clock, set once the DDS threads exist (they keep the normal scheduler);
  // 0: the normal scheduler. Without the privilege the emulator says so and
  // runs on. `platoon run` asks for kRealtimeClockPriority.
  unsigned clock_priority = 0;
};

// What `platoon run` gives a realtime emulator's clock thread: above every
// thread of the normal scheduler, far below the kernel's own (threaded
// interrupts run at 50).
inline constexpr unsigned kRealtimeClockPriority = 10;

// Which shard the options name: {0, 1} without --shard. ConfigError naming
// --shard when it is not k/K with k < K <= vehicles.
struct Shard {
  unsigned index = 0, count = 1;
};
Shard shard_of(const EmulatorOptions& options, unsigned vehicles);
// "k/K" for the options of shard k of K (the launcher's side).
std::string shard_flag(unsigned index, unsigned count);

const process::OptionTable<EmulatorOptions>& emulator_option_table();

// The scenario as the emulator runs it: the file, with the seed and clock
// overrides. Throws ConfigError.
core::Scenario load_emulator_scenario(const EmulatorOptions& options);

}  // namespace platoon::emulator
