#include "platoon/emulator/emulator_app.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <map>
#include <set>
#include <string_view>
#include <thread>
#include <utility>

#include "platoon/core/channel_world.hpp"
#include "platoon/core/sample_checks.hpp"
#include "platoon/dds/convert.hpp"
#include "platoon/dds/recorder_matches.hpp"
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
        command_topic(participant, wire::topic::kProfileCommand),
        command_reader(participant, command_topic, wire::Qos::durable_commands()),
        retained_topic(participant, wire::topic::kRetainedProfileCommand),
        retained_reader(participant, retained_topic, wire::Qos::latest_state()),
        ack_topic(participant, wire::topic::kProfileAck),
        ack_writer(participant, ack_topic, wire::Qos::durable_commands()),
        recorders(participant),
        waitset(participant) {
    rx_topics.reserve(vehicles);
    rx_writers.reserve(vehicles);
    for (unsigned i = 0; i < vehicles; ++i) {
      rx_topics.emplace_back(participant, wire::topic::rx_frame_for(i));
      rx_writers.emplace_back(participant, rx_topics.back(), wire::Qos::stream());
    }
    waitset.attach(bsm_reader);
  }

  // Every agent and recorder matched on every topic, so nothing written from
  // now on can be lost to discovery. (The recorders' readers must have
  // matched our link writer too, which only they can tell.)
  bool discovered(unsigned vehicles, unsigned expected_recorders) {
    if (bsm_reader.matched() < vehicles) return false;
    for (const auto& writer : rx_writers) {
      if (writer.matched() < 1) return false;
    }
    return link_writer.matched() >= expected_recorders &&
           status_writer.matched() >= expected_recorders &&
           recorders.recorders_listing_us() >= expected_recorders;
  }

  wire::Participant participant;
  wire::Topic<platoon_wire_Bsm> bsm_topic;
  wire::Reader<platoon_wire_Bsm> bsm_reader;
  wire::Topic<platoon_wire_LinkEventBatch> link_topic;
  wire::Writer<platoon_wire_LinkEventBatch> link_writer;
  wire::Topic<platoon_wire_RunStatus> status_topic;
  wire::Writer<platoon_wire_RunStatus> status_writer;
  wire::Topic<platoon_wire_ProfileCommand> command_topic;
  wire::Reader<platoon_wire_ProfileCommand> command_reader;
  wire::Topic<platoon_wire_ProfileCommand> retained_topic;
  wire::Reader<platoon_wire_ProfileCommand> retained_reader;
  wire::Topic<platoon_wire_ProfileAck> ack_topic;
  wire::Writer<platoon_wire_ProfileAck> ack_writer;
  wire::RecorderListing recorders;
  std::vector<wire::Topic<platoon_wire_RxFrame>> rx_topics;
  std::vector<wire::Writer<platoon_wire_RxFrame>> rx_writers;
  wire::WaitSet waitset;
};

namespace {

core::Scenario load_with_overrides(const EmulatorConfig& config) {
  core::Scenario scenario = core::load_scenario(config.scenario_file);
  if (config.seed) scenario.seed = *config.seed;
  if (config.clock) scenario.clock = *config.clock;
  return scenario;
}

platoon_wire_RunStatus make_status(platoon_wire_RunPhase phase, std::uint32_t step,
                                   const core::ChannelCounters& c,
                                   const core::RejectionCounters& rejected) {
  return platoon_wire_RunStatus{phase,
                                step,
                                c.tx,
                                c.delivered,
                                c.erased,
                                c.unmodeled,
                                c.deadline_misses,
                                c.absent,
                                c.absent_steps,
                                dds::to_wire(rejected)};
}

// The agents' Bsms by sender and sequence number, until their step is run;
// which senders are absent (their process is gone) and which asked to rejoin.
class BsmCollector {
 public:
  BsmCollector(unsigned vehicles, core::Clock clock)
      : pending_(vehicles),
        absent_(vehicles, false),
        rejoin_(vehicles, false),
        last_heard_(vehicles, Clock::now()),
        realtime_(clock == core::Clock::Realtime),
        // Lockstep: an honest agent is at most one step ahead (two after an
        // emulator restart); realtime agents on their own clock may be a few
        // more while the emulator restarts.
        window_(realtime_ ? 10 : 2) {}

  // open: a restarted emulator does not know the agents' step yet, so any
  // step ahead is in the window.
  void add(const platoon_wire_Bsm& bsm, std::uint32_t current_step, bool open = false) {
    const core::BsmInfo info = dds::from_wire(bsm);
    if (bsm.seq == platoon_wire_BSM_SEQ_REJOIN && bsm.sender < pending_.size()) {
      // A restarted agent asks to come back; only an absent one can. (It is
      // not "heard": the dead process it replaces must be declared absent.)
      if (absent_[bsm.sender]) rejoin_[bsm.sender] = true;
      return;
    }
    if (const auto rejection =
            core::check_bsm(info, n(), current_step, open ? UINT32_MAX : window_)) {
      if (*rejection == core::Rejection::Replayed && realtime_) {
        ++late_;  // realtime: a late Bsm, already accounted for as a deadline miss
        last_heard_[bsm.sender] = Clock::now();
      } else {
        rejected_.count(*rejection);
      }
      return;
    }
    if (!pending_[bsm.sender].emplace(bsm.seq, info).second) {
      rejected_.count(core::Rejection::Replayed);  // the first Bsm of a step is the one used
      return;
    }
    last_heard_[bsm.sender] = Clock::now();
    absent_[bsm.sender] = false;  // it was only slow, and it is back on its own
  }
  // Every present sender has its Bsm(k) or is already past step k (then
  // Bsm(k) will never come: it is missing, not late).
  bool complete(std::uint32_t k) const {
    for (std::size_t i = 0; i < pending_.size(); ++i) {
      const auto& by_seq = pending_[i];
      if (!absent_[i] && !by_seq.contains(k) && (by_seq.empty() || by_seq.rbegin()->first <= k)) {
        return false;
      }
    }
    return true;
  }
  // Senders still missing at step k that were not heard from for `silence`
  // since the step began (before it, nobody could send Bsm(k)) are declared
  // absent (their process is gone), as long as somebody is left: a platoon
  // where nobody speaks is a stall, not a run. True if any.
  bool declare_absent(std::uint32_t k, Clock::time_point step_start,
                      std::chrono::milliseconds silence) {
    const auto now = Clock::now();
    bool any = false;
    for (std::size_t i = 0; i < pending_.size(); ++i) {
      if (absent_[i] || pending_[i].contains(k) ||
          now - std::max(last_heard_[i], step_start) <= silence) {
        continue;
      }
      const auto present = std::count(absent_.begin(), absent_.end(), false);
      if (present <= 1) break;
      absent_[i] = true;
      any = true;
      ++absences_;
      spdlog::warn("step {}: vehicle {} absent: no Bsm for {} ms; the run continues without it", k,
                   i, silence.count());
    }
    return any;
  }
  // Stepping starts now: discovery time is not silence.
  void heard_all_now() { std::fill(last_heard_.begin(), last_heard_.end(), Clock::now()); }
  bool every_sender_seen() const {
    return std::none_of(pending_.begin(), pending_.end(), [](const auto& m) { return m.empty(); });
  }
  // The step a restarted emulator starts at: the earliest step an agent waits in.
  std::uint32_t earliest_latest_seq() const {
    std::uint32_t k = UINT32_MAX;
    for (const auto& by_seq : pending_) k = std::min(k, by_seq.rbegin()->first);
    return k;
  }
  void take(std::uint32_t k, std::vector<std::optional<core::BsmInfo>>& out) {
    for (std::size_t i = 0; i < pending_.size(); ++i) {
      auto it = pending_[i].find(k);
      if (it == pending_[i].end()) {
        out[i].reset();
      } else {
        out[i] = it->second;
        pending_[i].erase(it);
      }
    }
  }
  // After step k: a sender that asked to rejoin is present again from k + 1
  // (its RxFrame(k) says so). Returns whether `sender` rejoined now.
  bool rejoin_after(unsigned sender, std::uint32_t k) {
    if (!rejoin_[sender]) return false;
    rejoin_[sender] = false;
    absent_[sender] = false;
    last_heard_[sender] = Clock::now();
    spdlog::info("step {}: vehicle {} rejoins from step {}", k, sender, k + 1);
    return true;
  }
  void log_missing(std::uint32_t k) const {
    for (std::size_t i = 0; i < pending_.size(); ++i) {
      if (!absent_[i] && !pending_[i].contains(k)) spdlog::error("  vehicle {}", i);
    }
  }
  const std::vector<bool>& absent() const { return absent_; }
  std::uint64_t late() const { return late_; }
  std::uint64_t absences() const { return absences_; }
  const core::RejectionCounters& rejected() const { return rejected_; }

 private:
  unsigned n() const { return static_cast<unsigned>(pending_.size()); }
  std::vector<std::map<std::uint32_t, core::BsmInfo>> pending_;
  std::vector<bool> absent_, rejoin_;
  std::vector<Clock::time_point> last_heard_;
  bool realtime_;
  std::uint32_t window_;
  std::uint64_t late_ = 0, absences_ = 0;
  core::RejectionCounters rejected_;
};

// Loss profiles injected at runtime: validated, applied at the next step
// boundary, acknowledged. Each command id is handled once.
class ProfileControl {
 public:
  using CommandReader = wire::Reader<platoon_wire_ProfileCommand>;
  ProfileControl(CommandReader& retained, CommandReader& commands,
                 wire::Writer<platoon_wire_ProfileAck>& acks, const core::Scenario& scenario,
                 core::ChannelWorld& world)
      : retained_(retained), commands_(commands), acks_(acks), scenario_(scenario), world_(world) {}

  void at_step_boundary(std::uint32_t k) {
    // Retained commands (accepted before a restart) first, in their order.
    retained_.take_each([&](const platoon_wire_ProfileCommand& c, const dds_sample_info_t& info) {
      if (c.command_id != nullptr && std::string_view(c.command_id) == wire::kEndOfRetainedCommands)
        retained_from_.insert(info.publication_handle);
      else
        handle(c, k, true);
    });
    commands_.take_each([&](const platoon_wire_ProfileCommand& c) { handle(c, k, false); });
  }
  // Recorders whose whole set of retained commands has been taken.
  std::size_t recorders_restored() const { return retained_from_.size(); }

 private:
  void handle(const platoon_wire_ProfileCommand& command, std::uint32_t k, bool retained) {
    const std::string id = command.command_id != nullptr ? command.command_id : "";
    if (handled_.contains(id)) return;
    core::SwitchResult result;
    result.effective_step = k;
    const core::ProfileTarget target = dds::target_of(command);
    try {
      const std::string bytes(reinterpret_cast<const char*>(command.payload._buffer),
                              command.payload._length);
      const core::ProfileFormat format = command.format == platoon_wire_FORMAT_LOSS_PROFILE
                                             ? core::ProfileFormat::LossProfile
                                             : core::ProfileFormat::Channel;
      const core::ChannelUpdate update =
          core::parse_channel_update(format, bytes, "profile " + id, scenario_);
      result = world_.apply_profile(target, update, k);
    } catch (const core::ConfigError& e) {
      result.reason = e.what();
    }
    handled_.emplace(id, result);
    if (result.accepted) {
      spdlog::info("profile {}{} accepted: {} ({} links) from step {}, profile id {}", id,
                   retained ? " (restored)" : "", core::to_string(target), result.links, k,
                   result.profile_id);
    } else {
      spdlog::warn("profile {} rejected: {}", id, result.reason);
    }
    platoon_wire_ProfileAck ack{};
    ack.command_id = const_cast<char*>(id.c_str());
    ack.accepted = result.accepted;
    ack.effective_step = k;
    ack.profile_id = result.profile_id;
    ack.links = static_cast<uint32_t>(result.links);
    ack.reason = const_cast<char*>(result.reason.c_str());
    ack.command = command;  // shallow: the sample outlives the write
    if (acks_.write(ack) < 0) spdlog::error("profile {}: could not send the ack", id);
  }

  CommandReader& retained_;
  CommandReader& commands_;
  wire::Writer<platoon_wire_ProfileAck>& acks_;
  const core::Scenario& scenario_;
  core::ChannelWorld& world_;
  std::map<std::string, core::SwitchResult> handled_;
  std::set<dds_instance_handle_t> retained_from_;
};

// Realtime: how late each tick was served (the step ends when the wall clock
// passes the tick; a busy host serves it later).
class TickJitter {
 public:
  void note(Clock::duration late) {
    late_ms_.push_back(std::chrono::duration<double, std::milli>(late).count());
  }
  // "p50 0.081 ms p99 0.412 ms max 1.530 ms over 600 ticks"
  std::string report() {
    if (late_ms_.empty()) return "no ticks";
    std::sort(late_ms_.begin(), late_ms_.end());
    const auto at = [&](double q) {
      return late_ms_[static_cast<std::size_t>(q * static_cast<double>(late_ms_.size() - 1))];
    };
    return fmt::format("p50 {:.3f} ms p99 {:.3f} ms max {:.3f} ms over {} ticks", at(0.5), at(0.99),
                       late_ms_.back(), late_ms_.size());
  }

 private:
  std::vector<double> late_ms_;
};

platoon_wire_LinkEventBatch batch_of(std::uint32_t k, const std::vector<core::LinkRow>& rows,
                                     std::vector<platoon_wire_LinkEvent>& storage) {
  storage.clear();
  for (const core::LinkRow& row : rows) storage.push_back(dds::to_wire(row));
  platoon_wire_LinkEventBatch batch{};
  batch.step = k;
  batch.events._buffer = storage.data();
  batch.events._length = static_cast<uint32_t>(storage.size());
  batch.events._maximum = batch.events._length;
  batch.events._release = false;
  return batch;
}

// Congestion control moves a sender's ITT a little every step while the
// density is smoothed; log it whenever it crosses a 10 ms boundary.
void log_itt_changes(const core::ChannelWorld& world, std::uint32_t k, std::vector<long>& logged) {
  for (unsigned i = 0; i < logged.size(); ++i) {
    const long itt = std::lround(world.itt_ms(i));
    if (itt / 10 != logged[i] / 10) {
      spdlog::info("step {}: vehicle {} inter-transmit time {} -> {} ms", k, i, logged[i], itt);
      logged[i] = itt;
    }
  }
}

}  // namespace

EmulatorApp::EmulatorApp(EmulatorConfig config)
    : config_(std::move(config)), scenario_(load_with_overrides(config_)) {}

EmulatorApp::~EmulatorApp() = default;

int EmulatorApp::run() {
  const unsigned n = scenario_.vehicles;
  const std::uint32_t steps = scenario_.steps();
  Dds d(config_, n);

  const auto discovery_deadline = Clock::now() + config_.discovery_timeout;
  BsmCollector collector(n, scenario_.clock);
  auto take_bsms = [&](std::uint32_t k, bool open = false) {
    return d.bsm_reader.take_each(
        [&](const platoon_wire_Bsm& bsm) { collector.add(bsm, k, open); });
  };
  while (!d.discovered(n, config_.expect_recorders) ||
         (config_.resume && (take_bsms(0, true) >= 0) && !collector.every_sender_seen())) {
    if (int sig = dds::stop_signal()) return 128 + sig;
    if (Clock::now() > discovery_deadline) {
      spdlog::error(
          "discovery timed out after {} ms: {} of {} agents' Bsm writers matched; {} of {} "
          "recorders record us",
          config_.discovery_timeout.count(), d.bsm_reader.matched(), n,
          d.recorders.recorders_listing_us(), config_.expect_recorders);
      return 3;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  const std::uint32_t first_step = config_.resume ? collector.earliest_latest_seq() : 0;
  collector.heard_all_now();
  spdlog::info("{}: {} vehicles, steps {}..{}, {} clock, channel {}, seed {}", scenario_.name, n,
               first_step, steps, core::to_string(scenario_.clock),
               core::model_name(scenario_.channel), scenario_.seed);

  core::ChannelWorld world(scenario_);
  ProfileControl control(d.retained_reader, d.command_reader, d.ack_writer, scenario_, world);
  if (config_.resume) {
    // The recorders keep the profile commands accepted before the restart
    // (transient local); the resumed steps must run with them, so take them
    // all -- up to each recorder's end marker -- before the first step.
    while (control.recorders_restored() < config_.expect_recorders) {
      if (int sig = dds::stop_signal()) return 128 + sig;
      if (Clock::now() > discovery_deadline) {
        spdlog::error("resume: {} of {} recorders' retained profiles received",
                      control.recorders_restored(), config_.expect_recorders);
        return 3;
      }
      control.at_step_boundary(first_step);
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  }
  const bool realtime = scenario_.clock == core::Clock::Realtime;
  const auto step_period =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(scenario_.step_s));
  auto start = Clock::now();

  std::vector<std::optional<core::BsmInfo>> bsms(n);
  std::vector<platoon_wire_DeliveredBsm> delivered_storage;
  std::vector<platoon_wire_LinkEvent> event_storage;
  std::uint64_t write_errors = 0;
  TickJitter jitter;
  std::vector<long> logged_itt(n, std::lround(scenario_.step_s * 1e3));

  for (std::uint32_t k = first_step; k < steps; ++k) {
    // A function of `start`: the first step moves it (see below).
    const auto tick = [&] { return start + step_period * (k - first_step + 1); };
    const auto step_start = Clock::now();
    auto last_progress = step_start;
    for (;;) {
      if (take_bsms(k) > 0) last_progress = Clock::now();
      const bool complete = collector.complete(k);
      if (int sig = dds::stop_signal()) return 128 + sig;
      const auto now = Clock::now();
      if (realtime && k == first_step && !complete &&
          now - last_progress < config_.discovery_timeout) {
        // The realtime clock starts with the first step every agent has
        // reported in: right after discovery a large platoon's processes are
        // still busy with each other's endpoints, and a tick missed then
        // would put every agent on its own clock from the start.
        d.waitset.wait(std::chrono::milliseconds(10));
        start = Clock::now() - step_period;
        continue;
      }
      if (realtime) {
        // The wall clock, not the agents, ends a realtime step.
        if (now >= tick()) {
          jitter.note(now - tick());
          break;
        }
        const auto wait = std::min<Clock::duration>(tick() - now, std::chrono::milliseconds(100));
        if (complete) {
          std::this_thread::sleep_for(wait);
        } else {
          d.waitset.wait(wait);
        }
      } else {
        if (complete) break;
        // A HIL user expects the platoon to go on without a dead agent.
        if (collector.declare_absent(k, step_start, config_.absent_timeout)) continue;
        if (now - last_progress > config_.stall_timeout) {
          spdlog::error("step {}: no Bsm for {} ms; missing from vehicles:", k,
                        config_.stall_timeout.count());
          collector.log_missing(k);
          d.status_writer.write(
              make_status(platoon_wire_PHASE_ABORTED, k, world.counters(), collector.rejected()));
          return 3;
        }
        d.waitset.wait(std::chrono::milliseconds(100));
      }
    }
    // Realtime: silence counts across ticks (a step is shorter than it).
    if (realtime) collector.declare_absent(k, Clock::time_point{}, config_.absent_timeout);
    collector.take(k, bsms);
    control.at_step_boundary(k);

    const core::WorldStep out = world.step(k, bsms, collector.absent());
    log_itt_changes(world, k, logged_itt);
    for (unsigned i = 0; i < n; ++i) {
      platoon_wire_RxFrame frame =
          dds::to_wire(i, out.frames[i], scenario_.step_s, delivered_storage);
      frame.own_x_m = out.truth[i].x_m;
      frame.own_v_mps = out.truth[i].v_mps;
      frame.own_a_mps2 = out.truth[i].a_mps2;
      frame.rejoined = collector.rejoin_after(i, k);
      if (d.rx_writers[i].write(frame) < 0) ++write_errors;
    }
    if (d.link_writer.write(batch_of(k, out.events, event_storage)) < 0) ++write_errors;
    if (k % 10 == 9) {
      d.status_writer.write(
          make_status(platoon_wire_PHASE_RUNNING, k, world.counters(), collector.rejected()));
    }
  }

  const core::ChannelCounters& c = world.counters();
  d.status_writer.write(
      make_status(platoon_wire_PHASE_FINISHED, steps - 1, c, collector.rejected()));
  // Make sure agents and recorders have everything before the writers go away.
  for (auto& writer : d.rx_writers) writer.wait_for_acks(DDS_SECS(10));
  d.link_writer.wait_for_acks(DDS_SECS(10));
  d.status_writer.wait_for_acks(DDS_SECS(10));
  d.ack_writer.wait_for_acks(DDS_SECS(2));
  spdlog::info(
      "finished: tx {} delivered {} erased {} unmodeled {} absent {} deadline misses {} late {} "
      "absences {} write errors {}; rejected Bsms: {}",
      c.tx, c.delivered, c.erased, c.unmodeled, c.absent, c.deadline_misses, collector.late(),
      collector.absences(), write_errors, collector.rejected().to_string());
  if (realtime) spdlog::info("tick jitter {}", jitter.report());
  return write_errors == 0 ? 0 : 4;
}

}  // namespace platoon::emulator
