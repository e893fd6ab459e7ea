#pragma once
// What every process main shares: CLI errors exit 2, setup errors are logged
// with their context and exit 2 (bad input) or 1 (anything else).
#include <CLI/CLI.hpp>
#include <functional>
#include <optional>
#include <string>

namespace platoon::dds {

// Parses argv; returns an exit code when the process must stop now (0 after
// --help/--version, 2 on a bad flag), nullopt to go on.
std::optional<int> parse_cli(CLI::App& cli, int argc, char** argv);

// Runs `body` with stop-signal handlers installed; maps exceptions to exit
// codes: core::ConfigError -> 2, anything else -> 1, each logged once.
int run_guarded(const std::function<int()>& body);

// The configuration a process uses: the file given with --dds-config, else
// the loopback-only default.
std::string dds_config(const std::string& file_or_empty);

// Adds --domain and --dds-config to a process's CLI.
void add_dds_options(CLI::App& cli, std::uint32_t& domain_id, std::string& dds_config_file);

}  // namespace platoon::dds
