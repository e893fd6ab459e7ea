#include "platoon/core/vehicle_logic.hpp"

namespace platoon::core {

VehicleLogic::VehicleLogic(const Scenario& scenario, unsigned id)
    : scenario_(&scenario),
      id_(id),
      state_(scenario.initial_state(id)),
      neighbors_(scenario.vehicles),
      comm_senders_(comm_senders(scenario.controller.topology, id)) {}

BsmInfo VehicleLogic::current_bsm() const {
  return BsmInfo{id_, step_, state_.x_m, state_.v_mps, state_.a_mps2};
}

std::optional<double> VehicleLogic::on_frame(const RxContent& frame) {
  if (frame.step != step_) return std::nullopt;
  double command = 0.0;
  if (id_ == 0) {
    command = command_for(RadarMeasurement{});
  } else {
    // Every follower has the radar to its predecessor; a frame without it is
    // malformed and refused rather than driving blind.
    if (!frame.radar) return std::nullopt;
    for (const BsmInfo& bsm : frame.delivered) {
      if (bsm.sender < scenario_->vehicles && bsm.sender != id_) neighbors_.update(bsm);
    }
    predecessor_ = Predecessor{step_, state_.x_m + frame.radar->gap_m,
                               state_.v_mps + frame.radar->relative_speed_mps};
    command = command_for(*frame.radar);
  }
  state_ = step_plant(state_, command, scenario_->step_s);
  ++step_;
  return command;
}

double VehicleLogic::step_without_frame() {
  RadarMeasurement radar{scenario_->desired_gap_m, 0.0};
  if (predecessor_) {
    const double dt = static_cast<double>(step_ - predecessor_->step) * scenario_->step_s;
    radar = RadarMeasurement{predecessor_->x_m + predecessor_->v_mps * dt - state_.x_m,
                             predecessor_->v_mps - state_.v_mps};
  }
  const double command = command_for(radar);
  state_ = step_plant(state_, command, scenario_->step_s);
  ++step_;
  return command;
}

double VehicleLogic::command_for(const RadarMeasurement& radar) {
  const double step_s = scenario_->step_s;
  if (id_ == 0) return scenario_->leader.command(step_ * step_s, state_.v_mps, step_s);
  std::vector<NeighborEstimate> present;
  present.reserve(comm_senders_.size());
  for (unsigned sender : comm_senders_) {
    if (auto estimate = neighbors_.estimate(sender, step_, scenario_->controller, step_s)) {
      present.push_back(*estimate);
    }
  }
  return consensus_command(id_, state_, radar, present, scenario_->controller,
                           scenario_->desired_gap_m);
}

void VehicleLogic::resume_at(std::uint32_t step, const PlantState& state) {
  step_ = step;
  state_ = state;
  neighbors_ = NeighborTable(scenario_->vehicles);
  predecessor_.reset();
}

void VehicleLogic::set_measured(double v_mps, double a_mps2) {
  state_.v_mps = v_mps;
  state_.a_mps2 = a_mps2;
}

}  // namespace platoon::core
