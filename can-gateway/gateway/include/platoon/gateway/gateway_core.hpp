#pragma once
// The can-gateway's logic without DDS and without a socket: DDS commands in,
// frames to write out; frames read in, VehicleFeedback samples out; periodic
// watchdog and status frames; every counter. GatewayApp feeds it from DDS
// and epoll; tests feed it directly.
#include <chrono>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "platoon/can/can_bus.hpp"
#include "platoon/can/codec.hpp"
#include "platoon/can/counter.hpp"
#include "platoon/can/envelope.hpp"

namespace platoon::gateway {

using can::MonoClock;

struct GatewayCounters {
  std::uint64_t commands_in = 0;         // AccelCommand samples for our vehicles
  std::uint64_t commands_forwarded = 0;  // became a frame (clamped or not)
  std::uint64_t commands_clamped = 0;
  std::uint64_t rejected_nonfinite = 0;
  std::uint64_t rejected_invalid = 0;
  std::uint64_t rejected_stale = 0;
  std::uint64_t rejected_out_of_order = 0;
  std::uint64_t rejected_identity = 0;  // secure mode: not written by agent-<vehicle id>
  std::uint64_t watchdog_trips = 0;
  std::uint64_t watchdog_frames = 0;
  std::uint64_t status_frames = 0;
  std::uint64_t frames_sent = 0;     // write() succeeded
  std::uint64_t frames_dropped = 0;  // write() failed (ENOBUFS, ENETDOWN, ...)
  std::uint64_t feedback_ok = 0;     // published as VehicleFeedback
  std::uint64_t feedback_bad_crc = 0;
  std::uint64_t feedback_bad_counter = 0;  // repeated or out of sequence
  std::uint64_t feedback_bad_length = 0;
  std::uint64_t feedback_lost = 0;   // counter gaps (frames missing)
  std::uint64_t frames_ignored = 0;  // not a feedback frame of ours

  std::uint64_t commands_rejected() const {
    return rejected_nonfinite + rejected_invalid + rejected_stale + rejected_out_of_order +
           rejected_identity;
  }
  std::uint64_t feedback_rejected() const {
    return feedback_bad_crc + feedback_bad_counter + feedback_bad_length;
  }
  std::uint64_t rejected() const { return commands_rejected() + feedback_rejected(); }
  // "sent=.. dropped=.. rejected=.. (...)" for the log.
  std::string summary() const;
};

struct FeedbackSample {
  unsigned vehicle = 0;
  std::uint32_t seq = 0;  // accepted feedback frames of this vehicle, from 0
  double speed_mps = 0.0;
  double accel_mps2 = 0.0;
  bool counter_ok = false;  // counter was exactly +1 (no frame lost)
  bool ecu_ok = false;
  std::uint8_t ecu_rx_errors = 0;
  std::int64_t stamp_ns = 0;  // wall clock at reception
};

struct GatewayCoreConfig {
  std::vector<unsigned> vehicles;
  can::EnvelopeConfig envelope;
  bool fd = false;
  std::chrono::nanoseconds status_period{std::chrono::milliseconds(100)};
  unsigned max_counter_delta = 3;
};

class GatewayCore {
 public:
  explicit GatewayCore(GatewayCoreConfig config);  // throws std::invalid_argument

  bool serves(unsigned vehicle) const { return channels_.count(vehicle) != 0; }
  // A DDS command: the frame to write, if the envelope forwards it.
  std::optional<can::Frame> on_command(unsigned vehicle, const can::Command& command,
                                       MonoClock::time_point now, std::int64_t now_wall_ns);
  // A command for `vehicle` written by another identity than the vehicle's
  // own agent (secure mode): counted, never forwarded.
  void on_unauthorized(unsigned vehicle);
  // Watchdog and status frames due at `now`, appended to `out`.
  void on_tick(MonoClock::time_point now, std::vector<can::Frame>& out);
  // A frame read from the bus: the feedback to publish, if it is a good one.
  std::optional<FeedbackSample> on_frame(const can::Frame& frame, std::int64_t now_wall_ns);
  // The outcome of writing one frame.
  void count_write(can::IoStatus status);

  MonoClock::time_point next_deadline() const;
  const GatewayCounters& counters() const { return counters_; }
  can::GatewayState state(unsigned vehicle) const;

 private:
  struct Channel {
    explicit Channel(const GatewayCoreConfig& c)
        : envelope(c.envelope), fb_check(c.max_counter_delta) {}
    can::CommandEnvelope envelope;
    can::RollingCounter cmd_counter;
    can::RollingCounter status_counter;
    can::CounterCheck fb_check;
    std::uint32_t fb_seq = 0;
    std::uint64_t fb_rejected = 0;
    std::uint64_t cmd_rejected = 0;
    std::uint64_t cmd_clamped = 0;
    MonoClock::time_point next_status{};
    can::GatewayState reported = can::GatewayState::Startup;
  };
  can::Frame command_frame(unsigned vehicle, Channel& ch, const can::Output& out);
  can::Frame status_frame(unsigned vehicle, Channel& ch);

  GatewayCoreConfig config_;
  std::map<unsigned, Channel> channels_;
  GatewayCounters counters_;
};

}  // namespace platoon::gateway
