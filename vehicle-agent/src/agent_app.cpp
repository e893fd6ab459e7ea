#include "platoon/agent/agent_app.hpp"

#include <spdlog/spdlog.h>

#include <cmath>
#include <optional>
#include <thread>
#include <utility>

#include "platoon/core/sample_checks.hpp"
#include "platoon/core/vehicle_logic.hpp"
#include "platoon/dds/convert.hpp"
#include "platoon/dds/recorder_matches.hpp"
#include "platoon/dds/stop_signal.hpp"
#include "platoon/dds/wire.hpp"

namespace platoon::agent {

namespace wire = platoon::dds;
using Clock = std::chrono::steady_clock;

struct AgentApp::Dds {
  Dds(const AgentConfig& config)
      : participant(config.domain_id, config.dds_config_xml),
        bsm_topic(participant, wire::topic::kBsm),
        bsm_writer(participant, bsm_topic, wire::Qos::stream()),
        state_topic(participant, wire::topic::kVehicleState),
        state_writer(participant, state_topic, wire::Qos::lossless()),
        command_topic(participant, wire::topic::kAccelCommand),
        command_writer(participant, command_topic, wire::Qos::stream()),
        rx_topic(participant, wire::topic::rx_frame_for(config.vehicle_id)),
        rx_reader(participant, rx_topic, wire::Qos::lossless()),
        recorders(participant),
        waitset(participant) {
    waitset.attach(rx_reader);
    if (config.plant == Plant::Can) {
      feedback_topic.emplace(participant, wire::topic::kVehicleFeedback);
      feedback_reader.emplace(participant, *feedback_topic, wire::Qos::lossless());
    }
  }

  wire::Participant participant;
  wire::Topic<platoon_wire_Bsm> bsm_topic;
  wire::Writer<platoon_wire_Bsm> bsm_writer;
  wire::Topic<platoon_wire_VehicleState> state_topic;
  wire::Writer<platoon_wire_VehicleState> state_writer;
  wire::Topic<platoon_wire_AccelCommand> command_topic;
  wire::Writer<platoon_wire_AccelCommand> command_writer;
  wire::Topic<platoon_wire_RxFrame> rx_topic;
  wire::Reader<platoon_wire_RxFrame> rx_reader;
  wire::RecorderListing recorders;
  wire::WaitSet waitset;
  // Plant::Can only.
  std::optional<wire::Topic<platoon_wire_VehicleFeedback>> feedback_topic;
  std::optional<wire::Reader<platoon_wire_VehicleFeedback>> feedback_reader;
};

AgentApp::AgentApp(AgentConfig config)
    : config_(std::move(config)), scenario_(core::load_scenario(config_.scenario_file)) {
  if (config_.vehicle_id >= scenario_.vehicles) {
    throw core::ConfigError(config_.scenario_file.string(), "vehicles",
                            "vehicle id " + std::to_string(config_.vehicle_id) +
                                " is not in a platoon of " + std::to_string(scenario_.vehicles));
  }
}

AgentApp::~AgentApp() = default;

int AgentApp::run() {
  Dds d(config_);
  const unsigned id = config_.vehicle_id;
  const std::uint32_t steps = scenario_.steps();

  // Our Bsm must reach the emulator, its frames must reach us and our states
  // the recorders before the first step, or step 0 could be lost to discovery.
  // The recorders say so themselves: our writer matching theirs is no proof
  // that their readers have matched ours.
  const auto discovery_deadline = Clock::now() + config_.discovery_timeout;
  while (d.bsm_writer.matched() < 1 || d.rx_reader.matched() < 1 ||
         d.state_writer.matched() < config_.expect_recorders ||
         d.recorders.recorders_listing_us() < config_.expect_recorders) {
    if (int sig = dds::stop_signal()) return 128 + sig;
    if (Clock::now() > discovery_deadline) {
      if (d.bsm_writer.matched() < 1 || d.rx_reader.matched() < 1) {
        spdlog::error("vehicle {}: no channel emulator found within {} ms", id,
                      config_.discovery_timeout.count());
      } else {
        spdlog::error("vehicle {}: {} of the {} recorders record us after {} ms", id,
                      d.recorders.recorders_listing_us(), config_.expect_recorders,
                      config_.discovery_timeout.count());
      }
      return 3;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }

  core::VehicleLogic vehicle(scenario_, id);
  std::uint64_t write_errors = 0, own_clock_steps = 0, late_frames = 0;
  core::RejectionCounters rejected;
  // HIL: the latest VehicleFeedback of this vehicle replaces the model's
  // speed and acceleration before each step.
  std::optional<platoon_wire_VehicleFeedback> feedback;
  auto last_feedback = Clock::now();
  auto take_feedback = [&] {
    d.feedback_reader->take_each([&](const platoon_wire_VehicleFeedback& fb) {
      if (fb.vehicle == id) feedback = fb;
    });
  };
  if (config_.plant == Plant::Can) {
    while (!feedback) {
      if (int sig = dds::stop_signal()) return 128 + sig;
      if (Clock::now() > discovery_deadline) {
        spdlog::error("vehicle {}: --plant can but no VehicleFeedback within {} ms", id,
                      config_.discovery_timeout.count());
        return 3;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
      take_feedback();
    }
    last_feedback = Clock::now();
    vehicle.set_measured(feedback->v_mps, feedback->a_mps2);
    spdlog::info("vehicle {}: HIL plant, first feedback v={} m/s", id, feedback->v_mps);
  }
  std::uint32_t hil_stale = 0;
  // The Bsm before the current one is kept for a restarted emulator: it may
  // have to decide that step again for receivers the dead one never reached.
  std::optional<core::BsmInfo> previous_bsm;
  std::optional<core::BsmInfo> last_bsm;
  auto write_bsm = [&](const core::BsmInfo& bsm) {
    if (d.bsm_writer.write(dds::to_wire(bsm, scenario_.step_s)) < 0) ++write_errors;
  };
  auto send_bsm = [&] {
    if (config_.extra_delay.count() > 0) std::this_thread::sleep_for(config_.extra_delay);
    previous_bsm = std::exchange(last_bsm, vehicle.current_bsm());
    write_bsm(*last_bsm);
  };
  // One step of the vehicle: with the channel's frame, or (own clock) without.
  // HIL: the feedback stream is watched all the time (the ECU must stay
  // alive while the platoon is still discovering), and each step uses the
  // newest; a step without a new one since the last step is counted.
  std::uint32_t step_feedback_seq = feedback ? feedback->seq : 0;
  auto refresh_feedback = [&] {
    const std::uint32_t before = feedback->seq;
    take_feedback();
    if (feedback->seq != before) last_feedback = Clock::now();
  };
  auto run_step = [&](const core::RxContent* content) {
    if (config_.plant == Plant::Can) {
      refresh_feedback();
      if (feedback->seq == step_feedback_seq) ++hil_stale;
      step_feedback_seq = feedback->seq;
      vehicle.set_measured(feedback->v_mps, feedback->a_mps2);
    }
    const std::uint32_t k = vehicle.step();
    const core::PlantState before = vehicle.state();
    double u = 0.0;
    if (content != nullptr) {
      const std::optional<double> commanded = vehicle.on_frame(*content);
      if (!commanded) {
        rejected.count(core::Rejection::Malformed);
        return;
      }
      u = *commanded;
    } else {
      u = vehicle.step_without_frame();
      ++own_clock_steps;
    }
    platoon_wire_VehicleState state =
        dds::to_wire(core::StateRow{k, id, before.x_m, before.v_mps, before.a_mps2, u});
    state.rejected = dds::to_wire(rejected);
    state.own_clock = content == nullptr;
    if (d.state_writer.write(state) < 0) ++write_errors;
    const platoon_wire_AccelCommand command{
        static_cast<uint16_t>(id),
        k,
        k,
        std::llround(static_cast<double>(k) * scenario_.step_s * 1e9),
        u,
        true};
    if (d.command_writer.write(command) < 0) ++write_errors;
    if (vehicle.step() < steps) send_bsm();
  };

  if (config_.rejoin) {
    // A restarted agent: ask the emulator to take us back, then continue from
    // the world's state of this vehicle at the step it names.
    platoon_wire_Bsm hello = dds::to_wire(vehicle.current_bsm(), scenario_.step_s);
    hello.seq = platoon_wire_BSM_SEQ_REJOIN;
    std::optional<core::RxContent> first;
    auto last_hello = Clock::time_point{};
    const auto rejoin_deadline = Clock::now() + config_.frame_timeout;
    while (!first) {
      if (int sig = dds::stop_signal()) return 128 + sig;
      if (Clock::now() > rejoin_deadline) {
        spdlog::error("vehicle {}: --rejoin: the emulator did not take us back within {} ms", id,
                      config_.frame_timeout.count());
        return 3;
      }
      // Repeated: the emulator ignores it until it has declared us absent.
      if (Clock::now() - last_hello > std::chrono::milliseconds(200)) {
        if (d.bsm_writer.write(hello) < 0) ++write_errors;
        last_hello = Clock::now();
      }
      d.rx_reader.take_each([&](const platoon_wire_RxFrame& frame) {
        if (first || !frame.rejoined || frame.receiver != id) return;
        const core::PlantState own{frame.own_x_m, frame.own_v_mps, frame.own_a_mps2};
        if (!std::isfinite(own.x_m) || !std::isfinite(own.v_mps) || !std::isfinite(own.a_mps2)) {
          rejected.count(core::Rejection::NonFinite);
          return;
        }
        core::RxContent content = dds::from_wire(frame);
        if (const auto rejection = core::check_frame(content, id, scenario_.vehicles, frame.step)) {
          rejected.count(*rejection);
          return;
        }
        vehicle.resume_at(frame.step, own);
        first = std::move(content);
      });
      d.waitset.wait(std::chrono::milliseconds(20));
    }
    spdlog::info("vehicle {}: rejoined at step {} (x {:.3f} m, v {:.3f} m/s)", id, first->step,
                 vehicle.state().x_m, vehicle.state().v_mps);
    run_step(&*first);
  } else {
    send_bsm();
  }
  const bool realtime = scenario_.clock == core::Clock::Realtime;
  const auto step_period =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(scenario_.step_s));
  // Realtime: no frame for this long after the last one means the emulator
  // is gone; a HIL vehicle keeps driving on its own clock.
  const auto own_clock_after = step_period + step_period / 2;
  auto last_frame = Clock::now();
  bool on_own_clock = false;
  // The own clock starts only once the emulator has stepped: before its
  // first frame it may still be discovering the others.
  bool had_frame = config_.rejoin;
  std::uint32_t bsm_readers_seen = d.bsm_writer.total_matched();
  while (vehicle.step() < steps) {
    // A restarted emulator has not seen our last two Bsms (volatile QoS):
    // send them again when a new Bsm reader appears. The dead emulator may
    // still count as matched until its lease expires, so watch the total count.
    if (const std::uint32_t seen = d.bsm_writer.total_matched(); seen > bsm_readers_seen) {
      bsm_readers_seen = seen;
      spdlog::info("vehicle {}: a new Bsm reader appeared; resending the Bsms up to step {}", id,
                   vehicle.step());
      if (previous_bsm) write_bsm(*previous_bsm);
      if (last_bsm) write_bsm(*last_bsm);
      last_frame = Clock::now();
    }
    d.rx_reader.take_each([&](const platoon_wire_RxFrame& frame) {
      if (vehicle.step() >= steps) return;
      if (frame.receiver != id) {
        rejected.count(core::Rejection::UnknownId);
        return;
      }
      const core::RxContent content = dds::from_wire(frame);
      // Its contents first (checked at the step it claims), then its step.
      if (const auto rejection = core::check_frame(content, id, scenario_.vehicles, content.step)) {
        rejected.count(*rejection);
        return;
      }
      // Realtime after an emulator restart: behind the emulator, catch up on
      // the own clock; ahead of it, the frame is late (not an attack) and
      // tells where the emulator's ticks are now.
      if (realtime && content.step > vehicle.step() && content.step - vehicle.step() <= 10) {
        while (vehicle.step() < content.step) run_step(nullptr);
      }
      if (realtime && content.step < vehicle.step()) {
        ++late_frames;
        last_frame = Clock::now();
        return;
      }
      if (const auto rejection =
              core::check_frame(content, id, scenario_.vehicles, vehicle.step())) {
        rejected.count(*rejection);
        return;
      }
      last_frame = Clock::now();
      had_frame = true;
      if (on_own_clock) {
        spdlog::info("vehicle {}: RxFrames again from step {}", id, content.step);
        on_own_clock = false;
      }
      run_step(&content);
    });
    if (vehicle.step() >= steps) break;
    if (config_.plant == Plant::Can) refresh_feedback();
    if (config_.plant == Plant::Can && Clock::now() - last_feedback > config_.feedback_timeout) {
      spdlog::error("vehicle {}: no VehicleFeedback for {} ms at step {}; HIL loop broken", id,
                    config_.feedback_timeout.count(), vehicle.step());
      return 5;
    }
    if (int sig = dds::stop_signal()) return 128 + sig;
    if (realtime && had_frame && Clock::now() - last_frame > own_clock_after) {
      if (!on_own_clock) {
        spdlog::warn("vehicle {}: no RxFrame for step {}: on the own clock, radar dead-reckoned",
                     id, vehicle.step());
      }
      on_own_clock = true;
      run_step(nullptr);
      last_frame += step_period;
      continue;
    }
    if ((!realtime || !had_frame) && Clock::now() - last_frame > config_.frame_timeout) {
      spdlog::error("vehicle {}: no RxFrame for step {} within {} ms; emulator gone?", id,
                    vehicle.step(), config_.frame_timeout.count());
      return 3;
    }
    d.waitset.wait(realtime ? std::chrono::milliseconds(10) : std::chrono::milliseconds(100));
  }
  spdlog::debug("vehicle {}: last step done", id);
  d.state_writer.wait_for_acks(DDS_SECS(10));
  d.command_writer.wait_for_acks(DDS_SECS(10));
  d.bsm_writer.wait_for_acks(DDS_SECS(10));
  if (config_.plant == Plant::Can) {
    spdlog::info("vehicle {}: HIL plant: last feedback seq {}, {} steps without a new one", id,
                 feedback->seq, hil_stale);
  }
  spdlog::info(
      "vehicle {}: finished: own-clock steps {} late frames {} write errors {}; rejected "
      "frames: {}",
      id, own_clock_steps, late_frames, write_errors, rejected.to_string());
  spdlog::debug("vehicle {}: acknowledged", id);
  return write_errors == 0 ? 0 : 4;
}

}  // namespace platoon::agent
