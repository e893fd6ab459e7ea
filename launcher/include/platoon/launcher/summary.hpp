#pragma once
// summary.json of a run: accounting from the link rows, metrics from the
// state rows (paper Section V), and how fast it ran.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "platoon/core/records.hpp"
#include "platoon/core/scenario.hpp"
#include "platoon/launcher/recorder.hpp"

namespace platoon::launcher {

struct LinkAccounting {
  std::uint64_t tx = 0, delivered = 0, erased = 0, unmodeled = 0, absent = 0;
};
LinkAccounting account(const std::vector<core::LinkRow>& links);

// Wall-clock split of a run: from launch to the first recorded step (process
// start and DDS discovery), and from there to the last one (the stepping).
struct RunTiming {
  double wall_seconds = 0.0;
  double startup_seconds = 0.0;
  double stepping_seconds = 0.0;
};

// Faults a run survived and samples its processes dropped (issue 7).
struct FaultCounters {
  std::uint64_t absent_steps = 0;     // (vehicle, step) pairs an agent was absent
  std::uint64_t own_clock_steps = 0;  // agent steps without an RxFrame
  core::RejectionCounters emulator, agents, recorder;
};

nlohmann::ordered_json make_summary(const core::Scenario& scenario,
                                    const std::vector<core::StateRow>& states,
                                    const std::vector<core::LinkRow>& links,
                                    const RunTiming& timing,
                                    const std::vector<ProfileSwitch>& switches = {},
                                    const FaultCounters& faults = {});

// The short human summary printed at the end of a run.
std::string human_summary(const nlohmann::ordered_json& summary);

}  // namespace platoon::launcher
