#include "platoon/dds/convert.hpp"

#include <cmath>
#include <utility>

namespace platoon::dds {
namespace {

long long step_time_ns(std::uint32_t step, double step_s) {
  return std::llround(static_cast<double>(step) * step_s * 1e9);
}

}  // namespace

platoon_wire_Bsm to_wire(const core::BsmInfo& bsm, double step_s, unsigned itt_ms) {
  platoon_wire_Bsm out{};
  out.sender = static_cast<uint16_t>(bsm.sender);
  out.seq = bsm.step;
  out.generation_time_ns = step_time_ns(bsm.step, step_s);
  out.x_m = bsm.x_m;
  out.v_mps = bsm.v_mps;
  out.a_mps2 = bsm.a_mps2;
  out.itt_ms = static_cast<uint16_t>(itt_ms);
  return out;
}

core::BsmInfo from_wire(const platoon_wire_Bsm& bsm) {
  return core::BsmInfo{bsm.sender, bsm.seq, bsm.x_m, bsm.v_mps, bsm.a_mps2};
}

core::BsmInfo from_wire(const platoon_wire_DeliveredBsm& bsm) {
  return core::BsmInfo{bsm.sender, bsm.seq, bsm.x_m, bsm.v_mps, bsm.a_mps2};
}

platoon_wire_RxFrame to_wire(unsigned receiver, const core::RxContent& content, double step_s,
                             std::vector<platoon_wire_DeliveredBsm>& storage) {
  storage.clear();
  for (const core::BsmInfo& bsm : content.delivered) {
    storage.push_back(platoon_wire_DeliveredBsm{static_cast<uint16_t>(bsm.sender), bsm.step,
                                                step_time_ns(bsm.step, step_s), bsm.x_m, bsm.v_mps,
                                                bsm.a_mps2, content.step - bsm.step});
  }
  platoon_wire_RxFrame frame{};
  frame.receiver = static_cast<uint16_t>(receiver);
  frame.step = content.step;
  if (content.radar) {
    frame.radar = platoon_wire_Radar{true, content.radar->gap_m, content.radar->relative_speed_mps};
  }
  frame.delivered._buffer = storage.data();
  frame.delivered._length = static_cast<uint32_t>(storage.size());
  frame.delivered._maximum = static_cast<uint32_t>(storage.size());
  frame.delivered._release = false;
  return frame;
}

core::RxContent from_wire(const platoon_wire_RxFrame& frame) {
  core::RxContent content;
  content.step = frame.step;
  if (frame.radar.valid) {
    content.radar = core::RadarMeasurement{frame.radar.gap_m, frame.radar.relative_speed_mps};
  }
  content.delivered.reserve(frame.delivered._length);
  for (uint32_t i = 0; i < frame.delivered._length; ++i) {
    content.delivered.push_back(from_wire(frame.delivered._buffer[i]));
  }
  return content;
}

platoon_wire_LinkEvent to_wire(const core::LinkRow& row) {
  platoon_wire_LinkEvent event{};
  event.sender = static_cast<uint16_t>(row.sender);
  event.receiver = static_cast<uint16_t>(row.receiver);
  event.seq = row.seq;
  event.step = row.step;
  event.outcome = static_cast<platoon_wire_LinkOutcome>(row.outcome);
  event.reason = static_cast<platoon_wire_LossReason>(row.reason);
  event.ipg_state = row.ipg_state;
  event.distance_m = row.distance_m;
  event.itt_ms = row.itt_ms;
  event.profile_id = row.profile_id;
  return event;
}

core::LinkRow from_wire(const platoon_wire_LinkEvent& event) {
  return core::LinkRow{event.step,
                       event.sender,
                       event.receiver,
                       event.seq,
                       static_cast<core::LinkOutcome>(event.outcome),
                       static_cast<core::LossReason>(event.reason),
                       event.ipg_state,
                       event.distance_m,
                       event.itt_ms,
                       event.profile_id};
}

namespace {
using Scope = core::ProfileTarget::Scope;
constexpr std::pair<platoon_wire_TargetScope, Scope> kScopes[] = {
    {platoon_wire_TARGET_ALL, Scope::All},
    {platoon_wire_TARGET_LINK, Scope::Link},
    {platoon_wire_TARGET_SENDER, Scope::Sender},
    {platoon_wire_TARGET_RECEIVER, Scope::Receiver},
    {platoon_wire_TARGET_DISTANCE, Scope::Distance}};
}  // namespace

core::ProfileTarget target_of(const platoon_wire_ProfileCommand& command) {
  core::ProfileTarget t;
  for (const auto& [wire_scope, scope] : kScopes) {
    if (wire_scope == command.scope) t.scope = scope;
  }
  t.sender = command.sender;
  t.receiver = command.receiver;
  t.min_m = command.min_distance_m;
  t.max_m = command.max_distance_m;
  return t;
}

void set_target(platoon_wire_ProfileCommand& command, const core::ProfileTarget& t) {
  for (const auto& [wire_scope, scope] : kScopes) {
    if (scope == t.scope) command.scope = wire_scope;
  }
  command.sender = static_cast<uint16_t>(t.sender);
  command.receiver = static_cast<uint16_t>(t.receiver);
  command.min_distance_m = t.min_m;
  command.max_distance_m = t.max_m;
}

platoon_wire_VehicleState to_wire(const core::StateRow& row) {
  return platoon_wire_VehicleState{static_cast<uint16_t>(row.vehicle),
                                   row.step,
                                   row.x_m,
                                   row.v_mps,
                                   row.a_mps2,
                                   row.u_mps2,
                                   {},
                                   false};
}

core::StateRow from_wire(const platoon_wire_VehicleState& state) {
  return core::StateRow{state.step,  state.vehicle, state.x_m,
                        state.v_mps, state.a_mps2,  state.u_mps2};
}

platoon_wire_Rejections to_wire(const core::RejectionCounters& c) {
  return platoon_wire_Rejections{c.non_finite, c.unknown_id, c.replayed, c.out_of_window,
                                 c.malformed};
}

core::RejectionCounters from_wire(const platoon_wire_Rejections& r) {
  return core::RejectionCounters{r.non_finite, r.unknown_id, r.replayed, r.out_of_window,
                                 r.malformed};
}

}  // namespace platoon::dds
