#pragma once
// A CAN frame independent of the socket API: 11-bit id, up to 64 data bytes,
// classic or FD. The socket layer converts to struct can_frame / canfd_frame.
#include <array>
#include <cstdint>
#include <span>

namespace platoon::can {

struct Frame {
  std::uint32_t id = 0;  // 11-bit standard id
  std::uint8_t len = 0;  // data bytes: 0..8 classic, up to 64 FD
  bool fd = false;       // CAN FD frame (FDF; sent with BRS)
  std::array<std::uint8_t, 64> data{};

  std::span<const std::uint8_t> payload() const { return {data.data(), len}; }
};

}  // namespace platoon::can
