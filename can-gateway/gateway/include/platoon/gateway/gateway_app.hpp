#pragma once
// The can-gateway process: AccelCommand (DDS) -> envelope -> ACC_CMD frames on
// a SocketCAN interface; ECU_FB frames -> counter/CRC checks -> DDS
// VehicleFeedback; watchdog and GW_STATUS frames. One epoll loop in the
// can-utils style (eventfd woken by the DDS listener, the CAN socket, a
// deadline for the watchdog), every errno handled on purpose.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "platoon/can/can_bus.hpp"
#include "platoon/can/envelope.hpp"
#include "platoon/dds/security.hpp"
#include "platoon/gateway/gateway_core.hpp"

namespace platoon::gateway {

struct GatewayConfig {
  std::string interface = "vcan0";
  bool fd = false;  // CAN FD frames (same 8-byte layout)
  std::vector<unsigned> vehicles;
  std::uint32_t domain_id = 0;
  std::string dds_config_xml;
  // Secure mode: the one identity that may command each served vehicle (the
  // GUID prefix of its agent-<id> certificate; dds::identity_prefix). A
  // command written by any other participant is counted (rejected_identity),
  // logged and dropped. Empty: plain DDS, which cannot tell writers apart.
  std::map<unsigned, dds::IdentityPrefix> commanders;
  can::EnvelopeConfig envelope;
  std::chrono::nanoseconds status_period{std::chrono::milliseconds(100)};
  unsigned max_counter_delta = 3;
  std::chrono::milliseconds stats_interval{5000};
  std::chrono::milliseconds reopen_interval{500};
  // Opens the bus; empty: a CanSocket on `interface`. Returns nullptr and
  // sets `error` when it cannot (the interface vanished: retried).
  std::function<std::unique_ptr<can::CanBus>(std::string& error)> bus_factory;
  // Benchmark hook: after every write() of a frame.
  std::function<void(const can::Frame&, can::IoStatus)> on_write;
};

// Latency of forwarded commands: DDS source timestamp to write() returned.
struct LatencyStats {
  std::size_t count = 0;
  double p50_us = 0, p99_us = 0, max_us = 0;
};

class GatewayApp {
 public:
  explicit GatewayApp(GatewayConfig config);  // validates; throws std::invalid_argument
  ~GatewayApp();
  GatewayApp(const GatewayApp&) = delete;
  GatewayApp& operator=(const GatewayApp&) = delete;

  // Runs until SIGINT/SIGTERM (returns 128+signal) or request_stop() (0).
  // Throws during setup (DDS, first socket open) only.
  int run();
  // Thread-safe: makes run() return 0 within one loop turn.
  void request_stop();
  // Counters as of the end of run().
  const GatewayCounters& counters() const;
  LatencyStats latency() const;  // over the whole run, after run() returned
  // The gateway's own part: DDS listener -> write() returned.
  LatencyStats gateway_latency() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace platoon::gateway
