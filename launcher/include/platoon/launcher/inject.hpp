#pragma once
// `platoon inject`: publish a loss profile to a running channel emulator and
// wait for its answer.
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <string>

#include "platoon/core/scenario.hpp"

namespace platoon::launcher {

struct InjectOptions {
  std::filesystem::path profile_file;  // a LossProfile (profiles/) or a Channel, text format
  core::ProfileTarget target;
  std::uint32_t domain_id = 0;
  std::string dds_config_xml;
  std::string command_id;  // empty: one is made up
  std::chrono::milliseconds timeout{10000};
};

// 0 accepted, 1 rejected, 2 no emulator answered within the timeout. The
// answer is printed. Throws ConfigError for a bad profile file.
int inject_profile(const InjectOptions& options);

// "S:R" -> link target, "A:B" -> distance band; throws std::invalid_argument.
core::ProfileTarget parse_link_target(const std::string& text);
core::ProfileTarget parse_distance_target(const std::string& text);

}  // namespace platoon::launcher
