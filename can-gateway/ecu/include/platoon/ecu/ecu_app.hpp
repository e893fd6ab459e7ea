#pragma once
// The ecu-emulator process: an EcuModel on a SocketCAN interface, in wall
// clock time. epoll over the CAN socket and a timerfd at the feedback period.
#include <chrono>
#include <string>

#include "platoon/ecu/ecu_model.hpp"

namespace platoon::ecu {

struct EcuAppConfig {
  std::string interface = "vcan0";
  EcuConfig model;
  std::chrono::milliseconds feedback_period{20};
  std::chrono::milliseconds stats_interval{5000};
};

class EcuApp {
 public:
  explicit EcuApp(EcuAppConfig config);
  // Until SIGINT/SIGTERM: returns 128+signal. Throws on setup errors.
  int run();

 private:
  EcuAppConfig config_;
};

}  // namespace platoon::ecu
