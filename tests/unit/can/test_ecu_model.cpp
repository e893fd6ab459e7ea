// EcuModel: first-order lag, speed integration, frame checks, fault injection.
#include <gtest/gtest.h>

#include <cmath>

#include "../../support/fault_table.hpp"
#include "platoon/ecu/ecu_model.hpp"

using namespace platoon;
using namespace std::chrono_literals;

namespace {
ecu::EcuConfig config() {
  ecu::EcuConfig c;
  c.vehicle = 1;
  c.tau_s = 0.2;
  c.initial_speed_mps = 20.0;
  return c;
}
can::Frame command(double a, std::uint8_t counter) {
  return can::encode(1, can::CommandFrame{a, true, false, 0, counter});
}
}  // namespace

TEST(EcuModel, FollowsTheCommandWithAFirstOrderLag) {
  ecu::EcuModel m(config());
  const auto now = ecu::Mono::now();
  ASSERT_EQ(m.on_frame(command(1.0, 0), now), ecu::FrameResult::Accepted);
  m.advance(0.2);  // one time constant
  EXPECT_NEAR(m.accel_mps2(), 1.0 - std::exp(-1.0), 1e-3);
  for (int i = 0; i < 100; ++i) m.advance(0.01);
  EXPECT_NEAR(m.accel_mps2(), 1.0, 0.01);
  EXPECT_GT(m.speed_mps(), 20.8);
  EXPECT_LT(m.speed_mps(), 21.2);
}

TEST(EcuModel, StopsInsteadOfReversing) {
  auto c = config();
  c.initial_speed_mps = 0.5;
  ecu::EcuModel m(c);
  m.on_frame(command(-3.0, 0), ecu::Mono::now());
  for (int i = 0; i < 200; ++i) m.advance(0.01);
  EXPECT_DOUBLE_EQ(m.speed_mps(), 0.0);
  EXPECT_GE(m.accel_mps2(), 0.0);
}

TEST(EcuModel, DropsBadCrcAndCounterAndOtherVehicles) {
  platoon::test::FaultRow fault_row(
      "ECU side: command frames with bad CRC, stuck counter, another vehicle's id",
      "feed them to the ECU emulator", "dropped and counted; the ECU keeps the last good command",
      "refused");
  ecu::EcuModel m(config());
  const auto now = ecu::Mono::now();
  ASSERT_EQ(m.on_frame(command(0.5, 0), now), ecu::FrameResult::Accepted);
  can::Frame bad = command(3.0, 1);
  bad.data[7] = static_cast<std::uint8_t>(bad.data[7] + 1);
  EXPECT_EQ(m.on_frame(bad, now), ecu::FrameResult::BadCrc);
  EXPECT_EQ(m.on_frame(command(3.0, 0), now), ecu::FrameResult::BadCounter);  // repeated
  EXPECT_DOUBLE_EQ(m.command_mps2(), 0.5);  // neither changed the command
  EXPECT_EQ(m.on_frame(can::encode(2, can::CommandFrame{1, true, false, 0, 1}), now),
            ecu::FrameResult::Ignored);
  EXPECT_EQ(m.counters().bad_crc, 1u);
  EXPECT_EQ(m.counters().bad_counter, 1u);
  const auto fb = can::decode_feedback(m.feedback(now));
  ASSERT_TRUE(fb);
  EXPECT_EQ(fb.value->rx_errors, 2);
  EXPECT_TRUE(fb.value->ecu_ok);
  EXPECT_FALSE(can::decode_feedback(m.feedback(now + 1s)).value->ecu_ok);  // command timed out
}

TEST(EcuModel, FeedbackCounterAndCorruptionOnPurpose) {
  auto c = config();
  c.corrupt_crc_every = 4;
  ecu::EcuModel m(c);
  int bad = 0;
  for (int i = 0; i < 20; ++i) {
    const can::Frame f = m.feedback(ecu::Mono::now());
    const auto d = can::decode_feedback(f);
    if (!d) {
      EXPECT_EQ(d.error, can::DecodeError::BadCrc);
      ++bad;
      EXPECT_EQ((i + 1) % 4, 0);
    } else {
      EXPECT_EQ(d.value->counter, i % 16);
      EXPECT_NEAR(d.value->speed_mps, 20.0, 0.005);
    }
  }
  EXPECT_EQ(bad, 5);
  EXPECT_EQ(m.counters().corrupted_on_purpose, 5u);
}
