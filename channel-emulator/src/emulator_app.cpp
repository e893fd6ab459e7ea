#include "platoon/emulator/emulator_app.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <condition_variable>
#include <cstring>
#include <mutex>
#include <optional>
#include <thread>
#include <utility>
#include <vector>

#include "platoon/core/channel_world.hpp"
#include "platoon/dds/convert.hpp"
#include "platoon/dds/listener.hpp"
#include "platoon/dds/recorder_matches.hpp"
#include "platoon/dds/wire.hpp"
#include "platoon/emulator/bsm_collector.hpp"
#include "platoon/emulator/profile_control.hpp"
#include "platoon/emulator/tick_jitter.hpp"
#include "platoon/process/exit_code.hpp"
#include "platoon/process/scheduling.hpp"
#include "platoon/process/stop_signal.hpp"

namespace platoon::emulator {

namespace wire = platoon::dds;
namespace topics = platoon::dds::topics;
using process::exit_code;
using process::ExitCode;
using Clock = std::chrono::steady_clock;

namespace {

// The DDS endpoints of the emulator (the profile commands are ProfileControl's).
struct Endpoints {
  // One RxFrame writer per receiver of `receivers` (all of them unsharded).
  // The waitset wakes the realtime clock's opening steps; in lockstep the
  // Bsm listener does (Session::listen_for_bsms), so a Bsm signals no waitset.
  Endpoints(const EmulatorOptions& options, const std::string& xml, core::ReceiverRange receivers,
            bool realtime)
      : participant(options.dds.domain_id, xml),
        bsm_reader(participant),
        link_writer(participant),
        status_writer(participant),
        recorders(participant),
        waitset(participant) {
    rx_writers.reserve(receivers.end - receivers.begin);
    for (unsigned i = receivers.begin; i < receivers.end; ++i)
      rx_writers.emplace_back(participant, i);
    if (realtime) waitset.attach(bsm_reader);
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
  wire::TopicReader<topics::Bsm> bsm_reader;
  wire::TopicWriter<topics::LinkEvents> link_writer;
  wire::TopicWriter<topics::RunStatus> status_writer;
  wire::RecorderListing recorders;
  std::vector<wire::TopicWriter<topics::RxFrame>> rx_writers;  // from receivers.begin on
  wire::WaitSet waitset;
};

platoon_wire_RunStatus make_status(platoon_wire_RunPhase phase, std::uint32_t step,
                                   std::uint32_t first_step, const core::ChannelCounters& c,
                                   const core::RejectionCounters& rejected, Shard shard) {
  return platoon_wire_RunStatus{phase,
                                step,
                                c.tx,
                                c.delivered,
                                c.erased,
                                c.unmodeled,
                                c.deadline_misses,
                                c.absent,
                                c.absent_steps,
                                dds::to_wire(rejected),
                                first_step,
                                static_cast<std::uint16_t>(shard.index),
                                static_cast<std::uint16_t>(shard.count)};
}

// What the emulator had from each agent at the step (see idl SenderStatus).
void sender_statuses(const std::vector<std::optional<core::BsmInfo>>& bsms,
                     const std::vector<bool>& absent, std::vector<platoon_wire_SenderStatus>& out) {
  out.resize(bsms.size());
  for (std::size_t i = 0; i < bsms.size(); ++i) {
    out[i] = absent[i] ? platoon_wire_SENDER_ABSENT
             : bsms[i] ? platoon_wire_SENDER_HEARD
                       : platoon_wire_SENDER_MISSED;
  }
}

platoon_wire_LinkEventBatch batch_of(std::uint32_t k, const std::vector<core::LinkRow>& rows,
                                     std::vector<platoon_wire_LinkEvent>& events,
                                     std::vector<platoon_wire_SenderStatus>& senders, Shard shard) {
  events.clear();
  for (const core::LinkRow& row : rows) events.push_back(dds::to_wire(row));
  platoon_wire_LinkEventBatch batch{};
  batch.step = k;
  batch.events._buffer = events.data();
  batch.events._length = batch.events._maximum = static_cast<uint32_t>(events.size());
  batch.events._release = false;
  batch.senders._buffer = senders.data();
  batch.senders._length = batch.senders._maximum = static_cast<uint32_t>(senders.size());
  batch.senders._release = false;
  batch.shard = static_cast<std::uint16_t>(shard.index);
  batch.shards = static_cast<std::uint16_t>(shard.count);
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

// One run of the emulator: the endpoints, the world and what it counts. Each
// method is one step of run().
class EmulatorApp::Session {
 public:
  Session(const EmulatorOptions& options, const core::Scenario& scenario, const std::string& xml)
      : options_(options),
        scenario_(scenario),
        n_(scenario.vehicles),
        steps_(scenario.steps()),
        realtime_(scenario.clock == core::Clock::Realtime),
        period_(std::chrono::duration_cast<Clock::duration>(
            std::chrono::duration<double>(scenario.step_s))),
        shard_(shard_of(options, scenario.vehicles)),
        receivers_(core::shard_receivers(scenario.vehicles, shard_.index, shard_.count)),
        d_(options, xml, receivers_, realtime_),
        collector_(scenario.vehicles, scenario.clock, Clock::now(), options.discovery_timeout),
        world_(scenario, receivers_),
        control_(d_.participant, scenario, world_),
        discovery_deadline_(Clock::now() + options.discovery_timeout),
        bsms_(scenario.vehicles),
        logged_itt_(scenario.vehicles, std::lround(scenario.step_s * 1e3)),
        rejoined_(scenario.vehicles, false) {}
  ~Session() { (void)dds_set_listener(d_.bsm_reader.get(), nullptr); }
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  int run() {
    if (auto rc = wait_for_peers()) return *rc;
    first_step_ = options_.resume ? collector_.earliest_latest_seq() : 0;
    collector_.heard_all(Clock::now());
    spdlog::info("{}: {} vehicles, steps {}..{}, {} clock, channel {}, seed {}", scenario_.name, n_,
                 first_step_, steps_, core::to_string(scenario_.clock),
                 core::model_name(scenario_.channel), scenario_.seed);
    if (shard_.count > 1)
      spdlog::info("shard {}/{}: receivers {}..{}", shard_.index, shard_.count, receivers_.begin,
                   receivers_.end - 1);
    if (options_.resume) {
      if (auto rc = restore_retained_profiles()) return *rc;
    }
    if (realtime_ && options_.clock_priority > 0) serve_the_clock_first();
    start_ = Clock::now();
    if (!realtime_) listen_for_bsms();
    for (std::uint32_t k = first_step_; k < steps_; ++k) {
      std::unique_lock lock(mutex_);
      if (auto rc = collect_bsms(k, lock)) return *rc;
      decide_step(k);
      lock.unlock();
      publish_step(k);
    }
    stop_listening();
    return finish();
  }

 private:
  dds_return_t take_bsms(std::uint32_t k, bool open = false) {
    const dds_return_t taken = d_.bsm_reader.take_each(
        [&](const platoon_wire_Bsm& bsm) { collector_.add(bsm, k, Clock::now(), open); });
    if (taken > 0) last_progress_ = Clock::now();
    return taken;
  }

  // Lockstep: Cyclone's receive thread takes each Bsm where it arrives, in
  // the reader's listener, and wakes this thread once the step is complete.
  // Woken by the waitset for every Bsm instead, this thread ran four to five
  // times a step at N = 20 (perf sched_switch). The steps' writes stay on
  // this thread: a keep-all writer whose readers lag blocks in dds_write
  // until they acknowledge, and the acknowledgements come in on the receive
  // thread. `mutex_` keeps the collector between the two.
  void listen_for_bsms() {
    {
      const std::lock_guard lock(mutex_);
      listening_ = true;
    }
    wire::Listener listener(this);
    listener.on_data_available(&Session::on_bsms);
    d_.bsm_reader.set_listener(&listener);
  }
  void stop_listening() {
    {
      const std::lock_guard lock(mutex_);
      listening_ = false;
    }
    d_.bsm_reader.set_listener(nullptr);  // waits for a callback still running
  }
  static void on_bsms(dds_entity_t /*reader*/, void* arg) {
    Session& session = *static_cast<Session*>(arg);
    const std::lock_guard lock(session.mutex_);
    if (!session.listening_) return;
    const std::uint32_t k = session.collecting_;
    if (session.take_bsms(k) > 0 && session.collector_.complete(k)) session.bsms_in_.notify_one();
  }

  // Everybody matched; a resumed emulator also waits for every agent's Bsm,
  // which tells the step they are at.
  std::optional<int> wait_for_peers() {
    const unsigned recorders = options_.expect_recorders;
    while (!d_.discovered(n_, recorders) ||
           (options_.resume && take_bsms(0, true) >= 0 && !collector_.every_sender_seen())) {
      if (int sig = process::stop_signal()) return process::exit_code_for_signal(sig);
      if (Clock::now() > discovery_deadline_) {
        spdlog::error(
            "discovery timed out after {} ms: {} of {} agents' Bsm writers matched; {} of {} "
            "recorders record us",
            options_.discovery_timeout.count(), d_.bsm_reader.matched(), n_,
            d_.recorders.recorders_listing_us(), recorders);
        return exit_code(ExitCode::Timeout);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return std::nullopt;
  }

  // The recorders keep the profile commands accepted before the restart
  // (transient local); the resumed steps must run with them, so take them
  // all -- up to each recorder's end marker -- before the first step.
  std::optional<int> restore_retained_profiles() {
    while (control_.recorders_restored() < options_.expect_recorders) {
      if (int sig = process::stop_signal()) return process::exit_code_for_signal(sig);
      if (Clock::now() > discovery_deadline_) {
        spdlog::error("resume: {} of {} recorders' retained profiles received",
                      control_.recorders_restored(), options_.expect_recorders);
        return exit_code(ExitCode::Timeout);
      }
      control_.at_step_boundary(first_step_);
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    return std::nullopt;
  }

  // The realtime ticks are this thread's: under the normal scheduler a tick
  // that falls while both cores run agents waits for a scheduler decision
  // (p99 1.4-2.5 ms late at N = 100 on two cores, nice -15 or not).
  void serve_the_clock_first() {
    const int priority = static_cast<int>(options_.clock_priority);
    if (const int error = process::use_fifo_scheduling_for_this_thread(priority); error != 0)
      spdlog::warn(
          "--clock-priority {}: cannot use SCHED_FIFO ({}); the clock thread stays "
          "on the normal scheduler and its ticks may be late under load",
          priority, std::strerror(error));
    else
      spdlog::info("clock thread: SCHED_FIFO priority {}", priority);
  }

  // Waits until step k may run: lockstep when every present agent's Bsm(k)
  // is in, realtime when the wall clock passes the tick.
  // `lock` holds `mutex_`; lockstep waits release it for the listener.
  std::optional<int> collect_bsms(std::uint32_t k, std::unique_lock<std::mutex>& lock) {
    const auto step_start = Clock::now();
    collecting_ = k;
    last_progress_ = step_start;
    for (;;) {
      (void)take_bsms(k);  // lockstep: what came before the listener or while k was not yet current
      const bool complete = collector_.complete(k);
      if (int sig = process::stop_signal()) return process::exit_code_for_signal(sig);
      if (realtime_) {
        if (realtime_tick_passed(k, complete, last_progress_)) break;
        continue;
      }
      if (complete) break;
      // A HIL user expects the platoon to go on without a dead agent.
      if (collector_.declare_absent(k, step_start, options_.absent_timeout, Clock::now())) continue;
      if (Clock::now() - last_progress_ > options_.stall_timeout) return stall(k);
      bsms_in_.wait_for(lock, std::chrono::milliseconds(100));
    }
    // Realtime: silence counts across ticks (a step is shorter than it).
    if (realtime_)
      collector_.declare_absent(k, Clock::time_point{}, options_.absent_timeout, Clock::now());
    return std::nullopt;
  }

  // Realtime: the wall clock, not the agents, ends a step. It starts once
  // every agent has answered its first frame, i.e. with the second step
  // every agent has reported in: right after discovery a large platoon's
  // processes are still busy with each other's endpoints, and Cyclone holds
  // the first sample on a newly matched reliable path until the writer's
  // next heartbeat says where its sequence starts (up to one heartbeat
  // interval, 100 ms at N = 100). A tick missed then would count the first
  // frames' wait as deadline misses or put agents on their own clock.
  bool realtime_tick_passed(std::uint32_t k, bool complete, Clock::time_point last_progress) {
    const auto now = Clock::now();
    const std::uint32_t opening = k - first_step_;  // 0: Bsms sent, 1: frames answered
    if (opening <= 1 && !complete && now - last_progress < options_.discovery_timeout) {
      (void)d_.waitset.wait(std::chrono::milliseconds(10));
      start_ = Clock::now() - period_ * (opening + 1);  // this step's tick is now
      return false;
    }
    const auto tick = start_ + period_ * (k - first_step_ + 1);
    if (now >= tick) {
      jitter_.note(k, now - tick);
      return true;
    }
    // The Bsms wait in the reader until the tick: waking for each of them
    // (a hundred per step) would only take them earlier. Most are taken a
    // little before the tick, so that at the tick only the last few are.
    constexpr auto kTakeAhead = std::chrono::milliseconds(2);
    const auto until = tick - now > 2 * kTakeAhead ? tick - kTakeAhead : tick;
    std::this_thread::sleep_for(
        std::min<Clock::duration>(until - now, std::chrono::milliseconds(100)));
    return false;
  }

  int stall(std::uint32_t k) {
    spdlog::error("step {}: no Bsm for {} ms; missing from vehicles:", k,
                  options_.stall_timeout.count());
    for (const unsigned i : collector_.missing(k)) spdlog::error("  vehicle {}", i);
    write_status(platoon_wire_PHASE_ABORTED, k, collector_.rejected());
    return exit_code(ExitCode::Timeout);
  }

  // The channel decides step k (under `mutex_`: it takes from the collector).
  void decide_step(std::uint32_t k) {
    collector_.take(k, bsms_);
    control_.at_step_boundary(k);
    sender_statuses(bsms_, collector_.absent(), senders_);
    decided_ = world_.step(k, bsms_, collector_.absent());
    log_itt_changes(world_, k, logged_itt_);
    // Every shard takes its rejoiners back at once: the world stays one.
    for (unsigned i = 0; i < n_; ++i) rejoined_[i] = collector_.rejoin_after(i, k, Clock::now());
    rejected_ = collector_.rejected();
  }

  // What the channel decided at step k: one RxFrame per receiver, one batch
  // of link events for the recorders.
  void publish_step(std::uint32_t k) {
    for (unsigned i = receivers_.begin; i < receivers_.end; ++i) {
      platoon_wire_RxFrame frame =
          dds::to_wire(i, decided_.frames[i], scenario_.step_s, delivered_storage_);
      frame.own_x_m = decided_.truth[i].x_m;
      frame.own_v_mps = decided_.truth[i].v_mps;
      frame.own_a_mps2 = decided_.truth[i].a_mps2;
      frame.rejoined = rejoined_[i];
      count_write(d_.rx_writers[i - receivers_.begin].write(frame));
    }
    count_write(
        d_.link_writer.write(batch_of(k, decided_.events, event_storage_, senders_, shard_)));
    if (k % 10 == 9) write_status(platoon_wire_PHASE_RUNNING, k, rejected_);
  }

  // `rejected`: the collector's counters, or (outside `mutex_`) their copy
  // as of the step just decided.
  void write_status(platoon_wire_RunPhase phase, std::uint32_t k,
                    const core::RejectionCounters& rejected) {
    count_write(d_.status_writer.write(
        make_status(phase, k, first_step_, world_.counters(), rejected, shard_)));
  }
  void count_write(dds_return_t rc) {
    if (rc < 0) ++write_errors_;
  }

  // Agents and recorders must have everything before the writers go away. A
  // recorder that did not acknowledge every link batch and the final status
  // lost them: that fails the run. The frames to the agents may still count
  // a dead agent as matched until its lease expires: a warning.
  int finish() {
    write_status(platoon_wire_PHASE_FINISHED, steps_ - 1, collector_.rejected());
    bool unacknowledged = false;
    for (const auto& [topic, rc] :
         {std::pair{"LinkEvents", d_.link_writer.wait_for_acks(DDS_SECS(10))},
          std::pair{"RunStatus", d_.status_writer.wait_for_acks(DDS_SECS(10))}}) {
      if (rc == DDS_RETCODE_OK) continue;
      spdlog::error("the recorders did not acknowledge every {} sample: {}", topic,
                    dds_strretcode(rc));
      unacknowledged = true;
    }
    for (auto& writer : d_.rx_writers) {
      if (const dds_return_t rc = writer.wait_for_acks(DDS_SECS(10)); rc != DDS_RETCODE_OK)
        spdlog::warn("not every frame on {} acknowledged at exit: {}", writer.topic_name(),
                     dds_strretcode(rc));
    }
    if (const dds_return_t rc = control_.wait_for_acks(DDS_SECS(2)); rc != DDS_RETCODE_OK)
      spdlog::warn("not every profile ack acknowledged at exit: {}", dds_strretcode(rc));
    const core::ChannelCounters& c = world_.counters();
    spdlog::info(
        "finished: tx {} delivered {} erased {} unmodeled {} absent {} deadline misses {} late {} "
        "absences {} write errors {}; rejected Bsms: {}",
        c.tx, c.delivered, c.erased, c.unmodeled, c.absent, c.deadline_misses, collector_.late(),
        collector_.absences(), write_errors_, collector_.rejected().to_string());
    if (realtime_) spdlog::info("tick jitter {}", jitter_.report());
    return write_errors_ == 0 && !unacknowledged ? exit_code(ExitCode::Ok)
                                                 : exit_code(ExitCode::WriteFailed);
  }

  const EmulatorOptions& options_;
  const core::Scenario& scenario_;
  const unsigned n_;
  const std::uint32_t steps_;
  const bool realtime_;
  const Clock::duration period_;
  const Shard shard_;
  const core::ReceiverRange receivers_;
  Endpoints d_;
  BsmCollector collector_;
  core::ChannelWorld world_;
  ProfileControl control_;
  const Clock::time_point discovery_deadline_;
  std::uint32_t first_step_ = 0;
  Clock::time_point start_;  // the realtime clock's origin; the first step moves it
  TickJitter jitter_;
  std::vector<std::optional<core::BsmInfo>> bsms_;
  std::vector<platoon_wire_DeliveredBsm> delivered_storage_;
  std::vector<platoon_wire_LinkEvent> event_storage_;
  std::vector<platoon_wire_SenderStatus> senders_;
  std::vector<long> logged_itt_;
  std::uint64_t write_errors_ = 0;
  // Between the Bsm listener (lockstep) and this thread: the collector and
  // what it reads.
  std::mutex mutex_;
  std::condition_variable bsms_in_;  // the step being collected is complete
  bool listening_ = false;
  std::uint32_t collecting_ = 0;
  Clock::time_point last_progress_;  // the last Bsm taken
  // Step k as decided (decide_step), for publish_step.
  core::WorldStep decided_;
  std::vector<bool> rejoined_;
  core::RejectionCounters rejected_;
};

EmulatorApp::EmulatorApp(EmulatorOptions options)
    : options_(std::move(options)),
      scenario_(load_emulator_scenario(options_)),
      dds_config_xml_(dds::dds_config(options_.dds, "emulator")) {
  (void)shard_of(options_, scenario_.vehicles);  // bad --shard is bad input, found here
}

EmulatorApp::~EmulatorApp() = default;

int EmulatorApp::run() {
  Session session(options_, scenario_, dds_config_xml_);
  return session.run();
}

}  // namespace platoon::emulator
