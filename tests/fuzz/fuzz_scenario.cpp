// Scenario parser: parse_scenario(text, path) must return a scenario or throw
// ConfigError, nothing else (no other exception, crash, sanitizer report or
// hang). Relative profile_file / trace_file names resolve in a scratch
// directory that holds a small valid profile.textproto and links.csv.
#include <cstddef>
#include <cstdint>
#include <exception>
#include <string>

#include "fuzz_common.hpp"
#include "fuzz_sandbox.hpp"
#include "platoon/core/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(platoon::fuzz::as_text(data, size));
  if (platoon::fuzz::names_special_files(text)) return -1;  // not added to the corpus
  try {
    const platoon::core::Scenario s =
        platoon::core::parse_scenario(text, platoon::fuzz::sandbox_scenario_path());
    // What a loaded scenario promises its users.
    if (s.vehicles < 2) platoon::fuzz::fail("accepted a scenario with < 2 vehicles");
    if (s.steps() == 0) platoon::fuzz::fail("accepted a scenario of 0 steps");
    if (s.initial_offset_m.size() != s.vehicles)
      platoon::fuzz::fail("initial_offset_m does not have one entry per vehicle");
    for (unsigned i = 0; i < s.vehicles; ++i) (void)s.initial_state(i);
    (void)s.links();
  } catch (const platoon::core::ConfigError&) {
    // the one allowed outcome besides success
  } catch (const std::exception& e) {
    platoon::fuzz::fail(std::string("parse_scenario threw a non-ConfigError: ") + e.what());
  } catch (...) {
    platoon::fuzz::fail("parse_scenario threw a non-std exception");
  }
  return 0;
}
