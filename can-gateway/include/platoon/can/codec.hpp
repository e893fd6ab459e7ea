#pragma once
// The frames of can-gateway/dbc/platoon.dbc: one table of signal definitions
// (checked against the DBC file by tests/unit/can), a generic Intel-order
// packer over it, and typed encode/decode of the three messages.
//
// Every message: 8 bytes, Counter at bits 48..51, Crc in byte 7 over the data
// id (CAN id as 2 little-endian bytes) and bytes 0..6.
#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

#include "platoon/can/frame.hpp"

namespace platoon::can {

inline constexpr unsigned kMaxVehicles = 16;
inline constexpr std::uint32_t kCommandBaseId = 0x100;
inline constexpr std::uint32_t kFeedbackBaseId = 0x200;
inline constexpr std::uint32_t kStatusBaseId = 0x300;
inline constexpr std::uint8_t kPayloadBytes = 8;

struct SignalSpec {
  std::string_view name;
  unsigned start_bit;  // Intel (little endian) start bit, DBC numbering
  unsigned length;
  bool is_signed;
  double factor;
  double offset;
  double min;
  double max;
  std::string_view unit;
};

struct MessageSpec {
  std::string_view name_prefix;  // "ACC_CMD" -> ACC_CMD_V0..V15
  std::uint32_t base_id;
  std::uint8_t dlc;
  std::span<const SignalSpec> signals;
};

enum class MessageKind { Command, Feedback, Status };

// Index order: Command, Feedback, Status.
std::span<const MessageSpec> messages();
const MessageSpec& message(MessageKind kind);
const SignalSpec& signal(MessageKind kind, std::string_view name);  // throws if unknown

// Generic access by signal definition, on an 8-byte Intel payload.
// Physical -> raw: round((v - offset) / factor), saturated to [min, max].
void pack_physical(std::span<std::uint8_t> payload, const SignalSpec& s, double value);
void pack_raw(std::span<std::uint8_t> payload, const SignalSpec& s, std::uint64_t raw);
std::uint64_t unpack_raw(std::span<const std::uint8_t> payload, const SignalSpec& s);
double unpack_physical(std::span<const std::uint8_t> payload, const SignalSpec& s);

// Frame id of vehicle v (v < kMaxVehicles) for a message kind.
std::uint32_t frame_id(MessageKind kind, unsigned vehicle);
// The kind and vehicle of a frame id, if it is one of ours.
struct IdInfo {
  MessageKind kind;
  unsigned vehicle;
};
std::optional<IdInfo> classify(std::uint32_t id);

// CRC of the frame's protected part (data id + bytes 0..6).
std::uint8_t frame_crc(std::uint32_t id, std::span<const std::uint8_t> payload);

enum class GatewayState : std::uint8_t { Startup = 0, Forwarding = 1, Watchdog = 2 };

struct CommandFrame {
  double accel_mps2 = 0.0;
  bool valid = false;
  bool safe_stop = false;
  std::uint16_t step = 0;  // command step mod 65536
  std::uint8_t counter = 0;
};
struct FeedbackFrame {
  double speed_mps = 0.0;
  double accel_mps2 = 0.0;
  bool ecu_ok = false;
  std::uint8_t rx_errors = 0;
  std::uint8_t counter = 0;
};
struct StatusFrame {
  GatewayState state = GatewayState::Startup;
  std::uint8_t cmd_rejected = 0;
  std::uint8_t cmd_clamped = 0;
  std::uint8_t fb_rejected = 0;
  std::uint8_t watchdog_trips = 0;
  std::uint8_t counter = 0;
};

// Encoders fill id, len 8, the signals, counter (low 4 bits) and CRC.
Frame encode(unsigned vehicle, const CommandFrame& f, bool fd = false);
Frame encode(unsigned vehicle, const FeedbackFrame& f, bool fd = false);
Frame encode(unsigned vehicle, const StatusFrame& f, bool fd = false);

enum class DecodeError { UnknownId, WrongKind, WrongLength, BadCrc };
std::string_view to_string(DecodeError e);

template <class T>
struct Decoded {
  std::optional<T> value;
  DecodeError error{};
  unsigned vehicle = 0;
  explicit operator bool() const { return value.has_value(); }
};

// Decoders check id kind, length (>= 8) and CRC; never throw.
Decoded<CommandFrame> decode_command(const Frame& frame);
Decoded<FeedbackFrame> decode_feedback(const Frame& frame);
Decoded<StatusFrame> decode_status(const Frame& frame);

}  // namespace platoon::can
