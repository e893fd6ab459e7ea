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

  // HIL: overwrite the plant state with measured feedback (speed, accel).
  void set_measured(double v_mps, double a_mps2);

 private:
  const Scenario* scenario_;
  unsigned id_;
  std::uint32_t step_ = 0;
  PlantState state_;
  NeighborTable neighbors_;
  std::vector<unsigned> comm_senders_;
};

}  // namespace platoon::core
