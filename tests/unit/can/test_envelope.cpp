// The safety envelope: accel and jerk clamping, NaN/inf, invalid, stale and
// out-of-order rejection, the watchdog and its jerk-limited safe command.
#include <gtest/gtest.h>

#include <limits>

#include "../../support/fault_table.hpp"
#include "platoon/can/envelope.hpp"

using namespace platoon::can;
using namespace std::chrono_literals;

namespace {
struct Envelope : ::testing::Test {
  EnvelopeConfig config() {
    EnvelopeConfig c;
    c.min_accel_mps2 = -6.0;
    c.max_accel_mps2 = 3.0;
    c.max_jerk_mps3 = 10.0;
    c.max_age = 250ms;
    c.watchdog_timeout = 300ms;
    c.safe_accel_mps2 = -1.0;
    c.safe_period = 100ms;
    return c;
  }
  MonoClock::time_point t0{std::chrono::seconds(1000)};
  std::int64_t wall0 = 1'700'000'000'000'000'000;
  Command cmd(std::uint32_t seq, double a, std::int64_t age_ns = 0) {
    return Command{seq,
                   seq,
                   a,
                   true,
                   wall0 + static_cast<std::int64_t>(seq) * 100'000'000 - age_ns,
                   static_cast<std::int64_t>(seq) * 100'000'000};
  }
  std::int64_t wall(std::uint32_t seq) {
    return wall0 + static_cast<std::int64_t>(seq) * 100'000'000;
  }
  MonoClock::time_point at(std::uint32_t seq) { return t0 + seq * 100ms; }
};
}  // namespace

TEST_F(Envelope, ForwardsACommandInsideTheEnvelope) {
  CommandEnvelope e(config());
  EXPECT_EQ(e.state(), GatewayState::Startup);
  const auto r = e.on_command(cmd(1, 0.5), at(1), wall(1));
  EXPECT_EQ(r.verdict, Verdict::Forwarded);
  ASSERT_TRUE(r.output);
  EXPECT_DOUBLE_EQ(r.output->accel_mps2, 0.5);
  EXPECT_FALSE(r.output->safe_stop);
  EXPECT_EQ(e.state(), GatewayState::Forwarding);
}

TEST_F(Envelope, ClampsAccelerationToTheLimits) {
  CommandEnvelope e(config());
  auto r = e.on_command(cmd(1, 50.0), at(1), wall(1));
  EXPECT_EQ(r.verdict, Verdict::Clamped);
  EXPECT_DOUBLE_EQ(r.output->accel_mps2, 3.0);
  CommandEnvelope f(config());
  r = f.on_command(cmd(1, -50.0), at(1), wall(1));
  EXPECT_EQ(r.verdict, Verdict::Clamped);
  EXPECT_DOUBLE_EQ(r.output->accel_mps2, -6.0);
}

TEST_F(Envelope, ClampsJerkBetweenFrames) {
  CommandEnvelope e(config());
  e.on_command(cmd(1, 0.0), at(1), wall(1));
  // 100 ms later at 10 m/s^3: at most 1 m/s^2 of change.
  auto r = e.on_command(cmd(2, 3.0), at(2), wall(2));
  EXPECT_EQ(r.verdict, Verdict::Clamped);
  EXPECT_NEAR(r.output->accel_mps2, 1.0, 1e-9);
  r = e.on_command(cmd(3, 3.0), at(3), wall(3));
  EXPECT_NEAR(r.output->accel_mps2, 2.0, 1e-9);
  r = e.on_command(cmd(4, -6.0), at(4), wall(4));
  EXPECT_NEAR(r.output->accel_mps2, 1.0, 1e-9);
  r = e.on_command(cmd(5, 0.5), at(5), wall(5));
  EXPECT_EQ(r.verdict, Verdict::Forwarded);
  EXPECT_DOUBLE_EQ(r.output->accel_mps2, 0.5);
}

TEST_F(Envelope, RejectsNonFiniteAndInvalid) {
  platoon::test::FaultRow fault_row("AccelCommand with NaN/inf or valid = false",
                                    "gateway envelope", "rejected and counted, never on the bus",
                                    "refused");
  CommandEnvelope e(config());
  for (double bad :
       {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
        -std::numeric_limits<double>::infinity()}) {
    const auto r = e.on_command(cmd(1, bad), at(1), wall(1));
    EXPECT_EQ(r.verdict, Verdict::RejectedNonFinite);
    EXPECT_FALSE(r.output);
  }
  Command invalid = cmd(1, 0.2);
  invalid.valid = false;
  EXPECT_EQ(e.on_command(invalid, at(1), wall(1)).verdict, Verdict::RejectedInvalid);
  EXPECT_EQ(e.state(), GatewayState::Startup);  // nothing accepted yet
  // A rejected sequence number can still be used by a good command.
  EXPECT_EQ(e.on_command(cmd(1, 0.2), at(1), wall(1)).verdict, Verdict::Forwarded);
}

TEST_F(Envelope, RejectsStaleAndOutOfOrder) {
  platoon::test::FaultRow fault_row("AccelCommand replayed, stale or out of order",
                                    "gateway envelope", "rejected and counted, never on the bus",
                                    "refused");
  CommandEnvelope e(config());
  EXPECT_EQ(e.on_command(cmd(1, 0.1, 300'000'000), at(1), wall(1)).verdict, Verdict::RejectedStale);
  EXPECT_EQ(e.on_command(cmd(1, 0.1, 200'000'000), at(1), wall(1)).verdict, Verdict::Forwarded);
  EXPECT_EQ(e.on_command(cmd(5, 0.1), at(5), wall(5)).verdict, Verdict::Forwarded);
  EXPECT_EQ(e.on_command(cmd(4, 0.1), at(5), wall(5)).verdict, Verdict::RejectedOutOfOrder);
  EXPECT_EQ(e.on_command(cmd(5, 0.1), at(5), wall(5)).verdict, Verdict::RejectedOutOfOrder);
}

TEST_F(Envelope, WatchdogFiresAfterTheTimeoutAndRepeatsTheSafeCommand) {
  platoon::test::FaultRow fault_row(
      "commands stop (agent or DDS gone)", "gateway watchdog",
      "after the timeout the configured safe command, never the stale one", "survived");
  CommandEnvelope e(config());
  EXPECT_FALSE(e.on_tick(at(0) + 10s));  // never before the first command
  e.on_command(cmd(1, 0.0), at(1), wall(1));
  EXPECT_EQ(e.next_deadline(), at(1) + 300ms);
  EXPECT_FALSE(e.on_tick(at(1) + 299ms));
  EXPECT_EQ(e.state(), GatewayState::Forwarding);
  auto s = e.on_tick(at(1) + 300ms);
  ASSERT_TRUE(s);
  EXPECT_TRUE(s->safe_stop);
  EXPECT_EQ(e.state(), GatewayState::Watchdog);
  EXPECT_EQ(e.watchdog_trips(), 1u);
  EXPECT_DOUBLE_EQ(s->accel_mps2, -1.0);  // 300 ms at 10 m/s^3 allows 3 m/s^2 of change
  EXPECT_FALSE(e.on_tick(at(1) + 350ms));
  EXPECT_EQ(e.next_deadline(), at(1) + 400ms);
  s = e.on_tick(at(1) + 400ms);
  ASSERT_TRUE(s);
  EXPECT_DOUBLE_EQ(s->accel_mps2, -1.0);
  // A fresh command ends the watchdog.
  const auto r = e.on_command(cmd(10, -0.5), at(10), wall(10));
  EXPECT_EQ(r.verdict, Verdict::Forwarded);
  EXPECT_EQ(e.state(), GatewayState::Forwarding);
  EXPECT_FALSE(e.on_tick(at(10) + 100ms));
  EXPECT_TRUE(e.on_tick(at(10) + 300ms));
  EXPECT_EQ(e.watchdog_trips(), 2u);
}

TEST_F(Envelope, JerkUsesTheCommandStampsNotTheirArrival) {
  CommandEnvelope e(config());
  e.on_command(cmd(1, 0.0), at(1), wall(1));
  // Stamped 100 ms apart, delivered together: 1 m/s^2 of change allowed.
  Command burst = cmd(2, 0.9);
  burst.source_time_ns = wall(1);
  const auto r = e.on_command(burst, at(1) + 1ms, wall(1));
  EXPECT_EQ(r.verdict, Verdict::Forwarded);
  EXPECT_DOUBLE_EQ(r.output->accel_mps2, 0.9);
  // Stamped 10 ms apart, delivered 100 ms apart: 0.1 m/s^2.
  Command close = cmd(3, 0.0);
  close.stamp_ns = burst.stamp_ns + 10'000'000;
  EXPECT_NEAR(e.on_command(close, at(3), wall(3)).output->accel_mps2, 0.8, 1e-9);
}

TEST_F(Envelope, SafeCommandIsJerkLimited) {
  EnvelopeConfig c = config();
  c.watchdog_timeout = 100ms;
  c.max_jerk_mps3 = 5.0;
  c.safe_period = 100ms;
  CommandEnvelope e(c);
  e.on_command(cmd(1, 2.0), at(1), wall(1));
  const auto s = e.on_tick(at(1) + 100ms);  // 0.5 m/s^2 per 100 ms
  ASSERT_TRUE(s);
  EXPECT_NEAR(s->accel_mps2, 1.5, 1e-9);
  EXPECT_NEAR(e.on_tick(at(1) + 200ms)->accel_mps2, 1.0, 1e-9);
}
