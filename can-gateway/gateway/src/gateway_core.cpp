#include "platoon/gateway/gateway_core.hpp"

#include <fmt/format.h>

#include <stdexcept>

namespace platoon::gateway {

std::string GatewayCounters::summary() const {
  return fmt::format(
      "sent={} dropped={} rejected={} (commands in={} forwarded={} clamped={} nonfinite={} "
      "invalid={} stale={} out_of_order={} identity={}; watchdog trips={} frames={}; status "
      "frames={}; "
      "feedback ok={} bad_crc={} bad_counter={} bad_length={} lost={}; ignored={})",
      frames_sent, frames_dropped, rejected(), commands_in, commands_forwarded, commands_clamped,
      rejected_nonfinite, rejected_invalid, rejected_stale, rejected_out_of_order,
      rejected_identity, watchdog_trips, watchdog_frames, status_frames, feedback_ok,
      feedback_bad_crc, feedback_bad_counter, feedback_bad_length, feedback_lost, frames_ignored);
}

GatewayCore::GatewayCore(GatewayCoreConfig config) : config_(std::move(config)) {
  if (config_.vehicles.empty()) throw std::invalid_argument("no vehicle ids to serve");
  const auto& e = config_.envelope;
  if (!(e.min_accel_mps2 < e.max_accel_mps2) || !(e.max_jerk_mps3 > 0.0) ||
      e.safe_accel_mps2 < e.min_accel_mps2 || e.safe_accel_mps2 > e.max_accel_mps2 ||
      e.watchdog_timeout.count() <= 0 || e.safe_period.count() <= 0)
    throw std::invalid_argument(
        "envelope: need min accel < max accel, jerk > 0, the safe command inside the "
        "limits and positive watchdog/safe periods");
  for (unsigned v : config_.vehicles) {
    if (v >= can::kMaxVehicles)
      throw std::invalid_argument(
          fmt::format("vehicle {} has no CAN ids (0..{})", v, can::kMaxVehicles - 1));
    channels_.try_emplace(v, config_);
  }
}

can::Frame GatewayCore::command_frame(unsigned vehicle, Channel& ch, const can::Output& out) {
  can::CommandFrame f;
  f.accel_mps2 = out.accel_mps2;
  f.valid = true;
  f.safe_stop = out.safe_stop;
  f.step = static_cast<std::uint16_t>(out.step & 0xFFFFu);
  f.counter = ch.cmd_counter.next();
  return can::encode(vehicle, f, config_.fd);
}

can::Frame GatewayCore::status_frame(unsigned vehicle, Channel& ch) {
  can::StatusFrame s;
  s.state = ch.envelope.state();
  s.cmd_rejected = static_cast<std::uint8_t>(ch.cmd_rejected & 0xFFu);
  s.cmd_clamped = static_cast<std::uint8_t>(ch.cmd_clamped & 0xFFu);
  s.fb_rejected = static_cast<std::uint8_t>(ch.fb_rejected & 0xFFu);
  s.watchdog_trips = static_cast<std::uint8_t>(ch.envelope.watchdog_trips() & 0xFFu);
  s.counter = ch.status_counter.next();
  ch.reported = s.state;
  ++counters_.status_frames;
  return can::encode(vehicle, s, config_.fd);
}

std::optional<can::Frame> GatewayCore::on_command(unsigned vehicle, const can::Command& command,
                                                  MonoClock::time_point now,
                                                  std::int64_t now_wall_ns) {
  auto it = channels_.find(vehicle);
  if (it == channels_.end()) return std::nullopt;
  Channel& ch = it->second;
  ++counters_.commands_in;
  const auto result = ch.envelope.on_command(command, now, now_wall_ns);
  switch (result.verdict) {
    case can::Verdict::Forwarded:
      break;
    case can::Verdict::Clamped:
      ++counters_.commands_clamped;
      ++ch.cmd_clamped;
      break;
    case can::Verdict::RejectedNonFinite:
      ++counters_.rejected_nonfinite;
      break;
    case can::Verdict::RejectedInvalid:
      ++counters_.rejected_invalid;
      break;
    case can::Verdict::RejectedStale:
      ++counters_.rejected_stale;
      break;
    case can::Verdict::RejectedOutOfOrder:
      ++counters_.rejected_out_of_order;
      break;
  }
  if (!result.output) {
    ++ch.cmd_rejected;
    return std::nullopt;
  }
  ++counters_.commands_forwarded;
  return command_frame(vehicle, ch, *result.output);
}

void GatewayCore::on_unauthorized(unsigned vehicle) {
  auto it = channels_.find(vehicle);
  if (it == channels_.end()) return;
  ++counters_.commands_in;
  ++counters_.rejected_identity;
  ++it->second.cmd_rejected;
}

void GatewayCore::on_tick(MonoClock::time_point now, std::vector<can::Frame>& out) {
  for (auto& [vehicle, ch] : channels_) {
    const std::uint64_t trips_before = ch.envelope.watchdog_trips();
    if (auto safe = ch.envelope.on_tick(now)) {
      ++counters_.watchdog_frames;
      out.push_back(command_frame(vehicle, ch, *safe));
    }
    counters_.watchdog_trips += ch.envelope.watchdog_trips() - trips_before;
    // A status frame every period, and at once when the state changes.
    if (now >= ch.next_status || ch.envelope.state() != ch.reported) {
      out.push_back(status_frame(vehicle, ch));
      ch.next_status = now + config_.status_period;
    }
  }
}

std::optional<FeedbackSample> GatewayCore::on_frame(const can::Frame& frame,
                                                    std::int64_t now_wall_ns) {
  const auto info = can::classify(frame.id);
  if (!info || info->kind != can::MessageKind::Feedback || !serves(info->vehicle)) {
    ++counters_.frames_ignored;  // our own commands/status (loopback), other nodes
    return std::nullopt;
  }
  Channel& ch = channels_.at(info->vehicle);
  const auto decoded = can::decode_feedback(frame);
  if (!decoded) {
    if (decoded.error == can::DecodeError::BadCrc)
      ++counters_.feedback_bad_crc;
    else
      ++counters_.feedback_bad_length;
    ++ch.fb_rejected;
    return std::nullopt;
  }
  const can::CounterResult c = ch.fb_check.check(decoded.value->counter);
  if (!can::CounterCheck::accepted(c)) {
    ++counters_.feedback_bad_counter;
    ++ch.fb_rejected;
    return std::nullopt;
  }
  counters_.feedback_lost += ch.fb_check.last_lost();
  ++counters_.feedback_ok;
  FeedbackSample s;
  s.vehicle = info->vehicle;
  s.seq = ch.fb_seq++;
  s.speed_mps = decoded.value->speed_mps;
  s.accel_mps2 = decoded.value->accel_mps2;
  s.counter_ok = c == can::CounterResult::Ok || c == can::CounterResult::Initial;
  s.ecu_ok = decoded.value->ecu_ok;
  s.ecu_rx_errors = decoded.value->rx_errors;
  s.stamp_ns = now_wall_ns;
  return s;
}

void GatewayCore::count_write(can::IoStatus status) {
  if (status == can::IoStatus::Ok)
    ++counters_.frames_sent;
  else
    ++counters_.frames_dropped;
}

MonoClock::time_point GatewayCore::next_deadline() const {
  auto next = MonoClock::time_point::max();
  for (const auto& [vehicle, ch] : channels_) {
    next = std::min(next, ch.envelope.next_deadline());
    next = std::min(next, ch.next_status);
  }
  return next;
}

can::GatewayState GatewayCore::state(unsigned vehicle) const {
  return channels_.at(vehicle).envelope.state();
}

}  // namespace platoon::gateway
