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
  const double step_s = scenario_->step_s;
  double command = 0.0;
  if (id_ == 0) {
    command = scenario_->leader.command(step_ * step_s, state_.v_mps, step_s);
  } else {
    // Every follower has the radar to its predecessor; a frame without it is
    // malformed and refused rather than driving blind.
    if (!frame.radar) return std::nullopt;
    for (const BsmInfo& bsm : frame.delivered) {
      if (bsm.sender < scenario_->vehicles && bsm.sender != id_) neighbors_.update(bsm);
    }
    std::vector<NeighborEstimate> present;
    present.reserve(comm_senders_.size());
    for (unsigned sender : comm_senders_) {
      if (auto estimate = neighbors_.estimate(sender, step_, scenario_->controller, step_s)) {
        present.push_back(*estimate);
      }
    }
    command = consensus_command(id_, state_, *frame.radar, present, scenario_->controller,
                                scenario_->desired_gap_m);
  }
  state_ = step_plant(state_, command, step_s);
  ++step_;
  return command;
}

void VehicleLogic::set_measured(double v_mps, double a_mps2) {
  state_.v_mps = v_mps;
  state_.a_mps2 = a_mps2;
}

}  // namespace platoon::core
