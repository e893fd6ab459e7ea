#include "platoon/agent/agent_app.hpp"

#include <spdlog/spdlog.h>

#include <optional>
#include <thread>
#include <utility>

#include "platoon/core/vehicle_logic.hpp"
#include "platoon/dds/convert.hpp"
#include "platoon/dds/stop_signal.hpp"
#include "platoon/dds/wire.hpp"

namespace platoon::agent {

namespace wire = platoon::dds;
using Clock = std::chrono::steady_clock;

struct AgentApp::Dds {
  Dds(const AgentConfig& config)
      : participant(config.domain_id, config.dds_config_xml),
        bsm_topic(participant, wire::topic::kBsm),
        bsm_writer(participant, bsm_topic, wire::Qos::lossless()),
        state_topic(participant, wire::topic::kVehicleState),
        state_writer(participant, state_topic, wire::Qos::lossless()),
        command_topic(participant, wire::topic::kAccelCommand),
        command_writer(participant, command_topic, wire::Qos::lossless()),
        rx_topic(participant, wire::topic::rx_frame_for(config.vehicle_id)),
        rx_reader(participant, rx_topic, wire::Qos::lossless()),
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
  const auto discovery_deadline = Clock::now() + config_.discovery_timeout;
  while (d.bsm_writer.matched() < 1 || d.rx_reader.matched() < 1 ||
         d.state_writer.matched() < config_.expect_recorders) {
    if (int sig = dds::stop_signal()) return 128 + sig;
    if (Clock::now() > discovery_deadline) {
      spdlog::error("vehicle {}: no channel emulator found within {} ms", id,
                    config_.discovery_timeout.count());
      return 3;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }

  core::VehicleLogic vehicle(scenario_, id);
  std::uint64_t refused_frames = 0, write_errors = 0;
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
  send_bsm();
  auto last_frame = Clock::now();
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
      write_bsm(*last_bsm);
      last_frame = Clock::now();
    }
    bool got_frame = false;
    d.rx_reader.take_each([&](const platoon_wire_RxFrame& frame) {
      got_frame = true;
      if (frame.receiver != id || frame.step < vehicle.step()) {
        ++refused_frames;
        return;
      }
      const core::RxContent content = dds::from_wire(frame);
      if (config_.plant == Plant::Can) {
        const std::uint32_t seq_before = feedback->seq;
        take_feedback();
        if (feedback->seq != seq_before)
          last_feedback = Clock::now();
        else
          ++hil_stale;
        vehicle.set_measured(feedback->v_mps, feedback->a_mps2);
      }
      const std::uint32_t k = vehicle.step();
      const core::PlantState before = vehicle.state();
      const std::optional<double> u = vehicle.on_frame(content);
      if (!u) {
        ++refused_frames;
        return;
      }
      const core::StateRow row{k, id, before.x_m, before.v_mps, before.a_mps2, *u};
      if (d.state_writer.write(dds::to_wire(row)) < 0) ++write_errors;
      const platoon_wire_AccelCommand command{
          static_cast<uint16_t>(id),
          k,
          k,
          std::llround(static_cast<double>(k) * scenario_.step_s * 1e9),
          *u,
          true};
      if (d.command_writer.write(command) < 0) ++write_errors;
      if (vehicle.step() < steps) send_bsm();
    });
    if (got_frame) last_frame = Clock::now();
    if (vehicle.step() >= steps) break;
    if (config_.plant == Plant::Can && Clock::now() - last_feedback > config_.feedback_timeout) {
      spdlog::error("vehicle {}: no VehicleFeedback for {} ms at step {}; HIL loop broken", id,
                    config_.feedback_timeout.count(), vehicle.step());
      return 5;
    }
    if (int sig = dds::stop_signal()) return 128 + sig;
    if (Clock::now() - last_frame > config_.frame_timeout) {
      spdlog::error("vehicle {}: no RxFrame for step {} within {} ms; emulator gone?", id,
                    vehicle.step(), config_.frame_timeout.count());
      return 3;
    }
    d.waitset.wait(std::chrono::milliseconds(100));
  }
  spdlog::debug("vehicle {}: last step done", id);
  d.state_writer.wait_for_acks(DDS_SECS(10));
  d.command_writer.wait_for_acks(DDS_SECS(10));
  d.bsm_writer.wait_for_acks(DDS_SECS(10));
  if (config_.plant == Plant::Can) {
    spdlog::info("vehicle {}: HIL plant: last feedback seq {}, {} steps without a new one", id,
                 feedback->seq, hil_stale);
  }
  if (refused_frames > 0 || write_errors > 0) {
    spdlog::warn("vehicle {}: {} frames refused, {} write errors", id, refused_frames,
                 write_errors);
  }
  spdlog::debug("vehicle {}: acknowledged", id);
  return write_errors == 0 ? 0 : 4;
}

}  // namespace platoon::agent
