#pragma once
// What every process main shares: CLI errors exit 2, setup errors are logged
// with their context and exit 2 (bad input) or 1 (anything else).
#include <CLI/CLI.hpp>
#include <functional>
#include <optional>
#include <string>

#include "platoon/dds/security.hpp"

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

// --secure DIR and --identity NAME: DDS Security as identity NAME of the PKI
// in DIR (scripts/make-pki.sh). Empty: plain DDS, exactly as without them.
struct SecurityOptions {
  std::string pki_dir;
  std::string identity;  // empty: the process's own (emulator, agent-<id>, ...)
};
void add_security_options(CLI::App& cli, SecurityOptions& options);
// The identity the options name (`default_identity` unless --identity was
// given), or nullopt without --secure.
std::optional<SecureIdentity> secure_identity(const SecurityOptions& options,
                                              const std::string& default_identity);
// dds_config(file_or_empty), plus the <Security> element of the identity when
// --secure was given (its files checked first: ConfigError naming the file).
std::string dds_config(const std::string& file_or_empty, const SecurityOptions& options,
                       const std::string& default_identity);

}  // namespace platoon::dds
