#pragma once
// One vehicle's step logic, independent of transport: what the vehicle-agent
// process runs between receiving its RxFrame and sending its next Bsm, and
// what the in-process reference simulation runs for every vehicle.
#include <cstdint>
#include <optional>
#include <vector>

#include "platoon/core/controller.hpp"
#include "platoon/core/scenario.hpp"

namespace platoon::core {

// What the channel hands one receiver at one step.
struct RxContent {
  std::uint32_t step = 0;
  std::optional<RadarMeasurement> radar;  // empty for the leader
  std::vector<BsmInfo> delivered;
};

class VehicleLogic {
 public:
  VehicleLogic(const Scenario& scenario, unsigned id);

  unsigned id() const { return id_; }
  std::uint32_t step() const { return step_; }
  const PlantState& state() const { return state_; }
  // The BSM this vehicle transmits at the current step.
  BsmInfo current_bsm() const;

  // Consumes the frame of the current step: neighbour table, command (the
  // leader follows its speed profile), plant advance to the next step.
  // A frame for another step is refused (returns nullopt, nothing changes).
  std::optional<double> on_frame(const RxContent& frame);

  // No frame for the current step (realtime, the channel emulator is gone):
  // step on the vehicle's own clock. The radar is dead-reckoned from the last
  // one (the predecessor keeps the speed it had then); BSMs age out of the
  // neighbour table as usual, so after the obsolescence horizon this is
  // radar-only control. The leader follows its profile as always.
  double step_without_frame();

  // A restarted agent (--rejoin): continue at `step` from the world's state
  // of this vehicle. The neighbour table starts empty.
  void resume_at(std::uint32_t step, const PlantState& state);

  // HIL: overwrite the plant state with measured feedback (speed, accel).
  void set_measured(double v_mps, double a_mps2);

 private:
  const Scenario* scenario_;
  unsigned id_;
  std::uint32_t step_ = 0;
  PlantState state_;
  double command_for(const RadarMeasurement& radar);

  NeighborTable neighbors_;
  std::vector<unsigned> comm_senders_;
  // The predecessor as the last radar saw it (absolute), for dead reckoning.
  struct Predecessor {
    std::uint32_t step;
    double x_m, v_mps;
  };
  std::optional<Predecessor> predecessor_;
};

}  // namespace platoon::core
