#pragma once
// A DDS participant that records what a run publishes: every VehicleState,
// every LinkEvent (batched per step), the emulator's RunStatus and the
// answers to profile commands. Samples that do not fit the run are dropped
// and counted; the rest are handed to a RecorderSink as they arrive (the
// recorder keeps no rows: a long run costs no memory here).
//
// Also the run's memory of accepted profile switches: each command the
// emulator accepts is republished on the retained topic (transient local), so
// an emulator restarted mid-run restores them. And it says whom its readers
// have matched (platoon/RecorderMatches), so writers start only once their
// samples will reach it.
#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "platoon.h"
#include "platoon/core/records.hpp"
#include "platoon/core/sample_checks.hpp"
#include "platoon/core/scenario.hpp"
#include "platoon/recording/shard_parts.hpp"
#include "platoon/recording/summary.hpp"

namespace platoon::recording {

// What a recorder hands on, sample by sample (every method optional).
class RecorderSink {
 public:
  virtual ~RecorderSink() = default;
  virtual void on_state(const core::StateRow& /*row*/, bool /*own_clock*/) {}
  virtual void on_batch(std::uint32_t /*step*/, std::span<const core::LinkRow> /*rows*/,
                        std::span<const platoon_wire_SenderStatus> /*senders*/) {}
  virtual void on_status(const platoon_wire_RunStatus& /*status*/) {}
  virtual void on_switch(const ProfileSwitch& /*answer*/) {}
};

// A sink that keeps the state and link rows in memory until the caller takes
// them: the dashboard's observer (which moves them out after each poll) and
// the tests' recorder probe.
class CollectingSink : public RecorderSink {
 public:
  void on_state(const core::StateRow& row, bool /*own_clock*/) override { states.push_back(row); }
  void on_batch(std::uint32_t /*step*/, std::span<const core::LinkRow> rows,
                std::span<const platoon_wire_SenderStatus> /*senders*/) override {
    links.insert(links.end(), rows.begin(), rows.end());
  }
  std::vector<core::StateRow> states;
  std::vector<core::LinkRow> links;
};

// The run's status from the newest RunStatus of each emulator shard (one
// instance per shard; an unsharded emulator is shard 0 of 1): link counters
// summed, the step the slowest shard completed, FINISHED once every shard
// finished, ABORTED when any aborted, first_step the latest shard's.
platoon_wire_RunStatus combined_status(const std::map<unsigned, platoon_wire_RunStatus>& shards);

class Recorder {
 public:
  // Recorder: what `platoon run`/`record` and `analyzer live` are. Its readers
  // are lossless, it publishes RecorderMatches (the agents and the emulator
  // wait until the expected recorders list them) and it retains accepted
  // profile commands for a restarted emulator.
  // Observer (the dashboard): sees the same samples but never changes a run.
  // Its VehicleState and LinkEventBatch readers are best effort (the topic
  // table's observer QoS), so a stalled or killed observer, matched until its
  // lease expires, cannot throttle the run's keep-all writers; it publishes
  // no RecorderMatches, so it never stands in for an expected recorder; it
  // retains no commands.
  enum class Role { Recorder, Observer };

  // Samples that do not fit `scenario` (ids outside the platoon, steps past
  // its end, a LinkEventBatch without exactly its comm links) are dropped and
  // counted, like non-finite numbers and replayed steps. Without a scenario
  // (a live view not told which) only those last checks apply.
  Recorder(std::uint32_t domain_id, const std::string& dds_config_xml,
           const core::Scenario* scenario, Role role = Role::Recorder);
  ~Recorder();
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  // Waits up to `timeout` for data, then takes everything available and hands
  // it to `sink`. Returns the number of samples taken.
  std::size_t poll(std::chrono::milliseconds timeout, RecorderSink& sink);
  // From now on a VehicleState wakes poll() too. Until then only the batches,
  // the RunStatus, the profile answers and the timeout do: for a recording,
  // once every step's batch is in and only states are still to come.
  void wake_on_states();

  // Every shard's RunStatus combined (combined_status), or nullopt.
  const std::optional<platoon_wire_RunStatus>& status() const { return status_; }
  // Every answer to a profile command, in arrival order (repeats of a
  // restarted emulator left out).
  const std::vector<ProfileSwitch>& profile_switches() const { return switches_; }
  // Batches for a step already recorded: a restarted emulator deciding again
  // a step the dead one had finished. The first decision is the one the
  // receivers used, so the repeat is not recorded.
  std::uint32_t repeated_link_batches() const { return repeated_link_batches_; }
  // VehicleState and LinkEventBatch samples dropped by the checks.
  const core::RejectionCounters& rejected() const { return rejected_; }
  // What the agents reported they dropped (the newest count of each), summed.
  core::RejectionCounters agents_rejected() const;
  // Steps the agents ran on their own clock (no RxFrame: emulator gone).
  std::uint64_t own_clock_steps() const { return own_clock_steps_; }
  FaultCounters faults() const;

 private:
  struct Dds;
  struct Commands;
  void take_states(RecorderSink& sink, std::size_t& taken);
  void take_batches(RecorderSink& sink, std::size_t& taken);
  void take_answers(RecorderSink& sink, std::size_t& taken);
  void retain_accepted();

  std::unique_ptr<Dds> dds_;
  std::unique_ptr<Commands> commands_;
  unsigned vehicles_;
  std::uint32_t steps_;
  std::vector<core::LinkId> comm_links_;
  bool check_links_;
  bool states_wake_ = false;
  std::optional<platoon_wire_RunStatus> status_;
  std::map<unsigned, platoon_wire_RunStatus> shard_status_;
  ShardParts shard_parts_;
  std::uint32_t repeated_link_batches_ = 0;
  std::map<unsigned, std::uint32_t> last_state_step_;
  std::map<unsigned, core::RejectionCounters> agents_rejected_;
  core::RejectionCounters rejected_;
  std::uint64_t own_clock_steps_ = 0;
  std::vector<ProfileSwitch> switches_;
};

}  // namespace platoon::recording
