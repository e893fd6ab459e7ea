// vehicle-agent: one vehicle of the platoon (plant + controller + BSM).
#include <spdlog/spdlog.h>

#include "platoon/agent/agent_app.hpp"
#include "platoon/dds/app_main.hpp"

int main(int argc, char** argv) {
  using namespace platoon;
  CLI::App cli{
      "vehicle-agent: one vehicle of the platoon. Sends its BSM every step, receives what the "
      "channel emulator delivers, runs the consensus controller and publishes its state and "
      "acceleration command.\n\n"
      "Examples:\n  vehicle-agent --scenario scenarios/best.textproto --id 2 --domain 7\n"
      "  vehicle-agent --scenario scenarios/best.textproto --id 2 --domain 7 --plant can\n"
      "      (HIL: speed and acceleration from the ECU via can-gateway's VehicleFeedback)\n",
      "vehicle-agent"};
  cli.set_version_flag("--version", PLATOON_VERSION);
  agent::AgentConfig config;
  std::string scenario, dds_config_file;
  unsigned discovery_ms = 30000, frame_ms = 30000, delay_ms = 0, feedback_ms = 2000;
  std::string plant = "model";
  cli.add_option("--scenario", scenario, "scenario file (.textproto)")->required();
  cli.add_option("--id", config.vehicle_id, "vehicle id (0 = leader)")->required();
  dds::add_dds_options(cli, config.domain_id, dds_config_file);
  dds::SecurityOptions security;
  dds::add_security_options(cli, security);
  cli.add_option("--expect-recorders", config.expect_recorders,
                 "wait before step 0 until this many recorders record us (they say so on "
                 "platoon/RecorderMatches, as platoon record and analyzer live do)");
  cli.add_option("--discovery-timeout-ms", discovery_ms, "give up discovery after this long")
      ->capture_default_str();
  cli.add_option("--frame-timeout-ms", frame_ms, "give up when no RxFrame arrives this long")
      ->capture_default_str();
  cli.add_option("--extra-delay-ms", delay_ms,
                 "test hook: sleep this long before each Bsm (a slow agent)");
  cli.add_option("--plant", plant,
                 "model: internal double integrator; can: HIL, speed and acceleration from "
                 "VehicleFeedback (can-gateway + ECU)")
      ->check(CLI::IsMember({"model", "can"}))
      ->capture_default_str();
  cli.add_option("--feedback-timeout-ms", feedback_ms,
                 "--plant can: give up (exit 5) when no VehicleFeedback arrives this long")
      ->capture_default_str();
  cli.add_flag("--rejoin", config.rejoin,
               "restarted mid-run: rejoin at the emulator's current step from the world's state "
               "of this vehicle (the emulator must have declared it absent)");
  if (auto rc = dds::parse_cli(cli, argc, argv)) return *rc;

  return dds::run_guarded([&] {
    config.scenario_file = scenario;
    config.dds_config_xml =
        dds::dds_config(dds_config_file, security, "agent-" + std::to_string(config.vehicle_id));
    config.discovery_timeout = std::chrono::milliseconds(discovery_ms);
    config.frame_timeout = std::chrono::milliseconds(frame_ms);
    config.extra_delay = std::chrono::milliseconds(delay_ms);
    config.plant = plant == "can" ? agent::Plant::Can : agent::Plant::Model;
    config.feedback_timeout = std::chrono::milliseconds(feedback_ms);
    const int rc = agent::AgentApp(config).run();
    spdlog::debug("DDS entities deleted");
    return rc;
  });
}
