#pragma once
// The end of a recorded run, shared by `platoon run` (which starts the
// processes) and `platoon record` (which joins a platoon started elsewhere,
// e.g. by docker compose): check that everything arrived and that the
// emulator's accounting matches, then write states.csv, links.csv and
// summary.json and print the human summary.
#include <chrono>
#include <cstddef>
#include <filesystem>
#include <optional>

#include "platoon/core/scenario.hpp"
#include "platoon/launcher/recorder.hpp"

namespace platoon::launcher {

struct ExpectedRecords {
  std::size_t states = 0;
  std::size_t links = 0;
};
ExpectedRecords expected_records(const core::Scenario& scenario);
bool recording_complete(const Recorder& recorder, const ExpectedRecords& expected);

// When the first and the last step were recorded (start-up vs stepping).
class StepClock {
 public:
  void note(const Recorder& recorder, std::size_t expected_states);
  std::optional<std::chrono::steady_clock::time_point> first, last;
};

// Waits briefly for the last samples, then checks and writes. 0, or 1 with
// the reason printed on stderr.
int finish_recording(Recorder& recorder, const core::Scenario& scenario,
                     const std::filesystem::path& out_dir,
                     std::chrono::steady_clock::time_point wall_start, const StepClock& steps);

struct RecordOptions {
  std::filesystem::path scenario_file;
  std::filesystem::path out_dir;
  std::uint32_t domain_id = 0;
  std::string dds_config_xml;
  unsigned timeout_s = 600;  // give up when the run has not finished by then
};
// `platoon record`: 0 when the whole run was recorded, 1 otherwise.
int record_platoon(const RecordOptions& options);

}  // namespace platoon::launcher
