#pragma once
// The vehicle-agent process: one vehicle. Each step it sends its Bsm, waits
// for its RxFrame from the channel emulator, runs the controller, advances its
// plant and publishes VehicleState and AccelCommand (for the CAN gateway).
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <string>

#include "platoon/core/scenario.hpp"

namespace platoon::agent {

// Where the vehicle's speed and acceleration come from: the internal double
// integrator, or (HIL) the VehicleFeedback the can-gateway publishes from the
// ECU's CAN frames.
enum class Plant { Model, Can };

struct AgentConfig {
  std::filesystem::path scenario_file;
  unsigned vehicle_id = 0;
  std::uint32_t domain_id = 0;
  std::string dds_config_xml;
  // Wait until this many recorders read our VehicleState before step 0, or
  // the first states could be lost to discovery (volatile durability).
  unsigned expect_recorders = 0;
  std::chrono::milliseconds discovery_timeout{30000};
  // No RxFrame for this long: the emulator is gone; give up.
  std::chrono::milliseconds frame_timeout{30000};
  // Test hook for the realtime clock: sleep this long before each Bsm.
  std::chrono::milliseconds extra_delay{0};
  Plant plant = Plant::Model;
  // Plant::Can: no VehicleFeedback for this long (wall clock) means the HIL
  // loop is broken; the agent gives up (exit 5).
  std::chrono::milliseconds feedback_timeout{2000};
  // A restarted agent: instead of starting at step 0, ask the emulator to
  // take it back (it must have declared this vehicle absent) and continue
  // from the world's state of the vehicle at the emulator's current step.
  bool rejoin = false;
};

class AgentApp {
 public:
  explicit AgentApp(AgentConfig config);  // loads the scenario; throws ConfigError
  ~AgentApp();
  AgentApp(const AgentApp&) = delete;
  AgentApp& operator=(const AgentApp&) = delete;

  // Realtime: without RxFrames (the emulator is gone) the agent keeps
  // stepping on its own clock with dead-reckoned radar (radar-only control
  // once the BSMs are obsolete) and resynchronises when frames come back.
  // 0 when the scenario is done, 3 on a discovery or frame timeout, 5 when
  // the HIL feedback stops (Plant::Can), 128+signal.
  int run();

 private:
  struct Dds;
  AgentConfig config_;
  core::Scenario scenario_;
};

}  // namespace platoon::agent
