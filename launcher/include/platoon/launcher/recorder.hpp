#pragma once
// A DDS participant that records what a run publishes: every VehicleState,
// every LinkEvent (batched per step) and the emulator's RunStatus.
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "platoon.h"
#include "platoon/core/records.hpp"

namespace platoon::launcher {

class Recorder {
 public:
  Recorder(std::uint32_t domain_id, const std::string& dds_config_xml);
  ~Recorder();
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  // Waits up to `timeout` for data, then takes everything available.
  // Returns the number of samples taken.
  std::size_t poll(std::chrono::milliseconds timeout);

  const std::vector<core::StateRow>& states() const { return states_; }
  const std::vector<core::LinkRow>& links() const { return links_; }
  std::vector<core::StateRow> take_states() { return std::move(states_); }
  std::vector<core::LinkRow> take_links() { return std::move(links_); }
  const std::optional<platoon_wire_RunStatus>& status() const { return status_; }
  std::uint32_t link_batches() const { return link_batches_; }

 private:
  struct Dds;
  std::unique_ptr<Dds> dds_;
  std::vector<core::StateRow> states_;
  std::vector<core::LinkRow> links_;
  std::optional<platoon_wire_RunStatus> status_;
  std::uint32_t link_batches_ = 0;
};

}  // namespace platoon::launcher
