#include "platoon/emulator/emulator_app.hpp"

#include <spdlog/spdlog.h>

#include <map>
#include <thread>
#include <utility>

#include "platoon/core/channel_world.hpp"
#include "platoon/dds/convert.hpp"
#include "platoon/dds/stop_signal.hpp"
#include "platoon/dds/wire.hpp"

namespace platoon::emulator {

namespace wire = platoon::dds;
using Clock = std::chrono::steady_clock;

struct EmulatorApp::Dds {
  Dds(const EmulatorConfig& config, unsigned vehicles)
      : participant(config.domain_id, config.dds_config_xml),
        bsm_topic(participant, wire::topic::kBsm),
        bsm_reader(participant, bsm_topic, wire::Qos::lossless()),
        link_topic(participant, wire::topic::kLinkEvents),
        link_writer(participant, link_topic, wire::Qos::lossless()),
        status_topic(participant, wire::topic::kRunStatus),
        status_writer(participant, status_topic, wire::Qos::latest_state()),
        waitset(participant) {
    rx_topics.reserve(vehicles);
    rx_writers.reserve(vehicles);
    for (unsigned i = 0; i < vehicles; ++i) {
      rx_topics.emplace_back(participant, wire::topic::rx_frame_for(i));
      rx_writers.emplace_back(participant, rx_topics.back(), wire::Qos::lossless());
    }
    waitset.attach(bsm_reader);
  }

  wire::Participant participant;
  wire::Topic<platoon_wire_Bsm> bsm_topic;
  wire::Reader<platoon_wire_Bsm> bsm_reader;
  wire::Topic<platoon_wire_LinkEventBatch> link_topic;
  wire::Writer<platoon_wire_LinkEventBatch> link_writer;
  wire::Topic<platoon_wire_RunStatus> status_topic;
  wire::Writer<platoon_wire_RunStatus> status_writer;
  std::vector<wire::Topic<platoon_wire_RxFrame>> rx_topics;
  std::vector<wire::Writer<platoon_wire_RxFrame>> rx_writers;
  wire::WaitSet waitset;

  // Every agent and recorder matched on every topic, so nothing written from
  // now on can be lost to discovery.
  bool discovered(unsigned vehicles, unsigned recorders) const {
    if (bsm_reader.matched() < vehicles) return false;
    for (const auto& writer : rx_writers) {
      if (writer.matched() < 1) return false;
    }
    return link_writer.matched() >= recorders && status_writer.matched() >= recorders;
  }
};

namespace {

core::Scenario load_with_overrides(const EmulatorConfig& config) {
  core::Scenario scenario = core::load_scenario(config.scenario_file);
  if (config.seed) scenario.seed = *config.seed;
  if (config.clock) scenario.clock = *config.clock;
  return scenario;
}

platoon_wire_RunStatus make_status(platoon_wire_RunPhase phase, std::uint32_t step,
                                   const core::ChannelCounters& c) {
  return platoon_wire_RunStatus{
      phase, step, c.tx, c.delivered, c.erased, c.unmodeled, c.deadline_misses};
}

// Every agent and recorder matched on every topic, so nothing written from
// now on can be lost to discovery.

}  // namespace

EmulatorApp::EmulatorApp(EmulatorConfig config)
    : config_(std::move(config)), scenario_(load_with_overrides(config_)) {}

EmulatorApp::~EmulatorApp() = default;

int EmulatorApp::run() {
  const unsigned n = scenario_.vehicles;
  const std::uint32_t steps = scenario_.steps();
  Dds d(config_, n);

  const auto discovery_deadline = Clock::now() + config_.discovery_timeout;
  while (!d.discovered(n, config_.expect_recorders)) {
    if (int sig = dds::stop_signal()) return 128 + sig;
    if (Clock::now() > discovery_deadline) {
      spdlog::error("discovery timed out after {} ms: {} of {} agents' Bsm writers matched",
                    config_.discovery_timeout.count(), d.bsm_reader.matched(), n);
      return 3;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  spdlog::info("{}: {} vehicles, {} steps, {} clock, channel {}, seed {}", scenario_.name, n, steps,
               core::to_string(scenario_.clock), core::model_name(scenario_.channel),
               scenario_.seed);

  core::ChannelWorld world(scenario_);
  const bool realtime = scenario_.clock == core::Clock::Realtime;
  const auto step_period =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(scenario_.step_s));
  const auto start = Clock::now();

  std::vector<std::map<std::uint32_t, core::BsmInfo>> pending(n);
  std::vector<std::optional<core::BsmInfo>> bsms(n);
  std::vector<platoon_wire_DeliveredBsm> delivered_storage;
  std::vector<platoon_wire_LinkEvent> event_storage;
  std::uint64_t late_bsms = 0, unknown_senders = 0, write_errors = 0;

  for (std::uint32_t k = 0; k < steps; ++k) {
    const auto tick = start + step_period * (k + 1);
    auto last_progress = Clock::now();
    for (;;) {
      d.bsm_reader.take_each([&](const platoon_wire_Bsm& bsm) {
        if (bsm.sender >= n) {
          ++unknown_senders;
        } else if (bsm.seq < k) {
          ++late_bsms;  // already accounted for as a deadline miss
        } else {
          pending[bsm.sender].insert_or_assign(bsm.seq, dds::from_wire(bsm));
        }
        last_progress = Clock::now();
      });
      bool complete = true;
      for (unsigned i = 0; i < n && complete; ++i) complete = pending[i].contains(k);
      if (int sig = dds::stop_signal()) return 128 + sig;
      const auto now = Clock::now();
      if (realtime) {
        // The wall clock, not the agents, ends a realtime step.
        if (now >= tick) break;
        const auto wait = std::min<Clock::duration>(tick - now, std::chrono::milliseconds(100));
        if (complete) {
          std::this_thread::sleep_for(wait);
        } else {
          d.waitset.wait(wait);
        }
      } else {
        if (complete) break;
        if (now - last_progress > config_.stall_timeout) {
          spdlog::error("step {}: no Bsm for {} ms; missing from vehicles:", k,
                        config_.stall_timeout.count());
          for (unsigned i = 0; i < n; ++i) {
            if (!pending[i].contains(k)) spdlog::error("  vehicle {}", i);
          }
          d.status_writer.write(make_status(platoon_wire_PHASE_ABORTED, k, world.counters()));
          return 3;
        }
        d.waitset.wait(std::chrono::milliseconds(100));
      }
    }
    for (unsigned i = 0; i < n; ++i) {
      auto it = pending[i].find(k);
      if (it == pending[i].end()) {
        bsms[i].reset();
      } else {
        bsms[i] = it->second;
        pending[i].erase(it);
      }
    }

    const core::WorldStep out = world.step(k, bsms);
    for (unsigned i = 0; i < n; ++i) {
      const platoon_wire_RxFrame frame =
          dds::to_wire(i, out.frames[i], scenario_.step_s, delivered_storage);
      if (d.rx_writers[i].write(frame) < 0) ++write_errors;
    }
    event_storage.clear();
    for (const core::LinkRow& row : out.events) event_storage.push_back(dds::to_wire(row));
    platoon_wire_LinkEventBatch batch{};
    batch.step = k;
    batch.events._buffer = event_storage.data();
    batch.events._length = static_cast<uint32_t>(event_storage.size());
    batch.events._maximum = batch.events._length;
    batch.events._release = false;
    if (d.link_writer.write(batch) < 0) ++write_errors;
    if (k % 10 == 9)
      d.status_writer.write(make_status(platoon_wire_PHASE_RUNNING, k, world.counters()));
  }

  const core::ChannelCounters& c = world.counters();
  d.status_writer.write(make_status(platoon_wire_PHASE_FINISHED, steps - 1, c));
  // Make sure agents and recorders have everything before the writers go away.
  for (auto& writer : d.rx_writers) writer.wait_for_acks(DDS_SECS(10));
  d.link_writer.wait_for_acks(DDS_SECS(10));
  d.status_writer.wait_for_acks(DDS_SECS(10));
  spdlog::info(
      "finished: tx {} delivered {} erased {} unmodeled {} deadline misses {} late {} "
      "unknown senders {} write errors {}",
      c.tx, c.delivered, c.erased, c.unmodeled, c.deadline_misses, late_bsms, unknown_senders,
      write_errors);
  return write_errors == 0 ? 0 : 4;
}

}  // namespace platoon::emulator
