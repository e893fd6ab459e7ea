// Round trips of the three messages, raw bit layout, saturation, CRC/id checks.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "../../support/fault_table.hpp"
#include "platoon/can/codec.hpp"

using namespace platoon::can;

TEST(Codec, CommandRoundTrip) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> accel(-10.0, 10.0);
  for (unsigned vehicle = 0; vehicle < kMaxVehicles; ++vehicle) {
    for (int i = 0; i < 200; ++i) {
      CommandFrame c;
      c.accel_mps2 = accel(rng);
      c.valid = (i % 3) != 0;
      c.safe_stop = (i % 5) == 0;
      c.step = static_cast<std::uint16_t>(i * 331);
      c.counter = static_cast<std::uint8_t>(i % 16);
      const Frame f = encode(vehicle, c);
      EXPECT_EQ(f.id, 0x100u + vehicle);
      EXPECT_EQ(f.len, 8);
      EXPECT_FALSE(f.fd);
      const auto d = decode_command(f);
      ASSERT_TRUE(d) << to_string(d.error);
      EXPECT_EQ(d.vehicle, vehicle);
      EXPECT_NEAR(d.value->accel_mps2, c.accel_mps2, 0.0005);
      EXPECT_EQ(d.value->valid, c.valid);
      EXPECT_EQ(d.value->safe_stop, c.safe_stop);
      EXPECT_EQ(d.value->step, c.step);
      EXPECT_EQ(d.value->counter, c.counter);
    }
  }
}

TEST(Codec, FeedbackRoundTrip) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> speed(0.0, 655.0), accel(-10.0, 10.0);
  for (int i = 0; i < 500; ++i) {
    FeedbackFrame b{speed(rng), accel(rng), i % 2 == 0, static_cast<std::uint8_t>(i % 256),
                    static_cast<std::uint8_t>(i % 16)};
    const auto d = decode_feedback(encode(3, b, i % 2 == 1));
    ASSERT_TRUE(d);
    EXPECT_NEAR(d.value->speed_mps, b.speed_mps, 0.005);
    EXPECT_NEAR(d.value->accel_mps2, b.accel_mps2, 0.0005);
    EXPECT_EQ(d.value->ecu_ok, b.ecu_ok);
    EXPECT_EQ(d.value->rx_errors, b.rx_errors);
    EXPECT_EQ(d.value->counter, b.counter);
  }
}

TEST(Codec, StatusRoundTrip) {
  StatusFrame s{GatewayState::Watchdog, 7, 200, 3, 255, 9};
  const Frame f = encode(15, s);
  EXPECT_EQ(f.id, 0x30Fu);
  const auto d = decode_status(f);
  ASSERT_TRUE(d);
  EXPECT_EQ(d.value->state, GatewayState::Watchdog);
  EXPECT_EQ(d.value->cmd_rejected, 7);
  EXPECT_EQ(d.value->cmd_clamped, 200);
  EXPECT_EQ(d.value->fb_rejected, 3);
  EXPECT_EQ(d.value->watchdog_trips, 255);
  EXPECT_EQ(d.value->counter, 9);
}

TEST(Codec, KnownCommandBytes) {
  // -1.5 m/s2 = raw -1500 = 0xFA24 little endian; valid + safe = 0x03; step
  // 0x1234; counter 5 in byte 6; CRC over [01 01] + bytes 0..6.
  CommandFrame c{-1.5, true, true, 0x1234, 5};
  const Frame f = encode(1, c);
  EXPECT_EQ(f.id, 0x101u);
  const std::uint8_t expected[7] = {0x24, 0xFA, 0x03, 0x34, 0x12, 0x00, 0x05};
  for (int i = 0; i < 7; ++i) EXPECT_EQ(f.data[static_cast<std::size_t>(i)], expected[i]) << i;
  EXPECT_EQ(f.data[7], frame_crc(0x101, f.payload()));
}

TEST(Codec, SaturatesToTheSignalRange) {
  const auto d = decode_command(encode(0, CommandFrame{50.0, true, false, 0, 0}));
  ASSERT_TRUE(d);
  EXPECT_DOUBLE_EQ(d.value->accel_mps2, 10.0);
  const auto n = decode_command(encode(0, CommandFrame{-50.0, true, false, 0, 0}));
  EXPECT_DOUBLE_EQ(n.value->accel_mps2, -10.0);
  const auto s = decode_feedback(encode(0, FeedbackFrame{-3.0, 0.0, true, 0, 0}));
  EXPECT_DOUBLE_EQ(s.value->speed_mps, 0.0);
}

TEST(Codec, RejectsBadCrcLengthAndKind) {
  platoon::test::FaultRow fault_row("CAN frame with bad CRC, wrong length or wrong kind",
                                    "decode corrupted command/feedback frames",
                                    "rejected with the reason", "refused");
  Frame f = encode(2, FeedbackFrame{20.0, 0.5, true, 0, 1});
  for (std::size_t byte = 0; byte < 8; ++byte) {
    Frame bad = f;
    bad.data[byte] = static_cast<std::uint8_t>(bad.data[byte] ^ 0x10u);
    const auto d = decode_feedback(bad);
    EXPECT_FALSE(d);
    EXPECT_EQ(d.error, DecodeError::BadCrc) << byte;
  }
  Frame moved = f;  // the same bytes under another vehicle's id: the data id is in the CRC
  moved.id = 0x203;
  EXPECT_EQ(decode_feedback(moved).error, DecodeError::BadCrc);
  Frame shorter = f;
  shorter.len = 7;
  EXPECT_EQ(decode_feedback(shorter).error, DecodeError::WrongLength);
  EXPECT_EQ(decode_command(f).error, DecodeError::WrongKind);
  Frame other = f;
  other.id = 0x7FF;
  EXPECT_EQ(decode_feedback(other).error, DecodeError::UnknownId);
}

TEST(Codec, ClassifyAndIds) {
  EXPECT_EQ(frame_id(MessageKind::Command, 4), 0x104u);
  EXPECT_EQ(frame_id(MessageKind::Feedback, 4), 0x204u);
  EXPECT_EQ(frame_id(MessageKind::Status, 4), 0x304u);
  EXPECT_THROW(frame_id(MessageKind::Command, kMaxVehicles), std::out_of_range);
  const auto info = classify(0x20A);
  ASSERT_TRUE(info);
  EXPECT_EQ(info->kind, MessageKind::Feedback);
  EXPECT_EQ(info->vehicle, 10u);
  EXPECT_FALSE(classify(0x110));
  EXPECT_FALSE(classify(0x0FF));
}

TEST(Codec, SignedPackingAtTheEdges) {
  const SignalSpec& s = signal(MessageKind::Command, "AccelCmd");
  std::uint8_t p[8] = {};
  pack_raw(p, s, static_cast<std::uint64_t>(-1));  // only 16 bits written
  EXPECT_EQ(p[0], 0xFF);
  EXPECT_EQ(p[1], 0xFF);
  EXPECT_EQ(p[2], 0x00);
  EXPECT_DOUBLE_EQ(unpack_physical(p, s), -0.001);
  pack_physical(p, s, 0.0);
  EXPECT_EQ(unpack_raw(p, s), 0u);
}
