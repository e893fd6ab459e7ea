#include "platoon/dds/app_main.hpp"

#include <spdlog/cfg/env.h>
#include <spdlog/spdlog.h>

#include "platoon/core/scenario.hpp"
#include "platoon/dds/participant.hpp"
#include "platoon/dds/stop_signal.hpp"

namespace platoon::dds {

std::optional<int> parse_cli(CLI::App& cli, int argc, char** argv) {
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = cli.exit(e);
    return rc == 0 ? 0 : 2;
  }
  return std::nullopt;
}

int run_guarded(const std::function<int()>& body) {
  install_stop_signal_handlers();
  spdlog::cfg::load_env_levels();  // SPDLOG_LEVEL=debug etc.
  try {
    return body();
  } catch (const core::ConfigError& e) {
    spdlog::error("{}", e.what());
    return 2;
  } catch (const std::invalid_argument& e) {  // a malformed option value
    spdlog::error("{}", e.what());
    return 2;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
}

std::string dds_config(const std::string& file_or_empty) {
  return file_or_empty.empty() ? loopback_config_xml() : read_config_file(file_or_empty);
}

void add_dds_options(CLI::App& cli, std::uint32_t& domain_id, std::string& dds_config_file) {
  cli.add_option("--domain", domain_id, "DDS domain id (0-230)")
      ->check(CLI::Range(0, 230))
      ->capture_default_str();
  cli.add_option("--dds-config", dds_config_file,
                 "Cyclone DDS XML configuration (default: loopback only, no multicast)")
      ->check(CLI::ExistingFile);
}

void add_security_options(CLI::App& cli, SecurityOptions& options) {
  cli.add_option("--secure", options.pki_dir,
                 "DDS Security (authentication, access control, encryption) with the PKI in "
                 "this directory (make one with scripts/make-pki.sh DIR)");
  cli.add_option("--identity", options.identity,
                 "with --secure: the identity to use (default: this process's own)");
}

std::optional<SecureIdentity> secure_identity(const SecurityOptions& options,
                                              const std::string& default_identity) {
  if (options.pki_dir.empty()) {
    if (!options.identity.empty())
      throw core::ConfigError(options.identity, "--identity", "needs --secure DIR");
    return std::nullopt;
  }
  return SecureIdentity{options.pki_dir,
                        options.identity.empty() ? default_identity : options.identity};
}

std::string dds_config(const std::string& file_or_empty, const SecurityOptions& options,
                       const std::string& default_identity) {
  const std::optional<SecureIdentity> identity = secure_identity(options, default_identity);
  std::string xml = dds_config(file_or_empty);
  if (!identity) return xml;
  xml = secure_config_xml(xml, *identity);
  spdlog::info("DDS Security on: identity {} of {}", identity->name, identity->pki_dir.string());
  return xml;
}

}  // namespace platoon::dds
