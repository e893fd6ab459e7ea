#pragma once
// The channel-emulator process: the only path between vehicle agents. Each
// step it collects every agent's Bsm, runs the ChannelWorld (truth, radar,
// per-link erasures) and sends one RxFrame per receiver and one LinkEvent per
// (BSM, receiver). Lockstep waits for every Bsm; realtime ticks every step_s
// of wall clock and counts late BSMs as unmodeled deadline misses.
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "platoon/core/scenario.hpp"

namespace platoon::emulator {

struct EmulatorConfig {
  std::filesystem::path scenario_file;
  std::uint32_t domain_id = 0;
  std::string dds_config_xml;         // loopback config unless given
  std::optional<std::uint64_t> seed;  // overrides the scenario's
  std::optional<core::Clock> clock;   // overrides the scenario's
  // A restarted emulator: start at the step the agents are at (their
  // latest Bsm) instead of 0, and restore the retained profile switches.
  bool resume = false;
  unsigned expect_recorders = 0;  // wait for this many LinkEvent readers
  std::chrono::milliseconds discovery_timeout{30000};
  std::chrono::milliseconds stall_timeout{30000};  // lockstep: no BSM for this long
  // An agent not heard from for this long (wall clock) while its Bsm is
  // awaited is absent: the run goes on without it (lockstep stops waiting)
  // and its links count as absent until it rejoins. DESIGN.md s3's 1000 ms.
  std::chrono::milliseconds absent_timeout{1000};
};

class EmulatorApp {
 public:
  explicit EmulatorApp(EmulatorConfig config);  // loads the scenario; throws ConfigError
  ~EmulatorApp();
  EmulatorApp(const EmulatorApp&) = delete;
  EmulatorApp& operator=(const EmulatorApp&) = delete;

  // Runs the whole scenario. 0 when finished, 3 on a stall or discovery
  // timeout, 128+signal when stopped.
  int run();
  const core::Scenario& scenario() const { return scenario_; }

 private:
  struct Dds;
  EmulatorConfig config_;
  core::Scenario scenario_;
};

}  // namespace platoon::emulator
