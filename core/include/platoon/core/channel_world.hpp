#pragma once
// The channel emulator's logic, independent of transport: the world (true
// states from the BSMs, radar to the predecessor, link distances) and the
// radio (one erasure process per comm link). Every BSM is accounted for at
// every receiver that listens to its sender: delivered, erased (with the
// model's reason) or unmodeled (it never reached the emulator in time).
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "platoon/core/link_model.hpp"
#include "platoon/core/records.hpp"
#include "platoon/core/scenario.hpp"
#include "platoon/core/vehicle_logic.hpp"

namespace platoon::core {

struct ChannelCounters {
  std::uint64_t tx = 0;  // (BSM, listening receiver) pairs
  std::uint64_t delivered = 0;
  std::uint64_t erased = 0;
  std::uint64_t unmodeled = 0;
  std::uint64_t deadline_misses = 0;  // missing BSMs (per sender)
};

struct WorldStep {
  std::vector<RxContent> frames;  // one per vehicle, index = receiver
  std::vector<LinkRow> events;    // in link bit order
};

class ChannelWorld {
 public:
  explicit ChannelWorld(const Scenario& scenario);

  // bsms[i]: vehicle i's BSM of step k, or empty if it did not arrive (the
  // realtime deadline passed); then its last known state is extrapolated for
  // the world and its links count the BSM as unmodeled.
  WorldStep step(std::uint32_t k, std::span<const std::optional<BsmInfo>> bsms);

  const ChannelCounters& counters() const { return counters_; }
  const std::vector<LinkId>& links() const { return links_; }

 private:
  const Scenario* scenario_;
  std::vector<LinkId> links_;
  std::vector<std::unique_ptr<LinkModel>> models_;  // parallel to links_
  std::vector<std::optional<BsmInfo>> last_known_;
  ChannelCounters counters_;
};

// Runs the whole scenario in one process with the same logic the processes
// run: the reference the DDS run must match byte for byte.
struct RunRecord {
  std::vector<StateRow> states;
  std::vector<LinkRow> links;
  ChannelCounters counters;
};
RunRecord simulate_in_process(const Scenario& scenario);

}  // namespace platoon::core
