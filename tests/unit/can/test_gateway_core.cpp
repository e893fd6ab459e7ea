// GatewayCore: commands to frames (counter sequence, CRC, values), status and
// watchdog frames, feedback checks (CRC, counter) and every counter.
#include <gtest/gtest.h>

#include <limits>

#include "platoon/can/codec.hpp"
#include "platoon/gateway/gateway_core.hpp"

using namespace platoon;
using namespace std::chrono_literals;
using can::MonoClock;

namespace {
gateway::GatewayCoreConfig config() {
  gateway::GatewayCoreConfig c;
  c.vehicles = {2, 3};
  c.envelope.watchdog_timeout = 300ms;
  c.envelope.max_jerk_mps3 = 100.0;
  c.status_period = 100ms;
  return c;
}
const MonoClock::time_point t0{std::chrono::seconds(50)};
constexpr std::int64_t kWall = 1'700'000'000'000'000'000;
can::Command cmd(std::uint32_t seq, double a) {
  return {seq, seq, a, true, kWall, static_cast<std::int64_t>(seq) * 100'000'000};
}
}  // namespace

TEST(GatewayCore, CommandsBecomeFramesWithARollingCounter) {
  gateway::GatewayCore core(config());
  for (std::uint32_t k = 0; k < 40; ++k) {
    const double a = 0.01 * k;
    can::Command c = cmd(k, a);
    c.stamp_ns = static_cast<std::int64_t>(k) * 10'000'000;
    const auto frame = core.on_command(2, c, t0 + k * 10ms, kWall);
    ASSERT_TRUE(frame);
    EXPECT_EQ(frame->id, 0x102u);
    const auto d = can::decode_command(*frame);
    ASSERT_TRUE(d);
    EXPECT_EQ(d.value->counter, k % 16);
    EXPECT_NEAR(d.value->accel_mps2, a, 5e-4);
    EXPECT_EQ(d.value->step, k);
    EXPECT_TRUE(d.value->valid);
    EXPECT_FALSE(d.value->safe_stop);
    core.count_write(can::IoStatus::Ok);
  }
  EXPECT_EQ(core.counters().commands_forwarded, 40u);
  EXPECT_EQ(core.counters().frames_sent, 40u);
  EXPECT_FALSE(core.on_command(7, cmd(1, 0.0), t0, kWall));  // not ours
  EXPECT_EQ(core.counters().commands_in, 40u);
}

TEST(GatewayCore, RejectionsAndClampsAreCounted) {
  gateway::GatewayCore core(config());
  EXPECT_FALSE(core.on_command(2, cmd(1, std::numeric_limits<double>::quiet_NaN()), t0, kWall));
  EXPECT_TRUE(core.on_command(2, cmd(2, 40.0), t0, kWall));  // clamped
  EXPECT_FALSE(core.on_command(2, cmd(2, 0.0), t0, kWall));  // repeated seq
  can::Command old = cmd(3, 0.0);
  old.source_time_ns = kWall - 1'000'000'000;
  EXPECT_FALSE(core.on_command(2, old, t0, kWall));
  const auto& c = core.counters();
  EXPECT_EQ(c.rejected_nonfinite, 1u);
  EXPECT_EQ(c.commands_clamped, 1u);
  EXPECT_EQ(c.rejected_out_of_order, 1u);
  EXPECT_EQ(c.rejected_stale, 1u);
  EXPECT_EQ(c.commands_rejected(), 3u);
  // The status frame reports them.
  std::vector<can::Frame> out;
  core.on_tick(t0, out);
  bool seen = false;
  for (const auto& f : out) {
    if (f.id != 0x302) continue;
    const auto s = can::decode_status(f);
    ASSERT_TRUE(s);
    EXPECT_EQ(s.value->state, can::GatewayState::Forwarding);
    EXPECT_EQ(s.value->cmd_rejected, 3);
    EXPECT_EQ(s.value->cmd_clamped, 1);
    seen = true;
  }
  EXPECT_TRUE(seen);
}

TEST(GatewayCore, WatchdogSendsSafeCommandAndStatus) {
  gateway::GatewayCore core(config());
  ASSERT_TRUE(core.on_command(3, cmd(1, 0.5), t0, kWall));
  std::vector<can::Frame> out;
  core.on_tick(t0 + 299ms, out);
  for (const auto& f : out) EXPECT_NE(f.id, 0x103u);  // only status so far
  out.clear();
  core.on_tick(t0 + 300ms, out);
  bool safe = false, status = false;
  for (const auto& f : out) {
    if (f.id == 0x103) {
      const auto d = can::decode_command(f);
      ASSERT_TRUE(d);
      EXPECT_TRUE(d.value->safe_stop);
      EXPECT_DOUBLE_EQ(d.value->accel_mps2, -1.0);
      EXPECT_EQ(d.value->counter, 1);  // the sequence goes on after the last command
      safe = true;
    }
    if (f.id == 0x303) {
      const auto s = can::decode_status(f);
      ASSERT_TRUE(s);
      EXPECT_EQ(s.value->state, can::GatewayState::Watchdog);
      EXPECT_EQ(s.value->watchdog_trips, 1);
      status = true;
    }
  }
  EXPECT_TRUE(safe);
  EXPECT_TRUE(status);
  EXPECT_EQ(core.state(3), can::GatewayState::Watchdog);
  EXPECT_EQ(core.state(2), can::GatewayState::Startup);
  EXPECT_EQ(core.counters().watchdog_trips, 1u);
  EXPECT_LE(core.next_deadline(), t0 + 400ms);
}

TEST(GatewayCore, FeedbackChecks) {
  gateway::GatewayCore core(config());
  auto fb = [](std::uint8_t counter, double v) {
    return can::encode(2, can::FeedbackFrame{v, -0.25, true, 0, counter});
  };
  auto s = core.on_frame(fb(0, 20.0), kWall);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->vehicle, 2u);
  EXPECT_EQ(s->seq, 0u);
  EXPECT_NEAR(s->speed_mps, 20.0, 0.005);
  EXPECT_NEAR(s->accel_mps2, -0.25, 5e-4);
  EXPECT_TRUE(s->counter_ok);
  EXPECT_EQ(s->stamp_ns, kWall);
  can::Frame bad = fb(1, 20.1);
  bad.data[0] = static_cast<std::uint8_t>(bad.data[0] ^ 1u);
  EXPECT_FALSE(core.on_frame(bad, kWall));
  EXPECT_EQ(core.counters().feedback_bad_crc, 1u);
  s = core.on_frame(fb(1, 20.1), kWall);  // the good frame with the same counter
  ASSERT_TRUE(s);
  EXPECT_EQ(s->seq, 1u);
  EXPECT_FALSE(core.on_frame(fb(1, 20.1), kWall));  // repeated
  EXPECT_EQ(core.counters().feedback_bad_counter, 1u);
  s = core.on_frame(fb(3, 20.2), kWall);  // one lost
  ASSERT_TRUE(s);
  EXPECT_FALSE(s->counter_ok);
  EXPECT_EQ(core.counters().feedback_lost, 1u);
  can::Frame shorter = fb(4, 20.0);
  shorter.len = 4;
  EXPECT_FALSE(core.on_frame(shorter, kWall));
  EXPECT_EQ(core.counters().feedback_bad_length, 1u);
  // Our own command frames (loopback) and foreign vehicles are ignored.
  EXPECT_FALSE(core.on_frame(can::encode(2, can::CommandFrame{}), kWall));
  EXPECT_FALSE(core.on_frame(can::encode(9, can::FeedbackFrame{}), kWall));
  EXPECT_EQ(core.counters().frames_ignored, 2u);
  EXPECT_EQ(core.counters().feedback_ok, 3u);
  EXPECT_EQ(core.counters().feedback_rejected(), 3u);
  // And the status frame of vehicle 2 reports the rejected feedback.
  std::vector<can::Frame> out;
  core.on_tick(t0, out);
  for (const auto& f : out)
    if (f.id == 0x302) {
      EXPECT_EQ(can::decode_status(f).value->fb_rejected, 3);
    }
}

TEST(GatewayCore, WriteOutcomesAndConfigValidation) {
  gateway::GatewayCore core(config());
  core.count_write(can::IoStatus::Ok);
  core.count_write(can::IoStatus::NoBuffers);
  core.count_write(can::IoStatus::NetDown);
  EXPECT_EQ(core.counters().frames_sent, 1u);
  EXPECT_EQ(core.counters().frames_dropped, 2u);
  EXPECT_NE(core.counters().summary().find("sent=1 dropped=2"), std::string::npos);
  auto c = config();
  c.vehicles = {};
  EXPECT_THROW(gateway::GatewayCore{c}, std::invalid_argument);
  c = config();
  c.vehicles = {16};
  EXPECT_THROW(gateway::GatewayCore{c}, std::invalid_argument);
  c = config();
  c.envelope.safe_accel_mps2 = -20.0;
  EXPECT_THROW(gateway::GatewayCore{c}, std::invalid_argument);
}
