#pragma once
// Move-only owner of one SocketCAN raw socket bound to an interface by name.
// Built by a factory that returns the socket or the error (no exceptions on
// the control path); non-blocking; optional CAN FD frames.
#include <optional>
#include <string>
#include <system_error>

#include "platoon/can/can_bus.hpp"

namespace platoon::can {

class CanSocket final : public CanBus {
 public:
  struct Opened;
  // socket(PF_CAN, SOCK_RAW|SOCK_NONBLOCK|SOCK_CLOEXEC, CAN_RAW), optional
  // CAN_RAW_FD_FRAMES, error frames for bus-off/controller problems, bind.
  static Opened open(const std::string& interface, bool fd_frames);

  ~CanSocket() override;
  CanSocket(CanSocket&& other) noexcept;
  CanSocket& operator=(CanSocket&& other) noexcept;
  CanSocket(const CanSocket&) = delete;
  CanSocket& operator=(const CanSocket&) = delete;

  int fd() const override { return fd_; }
  IoStatus write(const Frame& frame) override;
  IoStatus read(Frame& frame) override;
  int last_errno() const override { return errno_; }
  const std::string& interface() const { return interface_; }

 private:
  CanSocket(int fd, std::string interface, bool fd_frames)
      : fd_(fd), interface_(std::move(interface)), fd_frames_(fd_frames) {}
  int fd_ = -1;
  std::string interface_;
  bool fd_frames_ = false;
  int errno_ = 0;
};

struct CanSocket::Opened {
  std::optional<CanSocket> socket;
  std::error_code error;  // set when socket is empty
  std::string what;       // which call failed
};

}  // namespace platoon::can
