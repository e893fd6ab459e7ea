#include "platoon/agent/agent_app.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cmath>
#include <condition_variable>
#include <cstring>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <utility>

#include "platoon/agent/frame_gate.hpp"
#include "platoon/agent/own_clock.hpp"
#include "platoon/core/sample_checks.hpp"
#include "platoon/core/vehicle_logic.hpp"
#include "platoon/dds/convert.hpp"
#include "platoon/dds/listener.hpp"
#include "platoon/dds/recorder_matches.hpp"
#include "platoon/dds/wire.hpp"
#include "platoon/process/exit_code.hpp"
#include "platoon/process/scheduling.hpp"
#include "platoon/process/stop_signal.hpp"

namespace platoon::agent {

namespace wire = platoon::dds;
namespace topics = platoon::dds::topics;
using process::exit_code;
using process::ExitCode;
using Clock = std::chrono::steady_clock;

namespace {

// How long a finished realtime agent waits for the emulator to leave
// (Session::may_finish). The emulator leaves 0.03-0.35 s after the last tick
// at N = 100.
constexpr auto kEmulatorLeaveWait = std::chrono::seconds(1);

// The DDS endpoints of one agent.
struct Endpoints {
  Endpoints(const AgentOptions& options, const std::string& xml)
      : participant(options.dds.domain_id, xml),
        bsm_writer(participant),
        state_writer(participant),
        command_writer(participant),
        rx_reader(participant, options.vehicle_id),
        recorders(participant),
        waitset(participant) {
    waitset.attach(rx_reader);
    if (options.plant == Plant::Can) feedback_reader.emplace(participant);
  }

  wire::Participant participant;
  wire::TopicWriter<topics::Bsm> bsm_writer;
  wire::TopicWriter<topics::VehicleState> state_writer;
  wire::TopicWriter<topics::AccelCommand> command_writer;
  wire::TopicReader<topics::RxFrame> rx_reader;
  wire::RecorderListing recorders;
  wire::WaitSet waitset;
  std::optional<wire::TopicReader<topics::VehicleFeedback>> feedback_reader;  // Plant::Can
};

// HIL: the newest VehicleFeedback of this vehicle replaces the model's speed
// and acceleration before each step. The stream is watched all the time (the
// ECU must stay alive while the platoon is still discovering); a step without
// a new sample since the step before is counted.
class HilFeedback {
 public:
  explicit HilFeedback(unsigned vehicle) : vehicle_(vehicle) {}

  void take(wire::TopicReader<topics::VehicleFeedback>& reader) {
    const std::uint32_t before = latest_ ? latest_->seq : 0;
    const bool had = latest_.has_value();
    (void)reader.take_each([&](const platoon_wire_VehicleFeedback& fb) {
      if (fb.vehicle == vehicle_) latest_ = fb;
    });
    if (latest_ && (!had || latest_->seq != before)) last_new_ = Clock::now();
  }
  bool any() const { return latest_.has_value(); }
  // Before a step: the measured speed and acceleration to use.
  const platoon_wire_VehicleFeedback& for_step() {
    if (step_seq_ && latest_->seq == *step_seq_) ++stale_steps_;
    step_seq_ = latest_->seq;
    return *latest_;
  }
  bool silent_for(std::chrono::milliseconds timeout) const {
    return Clock::now() - last_new_ > timeout;
  }
  std::uint32_t last_seq() const { return latest_ ? latest_->seq : 0; }
  std::uint32_t stale_steps() const { return stale_steps_; }

 private:
  unsigned vehicle_;
  std::optional<platoon_wire_VehicleFeedback> latest_;
  std::optional<std::uint32_t> step_seq_;
  Clock::time_point last_new_ = Clock::now();
  std::uint32_t stale_steps_ = 0;
};

}  // namespace

// One run of the agent: the endpoints, the vehicle and what it counts. Each
// method is one step of run().
class AgentApp::Session {
 public:
  Session(const AgentOptions& options, const core::Scenario& scenario, const std::string& xml)
      : options_(options),
        scenario_(scenario),
        id_(options.vehicle_id),
        steps_(scenario.steps()),
        realtime_(scenario.clock == core::Clock::Realtime),
        step_period_(std::chrono::duration_cast<Clock::duration>(
            std::chrono::duration<double>(scenario.step_s))),
        d_(options, xml),
        vehicle_(scenario, options.vehicle_id),
        feedback_(options.vehicle_id),
        clock_(step_period_, options.rejoin, Clock::now()),
        discovery_deadline_(Clock::now() + options.discovery_timeout) {}

  int run() {
    if (auto rc = wait_for_peers()) return *rc;
    if (options_.plant == Plant::Can) {
      if (auto rc = wait_for_first_feedback()) return *rc;
    }
    if (options_.rejoin) {
      if (auto rc = rejoin()) return *rc;
    } else {
      send_bsm();
    }
    bsm_readers_seen_ = d_.bsm_writer.total_matched();
    clock_.heard(Clock::now());
    const std::optional<int> rc = step_on_frames();
    return rc ? *rc : finish();
  }

  // Nothing of the session runs on Cyclone's thread any more once it is gone.
  ~Session() { (void)dds_set_listener(d_.rx_reader.get(), nullptr); }
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

 private:
  bool done() const { return vehicle_.step() >= steps_; }

  // Our Bsm must reach the emulator, its frames must reach us and our states
  // the recorders before the first step, or step 0 could be lost to
  // discovery. The recorders say so themselves: our writer matching theirs is
  // no proof that their readers have matched ours.
  std::optional<int> wait_for_peers() {
    const unsigned recorders = options_.expect_recorders;
    const unsigned emulators = options_.expect_emulators;
    while (d_.bsm_writer.matched() < emulators || d_.rx_reader.matched() < 1 ||
           d_.state_writer.matched() < recorders ||
           d_.recorders.recorders_listing_us() < recorders) {
      if (int sig = process::stop_signal()) return process::exit_code_for_signal(sig);
      if (Clock::now() > discovery_deadline_) {
        if (d_.bsm_writer.matched() < emulators || d_.rx_reader.matched() < 1) {
          spdlog::error("vehicle {}: {} of the {} channel emulators found within {} ms", id_,
                        d_.bsm_writer.matched(), emulators, options_.discovery_timeout.count());
        } else {
          spdlog::error("vehicle {}: {} of the {} recorders record us after {} ms", id_,
                        d_.recorders.recorders_listing_us(), recorders,
                        options_.discovery_timeout.count());
        }
        return exit_code(ExitCode::Timeout);
      }
      // Every agent polls while a platoon discovers itself on two cores: at
      // 5 ms the 50 agents of a 50-vehicle run spent 0.5 s of CPU on it.
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return std::nullopt;
  }

  std::optional<int> wait_for_first_feedback() {
    while (!feedback_.any()) {
      if (int sig = process::stop_signal()) return process::exit_code_for_signal(sig);
      if (Clock::now() > discovery_deadline_) {
        spdlog::error("vehicle {}: --plant can but no VehicleFeedback within {} ms", id_,
                      options_.discovery_timeout.count());
        return exit_code(ExitCode::Timeout);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
      feedback_.take(*d_.feedback_reader);
    }
    const platoon_wire_VehicleFeedback& first = feedback_.for_step();
    vehicle_.set_measured(first.v_mps, first.a_mps2);
    spdlog::info("vehicle {}: HIL plant, first feedback v={} m/s", id_, first.v_mps);
    return std::nullopt;
  }

  // A restarted agent: ask the emulator to take us back (repeated: it ignores
  // the request until it has declared us absent), then continue from the
  // world's state of this vehicle at the step its first frame names.
  std::optional<int> rejoin() {
    platoon_wire_Bsm hello = dds::to_wire(vehicle_.current_bsm(), scenario_.step_s);
    hello.seq = platoon_wire_BSM_SEQ_REJOIN;
    std::optional<core::RxContent> first;
    auto last_hello = Clock::time_point{};
    const auto deadline = Clock::now() + options_.frame_timeout;
    while (!first) {
      if (int sig = process::stop_signal()) return process::exit_code_for_signal(sig);
      if (Clock::now() > deadline) {
        spdlog::error("vehicle {}: --rejoin: the emulator did not take us back within {} ms", id_,
                      options_.frame_timeout.count());
        return exit_code(ExitCode::Timeout);
      }
      if (Clock::now() - last_hello > std::chrono::milliseconds(200)) {
        count_write(d_.bsm_writer.write(hello));
        last_hello = Clock::now();
      }
      (void)d_.rx_reader.take_each([&](const platoon_wire_RxFrame& frame) {
        if (!first) first = take_rejoin_frame(frame);
      });
      (void)d_.waitset.wait(std::chrono::milliseconds(20));
    }
    spdlog::info("vehicle {}: rejoined at step {} (x {:.3f} m, v {:.3f} m/s)", id_, first->step,
                 vehicle_.state().x_m, vehicle_.state().v_mps);
    run_step(&*first);
    return std::nullopt;
  }

  // The frame that takes us back: it carries the world's state of our car.
  std::optional<core::RxContent> take_rejoin_frame(const platoon_wire_RxFrame& frame) {
    if (!frame.rejoined || frame.receiver != id_) return std::nullopt;
    const core::PlantState own{frame.own_x_m, frame.own_v_mps, frame.own_a_mps2};
    if (!std::isfinite(own.x_m) || !std::isfinite(own.v_mps) || !std::isfinite(own.a_mps2)) {
      rejected_.count(core::Rejection::NonFinite);
      return std::nullopt;
    }
    core::RxContent content = dds::from_wire(frame);
    if (const auto rejection = core::check_frame(content, id_, scenario_.vehicles, frame.step)) {
      rejected_.count(*rejection);
      return std::nullopt;
    }
    vehicle_.resume_at(frame.step, own);
    return content;
  }

  // A restarted emulator has not seen our last two Bsms (volatile QoS): send
  // them again when a new Bsm reader appears. The dead emulator may still
  // count as matched until its lease expires, so watch the total count.
  void resend_to_a_new_emulator() {
    const std::uint32_t seen = d_.bsm_writer.total_matched();
    if (seen <= bsm_readers_seen_) return;
    bsm_readers_seen_ = seen;
    spdlog::info("vehicle {}: a new Bsm reader appeared; resending the Bsms up to step {}", id_,
                 vehicle_.step());
    if (previous_bsm_) write_bsm(*previous_bsm_);
    if (last_bsm_) write_bsm(*last_bsm_);
    clock_.heard(Clock::now());
  }

  void take_frames() {
    (void)d_.rx_reader.take_each([&](const platoon_wire_RxFrame& frame) {
      if (done()) return;
      const core::RxContent content = dds::from_wire(frame);
      const FrameVerdict verdict =
          judge_frame(content, frame.receiver, id_, scenario_.vehicles, vehicle_.step(), realtime_);
      switch (verdict.kind) {
        case FrameVerdict::Kind::Reject:
          rejected_.count(verdict.rejection);
          return;
        case FrameVerdict::Kind::Late:
          ++late_frames_;
          clock_.heard(Clock::now());
          return;
        case FrameVerdict::Kind::Accept:
          break;
      }
      for (std::uint32_t i = 0; i < verdict.catch_up; ++i) run_step(nullptr);
      if (clock_.on_frame(Clock::now()))
        spdlog::info("vehicle {}: RxFrames again from step {}", id_, content.step);
      run_step(&content);
    });
  }

  // The HIL loop and the stop signal, between steps.
  std::optional<int> check_alive() {
    if (options_.plant == Plant::Can) {
      feedback_.take(*d_.feedback_reader);
      if (feedback_.silent_for(options_.feedback_timeout)) {
        spdlog::error("vehicle {}: no VehicleFeedback for {} ms at step {}; HIL loop broken", id_,
                      options_.feedback_timeout.count(), vehicle_.step());
        return exit_code(ExitCode::HilFeedbackLost);
      }
    }
    if (int sig = process::stop_signal()) return process::exit_code_for_signal(sig);
    return std::nullopt;
  }

  // Realtime: no frame for 1.5 steps after the emulator has stepped means it
  // is gone; a HIL vehicle keeps driving on its own clock.
  bool step_on_own_clock_if_due() {
    if (!realtime_ || !clock_.due(Clock::now())) return false;
    // A frame already in the reader, its listener call waiting for
    // `mutex_`, which this thread holds, is not late.
    const std::uint32_t k = vehicle_.step();
    take_frames();
    if (vehicle_.step() != k) return true;
    // How long since the frame before says whether this thread woke late
    // (much more than 1.5 steps) or the frame is late (1.5 steps).
    const double silence_ms =
        std::chrono::duration<double, std::milli>(clock_.silence(Clock::now())).count();
    if (clock_.stepped()) {
      spdlog::warn(
          "vehicle {}: no RxFrame for step {} {:.1f} ms after the one before: on the own "
          "clock, radar dead-reckoned",
          id_, vehicle_.step(), silence_ms);
    }
    run_step(nullptr);
    return true;
  }

  // The steps run where the frames arrive: on Cyclone's receive thread, in
  // the reader's listener, which takes the frame, steps and writes. Handing
  // each frame to this thread through the waitset cost two context switches
  // and about four futex calls a step, a third to a half of an agent's CPU
  // in lockstep (bench-platoon, README "Performance"). This thread keeps
  // the rest: the own clock, a new emulator, the HIL feedback, the stop
  // signal and the frame timeout, waking when the next own-clock step falls
  // due or every 100 ms. `mutex_` keeps the two apart; neither holds it
  // while waiting on the other.
  std::optional<int> step_on_frames() {
    std::unique_lock lock(mutex_);
    listening_ = true;
    lock.unlock();
    wire::Listener listener(this);
    listener.on_data_available(&Session::on_frames);
    listener.on_subscription_matched(&Session::on_emulator_matched);
    d_.rx_reader.set_listener(&listener);
    lock.lock();
    take_frames();  // what came before the listener, which is called for new data only
    std::optional<int> rc;
    while (!rc && !(done() && may_finish())) {
      if (done()) {
        if (int sig = process::stop_signal()) rc = process::exit_code_for_signal(sig);
      } else {
        resend_to_a_new_emulator();
        if ((rc = check_alive())) break;
        if (step_on_own_clock_if_due()) continue;
        rc = check_frame_timeout();
      }
      if (!rc) wake_.wait_until(lock, next_watch());
    }
    listening_ = false;
    lock.unlock();
    d_.rx_reader.set_listener(nullptr);  // waits for a callback still running
    return rc;
  }

  static void on_frames(dds_entity_t /*reader*/, void* arg) {
    Session& session = *static_cast<Session*>(arg);
    const std::lock_guard lock(session.mutex_);
    if (!session.listening_) return;
    session.take_frames();
    if (!session.done()) return;
    if (!session.finished_at_) session.finished_at_ = Clock::now();
    if (!session.realtime_) session.wake_.notify_one();  // realtime: may_finish()
  }

  // The emulator leaving ends a realtime run's wait (may_finish).
  static void on_emulator_matched(dds_entity_t /*reader*/,
                                  const dds_subscription_matched_status_t status, void* arg) {
    Session& session = *static_cast<Session*>(arg);
    if (status.current_count > 0) return;
    const std::lock_guard lock(session.mutex_);
    if (session.listening_ && session.done()) session.wake_.notify_one();
  }

  // Realtime: the last step done, this thread waits until the emulator has
  // left before it does anything else. What an agent does once it has
  // finished -- this thread's wake-up, the final acknowledgements, the
  // teardown with its disposes to every peer (each peer's work on them and
  // the kernel's loopback delivery of them, which no nice value slows) -- is
  // work on the cores where the last frames of the agents still running are
  // on their way. At N = 100 on two cores the last frame reached the agents
  // 9-10 ms after the tick in the median and up to 27-30 ms, against 4 ms
  // and 12-14 ms for the frame before (perf sched of load.sh), and in 1 try
  // of 10 more than half a step later: those agents stepped on their own
  // clock. The emulator leaves once every agent has acknowledged its last
  // frame, so then nobody waits for the cores any more. Not when the run
  // ended on the own clock (the emulator is gone or hung), nor in lockstep
  // (no clock to miss); at most kEmulatorLeaveWait (an emulator that waits
  // for a dead peer's acknowledgements). `end_wait_` says what it was.
  bool may_finish() {
    if (!realtime_ || clock_.on_own_clock()) return true;
    if (!finished_at_) finished_at_ = Clock::now();  // the last step ran on this thread
    const auto waited = Clock::now() - *finished_at_;
    const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(waited).count();
    if (d_.rx_reader.matched() == 0) {
      end_wait_ = fmt::format(", after the emulator left ({} ms)", ms);
      return true;
    }
    if (waited < kEmulatorLeaveWait) return false;
    end_wait_ = fmt::format(", the emulator still there after {} ms", ms);
    return true;
  }

  // When the watch looks again: the next own-clock step (realtime, until the
  // last step), or in 100 ms (the stop signal, the HIL feedback, a new
  // emulator, the emulator's leaving if its callback was missed).
  Clock::time_point next_watch() const {
    auto until = Clock::now() + std::chrono::milliseconds(100);
    if (const auto due = clock_.next_due(); realtime_ && !done() && due)
      until = std::min(until, *due);
    return until;
  }

  std::optional<int> check_frame_timeout() {
    if (realtime_ && clock_.started()) return std::nullopt;  // the own clock drives
    if (!clock_.silent_for(Clock::now(), options_.frame_timeout)) return std::nullopt;
    spdlog::error("vehicle {}: no RxFrame for step {} within {} ms; emulator gone?", id_,
                  vehicle_.step(), options_.frame_timeout.count());
    return exit_code(ExitCode::Timeout);
  }

  // One step of the vehicle: with the channel's frame, or (own clock) without.
  void run_step(const core::RxContent* content) {
    if (options_.plant == Plant::Can) {
      feedback_.take(*d_.feedback_reader);
      const platoon_wire_VehicleFeedback& fb = feedback_.for_step();
      vehicle_.set_measured(fb.v_mps, fb.a_mps2);
    }
    const std::uint32_t k = vehicle_.step();
    const core::PlantState before = vehicle_.state();
    double u = 0.0;
    if (content != nullptr) {
      const std::optional<double> commanded = vehicle_.on_frame(*content);
      if (!commanded) {
        rejected_.count(core::Rejection::Malformed);
        return;
      }
      u = *commanded;
    } else {
      u = vehicle_.step_without_frame();
      ++own_clock_steps_;
    }
    publish_step(k, before, u, content == nullptr);
    if (!done()) send_bsm();
  }

  void publish_step(std::uint32_t k, const core::PlantState& before, double u, bool own_clock) {
    platoon_wire_VehicleState state =
        dds::to_wire(core::StateRow{k, id_, before.x_m, before.v_mps, before.a_mps2, u});
    state.rejected = dds::to_wire(rejected_);
    state.own_clock = own_clock;
    count_write(d_.state_writer.write(state));
    const platoon_wire_AccelCommand command{
        static_cast<uint16_t>(id_),
        k,
        k,
        std::llround(static_cast<double>(k) * scenario_.step_s * 1e9),
        u,
        true};
    count_write(d_.command_writer.write(command));
  }

  // The Bsm before the current one is kept for a restarted emulator: it may
  // have to decide that step again for receivers the dead one never reached.
  void send_bsm() {
    if (options_.extra_delay.count() > 0) std::this_thread::sleep_for(options_.extra_delay);
    previous_bsm_ = std::exchange(last_bsm_, vehicle_.current_bsm());
    write_bsm(*last_bsm_);
  }
  void write_bsm(const core::BsmInfo& bsm) {
    count_write(d_.bsm_writer.write(dds::to_wire(bsm, scenario_.step_s)));
  }
  void count_write(dds_return_t rc) {
    if (rc < 0) ++write_errors_;
  }

  // Every writer waits for its readers' acknowledgements before the process
  // exits. A recorder that did not acknowledge every VehicleState lost rows:
  // that fails the run. The per-step streams to peers (Bsm, AccelCommand) may
  // still count a dead reader as matched until its lease expires (a killed
  // emulator or gateway), which never acknowledges: a warning.
  int finish() {
    spdlog::debug("vehicle {}: last step done", id_);
    const std::string teardown = give_way_to_running_agents();
    const dds_return_t states = d_.state_writer.wait_for_acks(DDS_SECS(10));
    const bool unacknowledged = states != DDS_RETCODE_OK;
    if (unacknowledged) {
      spdlog::error("vehicle {}: the recorders did not acknowledge every VehicleState: {}", id_,
                    dds_strretcode(states));
    }
    const std::pair<const char*, dds_return_t> streams[] = {
        {"AccelCommand", d_.command_writer.wait_for_acks(DDS_SECS(10))},
        {"Bsm", d_.bsm_writer.wait_for_acks(DDS_SECS(10))}};
    for (const auto& [topic, rc] : streams) {
      if (rc != DDS_RETCODE_OK)
        spdlog::warn("vehicle {}: not every {} acknowledged at exit: {}", id_, topic,
                     dds_strretcode(rc));
    }
    if (options_.plant == Plant::Can) {
      spdlog::info("vehicle {}: HIL plant: last feedback seq {}, {} steps without a new one", id_,
                   feedback_.last_seq(), feedback_.stale_steps());
    }
    spdlog::info(
        "vehicle {}: finished: own-clock steps {} late frames {} write errors {}; rejected "
        "frames: {}; {}{}",
        id_, own_clock_steps_, late_frames_, write_errors_, rejected_.to_string(), teardown,
        end_wait_);
    return write_errors_ == 0 && !unacknowledged ? exit_code(ExitCode::Ok)
                                                 : exit_code(ExitCode::WriteFailed);
  }

  // The agents do not finish at once, and a finished agent's participant
  // deletion (dispose messages to every peer, which each peer processes) is
  // work on the same cores as the steps of those still running (lockstep;
  // on the realtime clock an agent waits for the emulator to leave first,
  // may_finish). The lowest priority there is lets the running ones go
  // first; it needs no privilege. Returns what the log says of it.
  std::string give_way_to_running_agents() const {
    if (const int error = process::set_nice_of_every_thread(getpid(), process::kFinishedNice))
      return fmt::format("teardown at its own priority ({})", std::strerror(error));
    return fmt::format("teardown at nice {}", process::kFinishedNice);
  }

  const AgentOptions& options_;
  const core::Scenario& scenario_;
  const unsigned id_;
  const std::uint32_t steps_;
  const bool realtime_;
  const Clock::duration step_period_;
  Endpoints d_;
  core::VehicleLogic vehicle_;
  HilFeedback feedback_;
  OwnClock clock_;
  const Clock::time_point discovery_deadline_;
  std::optional<core::BsmInfo> previous_bsm_, last_bsm_;
  std::uint32_t bsm_readers_seen_ = 0;
  std::uint64_t write_errors_ = 0, own_clock_steps_ = 0, late_frames_ = 0;
  core::RejectionCounters rejected_;
  // Between the listener (Cyclone's receive thread) and this thread's watch.
  std::mutex mutex_;
  std::condition_variable wake_;  // the last step is done (lockstep), the emulator left (realtime)
  bool listening_ = false;        // the listener steps; false: it takes nothing
  std::optional<Clock::time_point> finished_at_;  // the last step
  std::string end_wait_;                          // may_finish(), for the log
};

AgentApp::AgentApp(AgentOptions options)
    : options_(std::move(options)),
      scenario_(load_agent_scenario(options_)),
      dds_config_xml_(
          dds::dds_config(options_.dds, "agent-" + std::to_string(options_.vehicle_id))) {}

AgentApp::~AgentApp() = default;

int AgentApp::run() {
  Session session(options_, scenario_, dds_config_xml_);
  return session.run();
}

}  // namespace platoon::agent
