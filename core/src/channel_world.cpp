#include "platoon/core/channel_world.hpp"

#include <cmath>

namespace platoon::core {
namespace {

// Where a vehicle whose BSM is missing is believed to be: its last known state
// carried forward at constant acceleration (the emulator is the world, and a
// late process does not stop its car).
BsmInfo carried_forward(const BsmInfo& last, std::uint32_t step, double step_s) {
  const double dt = static_cast<double>(step - last.step) * step_s;
  BsmInfo now = last;
  now.step = step;
  now.x_m = last.x_m + last.v_mps * dt + 0.5 * last.a_mps2 * dt * dt;
  now.v_mps = last.v_mps + last.a_mps2 * dt;
  return now;
}

}  // namespace

ChannelWorld::ChannelWorld(const Scenario& scenario)
    : scenario_(&scenario), links_(scenario.links()), last_known_(scenario.vehicles) {
  models_.reserve(links_.size());
  for (const LinkId& link : links_) {
    models_.push_back(make_link_model(scenario.channel, link, scenario.seed));
  }
  for (unsigned i = 0; i < scenario.vehicles; ++i) {
    const PlantState initial = scenario.initial_state(i);
    last_known_[i] = BsmInfo{i, 0, initial.x_m, initial.v_mps, initial.a_mps2};
  }
}

WorldStep ChannelWorld::step(std::uint32_t k, std::span<const std::optional<BsmInfo>> bsms) {
  const unsigned n = scenario_->vehicles;
  std::vector<BsmInfo> truth(n);
  for (unsigned i = 0; i < n; ++i) {
    if (i < bsms.size() && bsms[i]) {
      truth[i] = *bsms[i];
      last_known_[i] = *bsms[i];
    } else {
      truth[i] = carried_forward(*last_known_[i], k, scenario_->step_s);
      ++counters_.deadline_misses;
    }
  }

  WorldStep out;
  out.frames.resize(n);
  for (unsigned i = 0; i < n; ++i) {
    out.frames[i].step = k;
    if (i > 0) {
      out.frames[i].radar =
          RadarMeasurement{truth[i - 1].x_m - truth[i].x_m, truth[i - 1].v_mps - truth[i].v_mps};
    }
  }

  out.events.reserve(links_.size());
  for (std::size_t l = 0; l < links_.size(); ++l) {
    const LinkId link = links_[l];
    const double distance = std::abs(truth[link.sender].x_m - truth[link.receiver].x_m);
    // The radio process advances every step whether or not the BSM made it to
    // the emulator, so a deadline miss never shifts the channel realisation.
    const LinkDecision decision = models_[l]->step(k, distance);
    const bool transmitted = link.sender < bsms.size() && bsms[link.sender].has_value();
    LinkRow row{k,
                link.sender,
                link.receiver,
                k,
                LinkOutcome::Delivered,
                LossReason::None,
                decision.ipg_state,
                distance};
    ++counters_.tx;
    if (!transmitted) {
      row.outcome = LinkOutcome::Unmodeled;
      row.reason = LossReason::DeadlineMiss;
      ++counters_.unmodeled;
    } else if (decision.delivered) {
      out.frames[link.receiver].delivered.push_back(truth[link.sender]);
      ++counters_.delivered;
    } else {
      row.outcome = LinkOutcome::Erased;
      row.reason = decision.reason;
      ++counters_.erased;
    }
    out.events.push_back(row);
  }
  return out;
}

RunRecord simulate_in_process(const Scenario& scenario) {
  std::vector<VehicleLogic> vehicles;
  vehicles.reserve(scenario.vehicles);
  for (unsigned i = 0; i < scenario.vehicles; ++i) vehicles.emplace_back(scenario, i);
  ChannelWorld world(scenario);

  RunRecord record;
  const std::uint32_t steps = scenario.steps();
  record.states.reserve(static_cast<std::size_t>(steps) * scenario.vehicles);
  std::vector<std::optional<BsmInfo>> bsms(scenario.vehicles);
  for (std::uint32_t k = 0; k < steps; ++k) {
    for (unsigned i = 0; i < scenario.vehicles; ++i) bsms[i] = vehicles[i].current_bsm();
    WorldStep step = world.step(k, bsms);
    for (unsigned i = 0; i < scenario.vehicles; ++i) {
      const PlantState before = vehicles[i].state();
      const std::optional<double> u = vehicles[i].on_frame(step.frames[i]);
      record.states.push_back(
          StateRow{k, i, before.x_m, before.v_mps, before.a_mps2, u.value_or(0.0)});
    }
    record.links.insert(record.links.end(), step.events.begin(), step.events.end());
  }
  record.counters = world.counters();
  return record;
}

}  // namespace platoon::core
